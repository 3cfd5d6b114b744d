// The shell launchers, run for real: society.sh starts a bridge and one ihu_node per device
// and stops them all by PID on TERM; evolve.sh runs a short evolution over DDS whose champion
// is byte-identical to the same run composed in-process.

#include <signal.h>

#include <gtest/gtest.h>

#include <regex>
#include <set>

#include "test_support.hpp"
#include "tiny_experiment.hpp"

namespace ihu {
namespace {

using testing::script;

using testing::Child;
using testing::ScratchDir;

std::vector<pid_t> pids_in(const std::string& log) {
  std::smatch m;
  std::vector<pid_t> pids;
  if (std::regex_search(log, m, std::regex("society [0-9]+: pids ([0-9 ]+)"))) {
    std::istringstream in(m[1].str());
    pid_t p;
    while (in >> p) pids.push_back(p);
  }
  return pids;
}

// A two-generation experiment that takes seconds.
std::filesystem::path tiny_config(const ScratchDir& dir) {
  return testing::write_tiny_experiment(dir / "tiny.pbtxt", 2, 4, 2, 2.0);
}

TEST(LauncherTest, SocietyStartsEveryDeviceAndStopsThemByPid) {
  ScratchDir dir("ihu_launcher");
  const std::string domain = std::to_string(testing::private_domain());
  Child society({script("society.sh"), "--robot", "two_wheeled", "--society", "3", "--wiring", "mesh",
                 "--domain", domain, "--run-dir", (dir / "run").string()},
                dir / "society.log");
  std::vector<pid_t> pids;
  for (int i = 0; i < 100 && pids.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    pids = pids_in(testing::read_text(dir / "society.log"));
  }
  ASSERT_EQ(pids.size(), 5u) << testing::read_text(dir / "society.log");  // bridge + 4 IHUs
  for (const char* log : {"bridge_s3.log", "ihu_s3_left_ir.log", "ihu_s3_right_ir.log",
                          "ihu_s3_left_wheel.log", "ihu_s3_right_wheel.log"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "run" / log)) << log;
  }
  // the society answers: wait for the bridge to see all IHUs up
  bool up = false;
  for (int i = 0; i < 150 && !up; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    up = testing::read_text(dir / "run/bridge_s3.log").find("all 4 IHUs up") != std::string::npos;
  }
  EXPECT_TRUE(up) << testing::read_text(dir / "run/bridge_s3.log");

  ::kill(society.pid(), SIGTERM);
  EXPECT_EQ(society.wait(std::chrono::milliseconds(10000)), 0);
  for (pid_t p : pids) EXPECT_NE(::kill(p, 0), 0) << "child " << p << " still runs";
}

// Every process of the project that a launcher started (IHU_PARENT_PID in its environment).
std::vector<pid_t> children_of_launcher(pid_t launcher) {
  std::vector<pid_t> found;
  const std::string want = "IHU_PARENT_PID=" + std::to_string(launcher);
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string env = testing::read_text(e.path() / "environ");
    for (std::size_t at = 0; at < env.size(); at = env.find('\0', at) + 1) {
      if (env.compare(at, want.size() + 1, want + '\0') == 0 ||
          (env.compare(at, want.size(), want) == 0 && at + want.size() == env.size()))
        found.push_back(static_cast<pid_t>(std::stol(name)));
      if (env.find('\0', at) == std::string::npos) break;
    }
  }
  return found;
}

// issue 19, item 4: SIGKILL of evolve.sh (which cannot clean up) leaves no process evolving
// on: every child stops in order when its launcher dies (stop_with_launcher).
TEST(LauncherTest, KillingEvolveShStopsEveryProcessItStarted) {
  ScratchDir dir("ihu_evolve_killed");
  testing::write_tiny_experiment(dir / "long.pbtxt", 200, 4, 2, 2.0);
  testing::Child evolve({script("evolve.sh"), "--config", (dir / "long.pbtxt").string(), "--societies", "1",
                         "--domain", std::to_string(testing::private_domain()), "--run-dir", (dir / "run").string()},
                        dir / "evolve.log");
  // under way: the first generation done
  bool evolving = false;
  for (int i = 0; i < 600 && !evolving; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    evolving = std::filesystem::exists(dir / "run/generations.csv");
  }
  ASSERT_TRUE(evolving) << testing::read_text(dir / "evolve.log");
  const std::vector<pid_t> children = children_of_launcher(evolve.pid());
  ASSERT_EQ(children.size(), 6u) << "the bridge, 4 IHUs and the evolver";
  ::kill(evolve.pid(), SIGKILL);
  evolve.wait(std::chrono::milliseconds(5000));
  std::vector<pid_t> alive = children;
  for (int i = 0; i < 200 && !alive.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    std::erase_if(alive, [](pid_t p) { return ::kill(p, 0) != 0; });
  }
  EXPECT_TRUE(alive.empty()) << alive.size() << " of " << children.size() << " children still run";
  for (pid_t p : alive) ::kill(p, SIGKILL);
}

