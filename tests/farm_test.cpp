// The evaluation farm over real Fast DDS processes, started by the real launcher:
// - faults: during one run a random ihu_node, then a bridge, then the evolver are SIGKILLed; the run
//   completes with the champion and per-generation CSV of the undisturbed run, and its log
//   shows each fault detected, the evaluation re-sent and the process restarted;
// - isolation: two experiments on one DDS domain (each with its own society 0) and a society
//   of another robot in the same pool: each run gives its own undisturbed champion, and the
//   foreign society is never used.

#include <signal.h>

#include <gtest/gtest.h>

#include <iostream>
#include <random>
#include <regex>

#include "test_support.hpp"
#include "tiny_experiment.hpp"

namespace ihu {
namespace {

using testing::script;

using testing::Child;
using testing::ScratchDir;

// Waits (bounded) until `pattern` matches the text of `file` (left in `text`); returns the
// match and its groups, or nothing.
std::vector<std::string> wait_for(const std::filesystem::path& file, const std::string& pattern, int seconds,
                                  std::string& text) {
  const std::regex re(pattern);
  for (int i = 0; i < static_cast<int>(10 * seconds * testing::time_scale()); ++i) {
    text = testing::read_text(file);
    std::smatch m;
    if (std::regex_search(text, m, re)) return {m.begin(), m.end()};
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return {};
}

std::vector<pid_t> society_pids(const std::filesystem::path& log, int society) {
  std::string text;
  const std::vector<std::string> m = wait_for(log, "society " + std::to_string(society) + ": pids ([0-9 ]+)\n", 60, text);
  std::vector<pid_t> pids;
  if (!m.empty()) {
    std::istringstream in(m[1]);
    for (pid_t p; in >> p;) pids.push_back(p);
  }
  return pids;
}

// The same run composed in one process: the reference every DDS run must match byte for byte.
void run_inprocess(const std::filesystem::path& config, const std::filesystem::path& run_dir,
                   const std::string& seed) {
  std::string out;
  ASSERT_EQ(testing::run_command({(testing::bin_dir() / "evolver_node").string(), "evolve", "--inprocess", "--config",
                                  config.string(), "--run-dir", run_dir.string(), "--seed", seed},
                                 out),
            0)
      << out;
}

int gen_lines(const std::string& log) {
  int n = 0;
  for (std::size_t at = log.find("\ngen "); at != std::string::npos; at = log.find("\ngen ", at + 1)) ++n;
  return n;
}

TEST(FarmTest, KilledIhuBridgeAndEvolverLeaveTheChampionUnchanged) {
  ScratchDir dir("ihu_faults");
  const auto config = testing::write_tiny_experiment(dir / "tiny.pbtxt", 50, 4, 2, 2.0);
  run_inprocess(config, dir / "reference", "2");
  const auto run = dir / "run";
  const auto log = dir / "evolve.log";
  Child evolve({script("evolve.sh"), "--config", config.string(), "--societies", "2", "--domain",
                std::to_string(testing::private_domain()), "--run-dir", run.string(), "--", "--seed", "2"},
               log);
  const std::vector<pid_t> s0 = society_pids(log, 0), s1 = society_pids(log, 1);
  ASSERT_EQ(s0.size(), 5u) << testing::read_text(log);  // bridge + 4 IHUs
  ASSERT_EQ(s1.size(), 5u) << testing::read_text(log);
  std::string text;
  ASSERT_FALSE(wait_for(log, "gen +3/50", 60, text).empty()) << text;

  // 1. an ihu_node of society 1 dies: its bridge answers the episode lost (the IHU fell
  //    silent mid-episode, or never took its chromosome), the evaluation goes out again, the
  //    launcher restarts the IHU
  // any of the four (the launcher prints the bridge's PID first, then the IHUs')
  const pid_t victim = s1[1 + std::random_device{}() % 4];
  std::cout << "SIGKILL to ihu_node pid " << victim << " of society 1" << std::endl;
  ASSERT_EQ(::kill(victim, SIGKILL), 0);
  EXPECT_FALSE(wait_for(log, "supervisor: ihu_node [a-z_]+ of society 1 \\(pid " + std::to_string(victim) +
                                 "\\) ended \\(killed by signal 9\\); restarted as pid",
                        20, text)
                   .empty())
      << text;
  EXPECT_FALSE(wait_for(log, "farm: society 1 lost evaluation [0-9]+ \\((tick [0-9]+: no output from|no chromosome at) [a-z_]+ "
                             "(for|after) 5000 ms\\); evaluation re-sent",
                        30, text)
                   .empty())
      << text;
  ASSERT_LT(gen_lines(text), 45) << "the run ends before every fault is made:\n" << text;

  // 2. the bridge of society 0 dies: the farm notices (silence, or the evaluation never taken
  //    up by the restarted bridge) and re-sends; the launcher restarts the bridge
  ASSERT_EQ(::kill(s0[0], SIGKILL), 0);
  EXPECT_FALSE(wait_for(log, "supervisor: bridge of society 0 \\(pid " + std::to_string(s0[0]) +
                                 "\\) ended \\(killed by signal 9\\); restarted as pid",
                        20, text)
                   .empty())
      << text;
  EXPECT_FALSE(wait_for(log, "farm: society 0 (silent for [0-9]+ ms during|did not take up|lost) evaluation [0-9]+.*; evaluation re-sent",
                        30, text)
                   .empty())
      << text;
  ASSERT_LT(gen_lines(text), 48) << "the run ends before every fault is made:\n" << text;

  // 3. the evolver dies between two checkpoints: the launcher restarts it from the last one
  const std::vector<std::string> ev = wait_for(log, "evolver pid ([0-9]+)", 5, text);
  ASSERT_FALSE(ev.empty()) << text;
  const int before = gen_lines(text);
  ASSERT_FALSE(wait_for(log, "gen +" + std::to_string(before + 1) + "/50", 30, text).empty()) << text;
  std::this_thread::sleep_for(std::chrono::milliseconds(150));  // into the next generation
  ASSERT_EQ(::kill(std::stoi(ev[1]), SIGKILL), 0);
  EXPECT_FALSE(wait_for(log, "supervisor: evolver \\(pid " + ev[1] +
                                 "\\) ended \\(killed by signal 9\\); restarted as pid [0-9]+ from --resume",
                        20, text)
                   .empty())
      << text;

  ASSERT_EQ(evolve.wait(testing::scaled(std::chrono::milliseconds(180000))), 0)
      << testing::read_text(log);
  text = testing::read_text(log);
  EXPECT_NE(text.find("gen   50/50"), std::string::npos) << text;
  EXPECT_EQ(testing::read_text(run / "champion.pbtxt"), testing::read_text(dir / "reference/champion.pbtxt"));
  EXPECT_EQ(testing::read_text(run / "generations.csv"), testing::read_text(dir / "reference/generations.csv"));
  EXPECT_EQ(testing::read_text(run / "best_trials.csv"), testing::read_text(dir / "reference/best_trials.csv"));
  // every restarted process logs on after a marker, in the same file
  EXPECT_NE(testing::read_text(run / "bridge_s0.log").find("supervisor: pid " + std::to_string(s0[0])),
            std::string::npos);
  EXPECT_NE(testing::read_text(run / "evolver.log").find("supervisor: evolver pid " + ev[1]),
            std::string::npos)
      << testing::read_text(run / "evolver.log");
  for (pid_t p : s0) EXPECT_NE(::kill(p, 0), 0) << "child " << p << " still runs";
  for (pid_t p : s1) EXPECT_NE(::kill(p, 0), 0) << "child " << p << " still runs";
}

TEST(FarmTest, ExperimentsSharingADomainNeverUseEachOthersSocieties) {
  ScratchDir dir("ihu_pools");
  const auto config = testing::write_tiny_experiment(dir / "tiny.pbtxt", 4, 4, 2, 2.0);
  run_inprocess(config, dir / "reference_a", "2");
  run_inprocess(config, dir / "reference_b", "5");
  const std::string domain = std::to_string(testing::private_domain());
  // a bridge of another robot in run A's pool, as society 0 like A's own
  Child aibo({(testing::bin_dir() / "physics_node").string(), "--robot", "aibo_ers7", "--society", "0", "--domain",
              domain, "--pool", "farmtest"},
             dir / "aibo_bridge.log");
  // run A (pool farmtest) and run B (a pool of its own), both with a society 0, same robot
  Child a({script("evolve.sh"), "--config", config.string(), "--pool", "farmtest", "--domain", domain, "--run-dir",
           (dir / "a").string(), "--", "--seed", "2"},
          dir / "a.log");
  Child b({script("evolve.sh"), "--config", config.string(), "--domain", domain, "--run-dir", (dir / "b").string(),
           "--", "--seed", "5"},
          dir / "b.log");
  ASSERT_EQ(a.wait(testing::scaled(std::chrono::milliseconds(180000))), 0)
      << testing::read_text(dir / "a.log");
  ASSERT_EQ(b.wait(testing::scaled(std::chrono::milliseconds(180000))), 0)
      << testing::read_text(dir / "b.log");
  for (const char* run : {"a", "b"}) {
    const auto reference = dir / (std::string("reference_") + run);
    EXPECT_EQ(testing::read_text(dir / run / "champion.pbtxt"), testing::read_text(reference / "champion.pbtxt")) << run;
    EXPECT_EQ(testing::read_text(dir / run / "generations.csv"), testing::read_text(reference / "generations.csv"))
        << run;
  }
  const std::string a_log = testing::read_text(dir / "a/evolver.log");
  EXPECT_NE(a_log.find("0 late results dropped, 0 societies back after a fault, 1 societies of other robots ignored"),
            std::string::npos)
      << a_log;
  EXPECT_NE(testing::read_text(dir / "b/evolver.log").find("0 societies of other robots ignored"), std::string::npos);
  ::kill(aibo.pid(), SIGTERM);
  EXPECT_EQ(aibo.wait(std::chrono::milliseconds(10000)), 0);
  EXPECT_NE(testing::read_text(dir / "aibo_bridge.log").find("physics_node: 0 episodes"), std::string::npos)
      << testing::read_text(dir / "aibo_bridge.log");
}

}  // namespace
}  // namespace ihu
