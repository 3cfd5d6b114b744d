// In-process evolution on N worker threads gives the same champion and per-generation CSV,
// byte for byte, as on one; and tells how far each generation is while it runs.

#include <gtest/gtest.h>

#include <regex>

#include "test_support.hpp"
#include "tiny_experiment.hpp"

namespace ihu {
namespace {

TEST(WorkersTest, AnyNumberOfWorkersGivesTheSameChampion) {
  testing::ScratchDir dir("ihu_workers");
  const auto config = testing::write_tiny_experiment(dir / "tiny.pbtxt", 3, 4, 3, 2.0);
  std::string reference_champion, reference_csv;
  for (const std::string workers : {"1", "2", "3"}) {
    const auto run = dir / ("w" + workers);
    std::string out;
    ASSERT_EQ(testing::run_command({(testing::bin_dir() / "evolver_node").string(), "evolve", "--inprocess",
                                    "--workers", workers, "--config", config.string(), "--run-dir", run.string()},
                                   out),
              0)
        << out;
    EXPECT_NE(out.find(workers + " worker thread"), std::string::npos) << out;
    const std::string champion = testing::read_text(run / "champion.pbtxt");
    const std::string csv = testing::read_text(run / "generations.csv");
    ASSERT_FALSE(champion.empty());
    if (reference_champion.empty()) {
      reference_champion = champion;
      reference_csv = csv;
    }
    EXPECT_EQ(champion, reference_champion) << workers << " workers";
    EXPECT_EQ(csv, reference_csv) << workers << " workers";
  }
}

// Off a terminal, a plain progress line per period (IHU_PROGRESS_PERIOD_S, 30 s unless set)
// with episodes done of the generation's, the rate and the ETA; RUN_DIR/progress.jsonl has
// one object per such line and per generation. Two workers' counts add up.
TEST(WorkersTest, EveryGenerationTellsItsProgressAsItRuns) {
  testing::ScratchDir dir("ihu_progress");
  const auto config = testing::write_tiny_experiment(dir / "tiny.pbtxt", 3, 8, 4, 4.0);
  const auto run = dir / "run";
  std::string out;
  ASSERT_EQ(testing::run_command({(testing::bin_dir() / "evolver_node").string(), "evolve", "--inprocess", "--workers",
                                  "2", "--config", config.string(), "--run-dir", run.string()},
                                 out, std::chrono::milliseconds(120000), {"IHU_PROGRESS_PERIOD_S=0.05"}),
            0)
      << out;
  const std::regex line("gen ([0-9]+): ([0-9]+)/128 episodes, [0-9.]+ episodes/s, ETA [0-9]+ s");
  const auto lines = std::distance(std::sregex_iterator(out.begin(), out.end(), line), std::sregex_iterator());
  EXPECT_GE(lines, 3) << out;
  const std::string jsonl = testing::read_text(run / "progress.jsonl");
  const std::regex progress(R"(\{"type":"progress","generation":[1-3],"episodes_done":([0-9]+),"episodes":128,)");
  const std::regex generation(R"(\{"type":"generation","generation":([1-3]),"episodes":128,"best":)");
  EXPECT_EQ(std::distance(std::sregex_iterator(jsonl.begin(), jsonl.end(), progress), std::sregex_iterator()), lines)
      << jsonl;
  EXPECT_EQ(std::distance(std::sregex_iterator(jsonl.begin(), jsonl.end(), generation), std::sregex_iterator()), 3)
      << jsonl;
  for (auto it = std::sregex_iterator(jsonl.begin(), jsonl.end(), progress); it != std::sregex_iterator(); ++it) {
    EXPECT_LE(std::stoi((*it)[1].str()), 128);
  }
}

}  // namespace
}  // namespace ihu