// issue 19, item 4: a 33-process society (the Aibo's bridge and 31 IHUs, and the evolver)
// stopped five times while it evolves: by a Ctrl-C to evolve.sh's whole process group (what
// a terminal sends; stops 1, 3, 5), a TERM to evolve.sh's PID (2) and a TERM to the evolver's
// alone (4: the supervisor must not restart what was stopped on request). Each time evolve.sh
// exits 130 within 30 s, no process aborts or has to be killed, none is left running and no
// Fast DDS file is left in /dev/shm.
TEST(LauncherTest, A33ProcessSocietyStopsInOrderFiveTimes) {
  ScratchDir dir("ihu_orderly_stop");
  schema::Experiment e;
  parse_text_proto(testing::source_dir() / "experiments/aibo_stand.pbtxt", e);
  e.set_generations(100000);
  e.clear_target_fitness();
  e.mutable_esp()->set_subpopulation_size(4);
  e.mutable_esp()->set_trials_per_neuron(2);
  e.mutable_task()->set_episode_s(0.32);
  write_text_proto(dir / "aibo.pbtxt", e);
  const auto shm_files = [] {
    std::set<std::string> names;
    for (const auto& f : std::filesystem::directory_iterator("/dev/shm")) names.insert(f.path().filename().string());
    return names;
  };
  const std::string domain = std::to_string(testing::private_domain());
  for (int k = 0; k < 5; ++k) {
    const bool ctrl_c = k % 2 == 0, evolver_only = k == 3;
    SCOPED_TRACE(std::string("stop ") + std::to_string(k + 1) +
                 (ctrl_c ? ", Ctrl-C" : evolver_only ? ", TERM to the evolver" : ", TERM"));
    const std::set<std::string> before = shm_files();
    const auto run = dir / ("run" + std::to_string(k));
    std::vector<pid_t> children;
    {
      Child evolve({script("evolve.sh"), "--config", (dir / "aibo.pbtxt").string(), "--societies", "1", "--domain",
                    domain, "--run-dir", run.string()},
                   dir / ("evolve" + std::to_string(k) + ".log"), {}, true);
      bool evolving = false;
      // under way: a generation evaluated over the society, the next one running
      for (int i = 0; i < 1200 && !evolving && evolve.running(); ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        const std::string generations = testing::read_text(run / "generations.csv");
        evolving = std::count(generations.begin(), generations.end(), '\n') >= 2 + k % 2;
      }
      ASSERT_TRUE(evolving) << testing::read_text(dir / ("evolve" + std::to_string(k) + ".log"));
      children = children_of_launcher(evolve.pid());
      EXPECT_EQ(children.size(), 33u) << "the bridge, 31 IHUs and the evolver";
      pid_t evolver = -1;
      for (const pid_t p : children) {
        if (testing::read_text("/proc/" + std::to_string(p) + "/cmdline").find("evolver_node") != std::string::npos)
          evolver = p;
      }
      ASSERT_GT(evolver, 0);
      ::kill(ctrl_c ? -evolve.pid() : evolver_only ? evolver : evolve.pid(), ctrl_c ? SIGINT : SIGTERM);
      EXPECT_EQ(evolve.wait(std::chrono::milliseconds(30000)), 130);
    }
    std::vector<pid_t> alive = children;
    for (int i = 0; i < 100 && !alive.empty(); ++i) {
      std::erase_if(alive, [](pid_t p) { return ::kill(p, 0) != 0; });
      if (!alive.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    EXPECT_TRUE(alive.empty()) << alive.size() << " of " << children.size() << " processes still run";
    for (pid_t p : alive) ::kill(p, SIGKILL);
    // what a process that aborted or had to be killed leaves in the logs
    std::vector<std::string> faults;
    for (const auto& f : std::filesystem::directory_iterator(run)) {
      if (f.path().extension() != ".log") continue;
      const std::string text = testing::read_text(f.path());
      for (const char* sign : {"Assertion", "terminate called", "Aborted", "owner died", "core dumped",
                               "Segmentation", "killed by signal", "did not stop"}) {
        if (text.find(sign) != std::string::npos) faults.push_back(f.path().filename().string() + ": " + sign);
      }
    }
    const std::string launcher_log = testing::read_text(dir / ("evolve" + std::to_string(k) + ".log"));
    if (launcher_log.find("did not stop") != std::string::npos) faults.push_back("evolve.sh: a process had to be killed");
    EXPECT_TRUE(faults.empty()) << faults.size() << " fault(s), e.g. " << (faults.empty() ? "" : faults[0]);
    std::vector<std::string> left;
    for (const std::string& f : shm_files()) {
      if (!before.count(f)) left.push_back(f);
    }
    EXPECT_TRUE(left.empty()) << left.size() << " new file(s) in /dev/shm, e.g. " << (left.empty() ? "" : left[0]);
  }
}

TEST(LauncherTest, EvolveOverDdsGivesTheInProcessChampion) {
  ScratchDir dir("ihu_evolve");
  const auto config = tiny_config(dir);
  std::string out;
  ASSERT_EQ(testing::run_command({(testing::bin_dir() / "evolver_node").string(), "evolve", "--inprocess",
                                  "--config", config.string(), "--run-dir", (dir / "inprocess").string()},
                                 out),
            0)
      << out;
  for (const std::string wiring : {"relay", "mesh"}) {
    const auto run_dir = dir / ("dds_" + wiring);
    ASSERT_EQ(testing::run_command({script("evolve.sh"), "--config", config.string(), "--societies", "1",
                                    "--wiring", wiring, "--domain", std::to_string(testing::private_domain()),
                                    "--run-dir", run_dir.string()},
                                   out, std::chrono::milliseconds(180000)),
              0)
        << out;
    EXPECT_NE(out.find("gen    2/2"), std::string::npos) << out;
    EXPECT_EQ(testing::read_text(run_dir / "champion.pbtxt"), testing::read_text(dir / "inprocess/champion.pbtxt"))
        << wiring;
    EXPECT_EQ(testing::read_text(run_dir / "generations.csv"), testing::read_text(dir / "inprocess/generations.csv"))
        << wiring;
    EXPECT_TRUE(std::filesystem::exists(run_dir / "evolver.log"));
    EXPECT_TRUE(std::filesystem::exists(run_dir / "ihu_s0_right_wheel.log"));
    EXPECT_TRUE(std::filesystem::exists(run_dir / "fitness.svg"));
  }
}

TEST(LauncherTest, CosyneAndCmaesGiveOneChampionInProcessOnWorkersAndOverDdsSocieties) {
  for (const std::string optimizer : {"cosyne", "cmaes"}) {
    ScratchDir dir("ihu_evolve_" + optimizer);
    const auto config = testing::write_tiny_experiment(dir / "tiny.pbtxt", 2, 4, 2, 2.0, optimizer);
    std::string out;
    for (const std::string workers : {"1", "2"}) {
      ASSERT_EQ(testing::run_command({(testing::bin_dir() / "evolver_node").string(), "evolve", "--inprocess",
                                      "--workers", workers, "--config", config.string(), "--run-dir",
                                      (dir / ("inprocess" + workers)).string()},
                                     out),
                0)
          << out;
    }
    const auto run_dir = dir / "dds";
    ASSERT_EQ(testing::run_command({script("evolve.sh"), "--config", config.string(), "--societies", "2",
                                    "--domain", std::to_string(testing::private_domain()), "--run-dir",
                                    run_dir.string()},
                                   out, std::chrono::milliseconds(180000)),
              0)
        << out;
    EXPECT_NE(out.find("gen    2/2"), std::string::npos) << out;
    const std::string champion = testing::read_text(dir / "inprocess1/champion.pbtxt");
    ASSERT_FALSE(champion.empty());
    for (const std::filesystem::path& run : {dir / "inprocess2", run_dir}) {
      EXPECT_EQ(testing::read_text(run / "champion.pbtxt"), champion) << optimizer << " " << run;
      EXPECT_EQ(testing::read_text(run / "generations.csv"), testing::read_text(dir / "inprocess1/generations.csv"))
          << optimizer << " " << run;
    }
  }
}

}  // namespace
}  // namespace ihu

