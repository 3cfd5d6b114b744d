// Behaviour cloning (bench/clone_society.cpp): the 31 IHU networks fitted to the scripted
// stand-up get the Aibo up from lying closed-loop, through the in-process society, and the
// written champion replays to the same fitness. A hand-built walking society keeps the walk's
// rules, and the search of its goals is a function of its seed.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "test_support.hpp"

namespace ihu {
namespace {

TEST(CloneTest, TheClonedSocietyStandsUpFromLyingAndItsChampionReplays) {
  testing::ScratchDir dir("ihu_clone");
  const auto champion = dir / "cloned.pbtxt";
  std::string out;
  ASSERT_EQ(
      testing::run_command({(testing::bin_dir() / "clone_society").string(), "--experiment",
                            (testing::source_dir() / "experiments/aibo_stand_up.pbtxt").string(),
                            "--dagger", "1", "--epochs", "10000", "--out", champion.string()},
                           out, std::chrono::milliseconds(240000)),
      0)
      << out;
  const auto at = out.find("in-process society: fitness ");
  ASSERT_NE(at, std::string::npos) << out;
  const double fitness = std::stod(out.substr(at + 28));
  // four paws at >= 90 % of the stand's 0.146 m: issue 16's success
  EXPECT_GE(fitness, 4 * 0.9 * 0.146) << out;
  ASSERT_EQ(testing::run_command({(testing::bin_dir() / "evolver_node").string(), "evaluate",
                                  "--inprocess", "--champion", champion.string()},
                                 out),
            0)
      << out;
  const auto f = out.find("\"fitness\":");
  ASSERT_NE(f, std::string::npos) << out;
  EXPECT_EQ(std::stod(out.substr(f + 10)), fitness) << out;
  EXPECT_NE(out.find("\"contacts_down\":4"), std::string::npos) << out;
  // the cloned sensor IHUs were fitted to say their readings: they relay them
  const auto relay = out.find("\"sensor_relay_error\":");
  ASSERT_NE(relay, std::string::npos) << out;
  EXPECT_LT(std::stod(out.substr(relay + 21)), 1e-3) << out;
}

// clone_society --hand-built: the built society of docs/walk.md's table (seed 3) keeps every
// rule for the 20 s and steps forward; a short --search run twice writes the same champion
// byte for byte, which replays to the fitness it printed, its sensor IHUs relaying exactly.
TEST(CloneTest, AHandBuiltSocietyKeepsTheWalksRulesAndItsSearchRepeatsItself) {
  testing::ScratchDir dir("ihu_hand_built");
  const std::vector<std::string> built = {
      (testing::bin_dir() / "clone_society").string(),
      "--experiment",
      (testing::source_dir() / "experiments/aibo_walk_cmaes_per_ihu_steps.pbtxt").string(),
      "--hand-built",
      "--epochs",
      "1000",
      "--seed",
      "3",
      "--harmonics",
      "1",
      "--crawl",
      "1.6,-0.35,-0.05,-0.45,-0.15,0.2,0.2,0"};
  std::string out;
  ASSERT_EQ(testing::run_command(built, out, std::chrono::milliseconds(120000)), 0) << out;
  const auto line = out.find("hand-built society (");
  ASSERT_NE(line, std::string::npos) << out;
  const std::string verdict = out.substr(line, out.find('\n', line) - line);
  EXPECT_NE(verdict.find("in 625 ticks"), std::string::npos) << verdict;
  EXPECT_EQ(verdict.find("broken"), std::string::npos) << verdict;
  std::vector<std::string> files;
  for (const char* name : {"a.pbtxt", "b.pbtxt"}) {
    std::vector<std::string> search = built;
    for (const char* arg : {"--search", "1", "--search-population", "6", "--out"})
      search.push_back(arg);
    search.push_back((dir / name).string());
    ASSERT_EQ(testing::run_command(search, out, std::chrono::milliseconds(120000)), 0) << out;
    files.push_back(testing::read_text(dir / name));
  }
  EXPECT_EQ(files[0], files[1]);
  const auto at = out.find("searched society: fitness ");
  ASSERT_NE(at, std::string::npos) << out;
  const double fitness = std::stod(out.substr(at + 26));
  ASSERT_EQ(testing::run_command({(testing::bin_dir() / "evolver_node").string(), "evaluate",
                                  "--inprocess", "--champion", (dir / "b.pbtxt").string()},
                                 out),
            0)
      << out;
  const auto f = out.find("\"fitness\":");
  ASSERT_NE(f, std::string::npos) << out;
  EXPECT_EQ(std::stod(out.substr(f + 10)), fitness) << out;
  const auto relay = out.find("\"sensor_relay_error\":");
  ASSERT_NE(relay, std::string::npos) << out;
  EXPECT_LT(std::stod(out.substr(relay + 21)), 1e-3) << out;
}

}  // namespace
}  // namespace ihu
