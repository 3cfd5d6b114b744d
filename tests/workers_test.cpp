// In-process evolution on N worker threads gives the same champion and per-generation CSV,
// byte for byte, as on one.

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace ihu