namespace ihu {
namespace {

// Every launcher's flag without its value is one line and exit 2 (set -u made it "unbound
// variable", exit 1); a refused evolve.sh leaves no run directory behind.
TEST(LauncherTest, AFlagWithoutItsValueIsOneLineAndARefusedLaunchMakesNoRunDirectory) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"launch_scripts/evolve.sh", "--config"},        {"launch_scripts/society.sh", "--robot"},
      {"launch_scripts/run.sh", "--generations"},      {"launch_scripts/aibo_experiments.sh", "--seeds"},
      {"launch_scripts/park_runs.sh", "--runs-root"},  {"bench/kill_soak.sh", "--interval"},
      {"bench/society_bench.sh", "--robot"},           {"bench/real_time_bench.sh", "--episodes"}};
  for (const auto& [file, flag] : cases) {
    std::string out;
    std::vector<std::string> argv = {(testing::source_dir() / file).string()};
    if (file == "launch_scripts/park_runs.sh") argv.push_back("restore");
    argv.push_back(flag);
    EXPECT_EQ(testing::run_command(argv, out), 2) << file << ": " << out;
    const std::string name = std::filesystem::path(file).filename().string();
    EXPECT_EQ(out, name + ": " + flag + ": needs a value\n") << file;
  }
  ScratchDir dir("ihu_launch_refused");
  testing::write_text(dir / "no_robot.pbtxt", "generations: 1\n");
  std::string out;
  const auto run_dir = dir / "run";
  EXPECT_EQ(testing::run_command({script("evolve.sh"), "--config", (dir / "no_robot.pbtxt").string(), "--run-dir",
                                  run_dir.string()},
                                 out),
            2)
      << out;
  EXPECT_FALSE(std::filesystem::exists(run_dir)) << out;
}

}  // namespace
}  // namespace ihu
