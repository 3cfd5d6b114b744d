// Checkpoints: an evolution killed with SIGKILL at random moments and resumed each time ends
// with the same champion and per-generation files, byte for byte, as one left alone; a
// truncated or corrupt checkpoint is refused with one line, and the previous one still works.

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "champion.pb.h"
#include "experiment.pb.h"
#include "society/text_proto.hpp"
#include "test_support.hpp"
#include "tiny_experiment.hpp"

namespace ihu {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const char* const kRunFiles[] = {"champion.pbtxt", "generations.csv", "best_trials.csv"};

std::string evolver() { return (testing::bin_dir() / "evolver_node").string(); }

std::vector<std::string> fresh_run(const fs::path& config, const fs::path& run) {
  return {evolver(),       "evolve",    "--inprocess", "--config",
          config.string(), "--run-dir", run.string()};
}

std::vector<std::string> resume_run(const fs::path& run,
                                    const std::vector<std::string>& extra = {}) {
  std::vector<std::string> argv{evolver(), "evolve", "--inprocess", "--resume", run.string()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

class CheckpointTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir("ihu_checkpoint");
    config_ = testing::write_tiny_experiment(*dir_ / "tiny.pbtxt", 8, 8, 3, 2.0);
    std::string out;
    ASSERT_EQ(testing::run_command(fresh_run(config_, *dir_ / "reference"), out), 0) << out;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static void expect_same_as_reference(const fs::path& run) {
    for (const char* f : kRunFiles) {
      EXPECT_EQ(testing::read_text(run / f), testing::read_text(*dir_ / "reference" / f)) << f;
    }
  }

  static testing::ScratchDir* dir_;
  static fs::path config_;
};
testing::ScratchDir* CheckpointTest::dir_ = nullptr;
fs::path CheckpointTest::config_;

// Runs `config` into `run`, SIGKILLed at random moments (at least 3 times, each after the run
// wrote a checkpoint of its own) and resumed each time, until it finishes.
void run_with_kills(const fs::path& config, const fs::path& run, const fs::path& logs) {
  const uint64_t seed = std::random_device{}();
  std::printf("kill-moment seed %llu\n", static_cast<unsigned long long>(seed));
  std::mt19937_64 rng(seed);
  int kills = 0;
  bool done = false;
  for (int attempt = 0; attempt < 12 && !done; ++attempt) {
    const bool resume = fs::exists(run / "checkpoint.pb");
    const fs::path log =
        logs / (run.filename().string() + "_attempt" + std::to_string(attempt) + ".log");
    testing::Child child(resume ? resume_run(run) : fresh_run(config, run), log);
    ASSERT_GT(child.pid(), 0);
    if (kills < 4) {
      // kill once this run has written at least one checkpoint of its own
      const auto first = fs::exists(run / "checkpoint.pb")
                             ? fs::last_write_time(run / "checkpoint.pb")
                             : fs::file_time_type::min();
      for (int i = 0; i < 3000 && child.running(); ++i) {
        if (fs::exists(run / "checkpoint.pb") &&
            fs::last_write_time(run / "checkpoint.pb") != first)
          break;
        std::this_thread::sleep_for(5ms);
      }
      std::this_thread::sleep_for(
          std::chrono::milliseconds(std::uniform_int_distribution<int>(0, 900)(rng)));
      if (child.running()) {
        ::kill(child.pid(), SIGKILL);
        const int status = child.wait(10s);
        if (status == 0) {
          // the run finished between the check and the kill: it ended, not killed
          done = true;
          break;
        }
        ASSERT_EQ(status, -SIGKILL) << testing::read_text(log);
        ++kills;
        const std::string csv = testing::read_text(run / "generations.csv");
        std::printf("killed attempt %d with %ld generation line(s) written\n", attempt,
                    static_cast<long>(std::count(csv.begin(), csv.end(), '\n')) - 1);
        continue;
      }
    }
    ASSERT_EQ(child.wait(120s), 0) << testing::read_text(log);
    done = true;
  }
  ASSERT_TRUE(done);
  EXPECT_GE(kills, 3);
}

// TERM (and Ctrl-C) stop the evolver in an orderly way: it exits 128 + 15 within seconds with
// one line saying so, keeps its last checkpoint, and the resumed run ends as one left alone.
// Over DDS the stopped evolver and its society, stopped after it, leave no Fast DDS
// shared-memory file behind.
TEST_F(CheckpointTest, TermStopsTheEvolverInOrderAndTheResumedRunIsTheSame) {
  const fs::path run = *dir_ / "termed";
  const fs::path log = *dir_ / "termed.log";
  {
    testing::Child child(fresh_run(config_, run), log);
    for (int i = 0; i < 3000 && child.running() && !fs::exists(run / "checkpoint.pb"); ++i)
      std::this_thread::sleep_for(5ms);
    ASSERT_TRUE(child.running()) << "finished before it could be stopped: " << testing::read_text(log);
    const auto sent = std::chrono::steady_clock::now();
    ::kill(child.pid(), SIGTERM);
    EXPECT_EQ(child.wait(10s), 128 + SIGTERM) << testing::read_text(log);
    EXPECT_LT(std::chrono::steady_clock::now() - sent, 5s);
  }
  EXPECT_NE(testing::read_text(log).find("evolver_node: stopped by signal 15; an evolve run resumes from its last checkpoint"),
            std::string::npos)
      << testing::read_text(log);
  std::string out;
  ASSERT_EQ(testing::run_command(resume_run(run), out), 0) << out;
  expect_same_as_reference(run);
}

TEST_F(CheckpointTest, TermOfADdsEvolverLeavesNoSharedMemoryFilesBehind) {
  const auto shm_files = [] {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator("/dev/shm")) names.insert(e.path().filename().string());
    return names;
  };
  const std::string domain = std::to_string(testing::private_domain());
  // the files a participant makes stay while another participant that talked to it runs (its
  // port segments are shared), so what is counted is what is left once everything stopped
  const std::set<std::string> before = shm_files();
  testing::Child society({(testing::source_dir() / "launch_scripts/society.sh").string(), "--robot", "two_wheeled",
                          "--society", "0", "--domain", domain, "--pool", "termtest", "--run-dir",
                          (*dir_ / "term_society").string()},
                         *dir_ / "term_society.log");
  ASSERT_TRUE(testing::wait_for_society(*dir_ / "term_society", 4)) << testing::read_text(*dir_ / "term_society.log");
  const fs::path log = *dir_ / "term_dds.log";
  {
    testing::Child evolver_process({evolver(), "evolve", "--config", config_.string(), "--run-dir",
                                    (*dir_ / "term_dds").string(), "--domain", domain, "--pool", "termtest"},
                                   log);
    for (int i = 0; i < 3000 && evolver_process.running() && testing::read_text(log).find("gen ") == std::string::npos; ++i)
      std::this_thread::sleep_for(10ms);
    ASSERT_TRUE(evolver_process.running()) << testing::read_text(log);
    ::kill(evolver_process.pid(), SIGTERM);
    EXPECT_EQ(evolver_process.wait(10s), 128 + SIGTERM) << testing::read_text(log);
  }
  EXPECT_EQ(society.stop(), 0);
  std::vector<std::string> left;
  for (const std::string& f : shm_files()) {
    if (!before.count(f)) left.push_back(f);
  }
  EXPECT_TRUE(left.empty()) << left.size() << " new file(s) in /dev/shm, e.g. " << (left.empty() ? "" : left[0]);
}

TEST_F(CheckpointTest, KilledAtRandomMomentsAndResumedGivesTheSameRun) {
  run_with_kills(config_, *dir_ / "killed", dir_->path());
  expect_same_as_reference(*dir_ / "killed");
}

// The same for CoSyNE and CMA-ES: their whole state is in the checkpoint.
class OptimizerCheckpointTest : public ::testing::TestWithParam<std::string> {};

TEST_P(OptimizerCheckpointTest, KilledAtRandomMomentsAndResumedGivesTheSameRun) {
  testing::ScratchDir dir("ihu_checkpoint_" + GetParam());
  const fs::path config =
      testing::write_tiny_experiment(dir / "tiny.pbtxt", 8, 8, 3, 2.0, GetParam());
  std::string out;
  ASSERT_EQ(testing::run_command(fresh_run(config, dir / "reference"), out), 0) << out;
  EXPECT_NE(out.find(GetParam() == "cosyne" ? "CoSyNE" : "CMA-ES"), std::string::npos) << out;
  run_with_kills(config, dir / "killed", dir.path());
  for (const char* f : kRunFiles) {
    EXPECT_EQ(testing::read_text(dir / "killed" / f), testing::read_text(dir / "reference" / f))
        << f;
  }
}

INSTANTIATE_TEST_SUITE_P(CoSyNEAndCMAES, OptimizerCheckpointTest,
                         ::testing::Values("cosyne", "cmaes", "cmaes_per_network"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

TEST_F(CheckpointTest, ResumingAFinishedRunForMoreGenerationsExtendsIt) {
  const fs::path run = *dir_ / "short";
  std::string out;
  auto argv = fresh_run(config_, run);
  argv.insert(argv.end(), {"--generations", "3"});
  ASSERT_EQ(testing::run_command(argv, out), 0) << out;
  ASSERT_EQ(testing::run_command(resume_run(run, {"--generations", "8"}), out), 0) << out;
  EXPECT_NE(out.find("resumed"), std::string::npos) << out;
  EXPECT_EQ(testing::read_text(run / "generations.csv"),
            testing::read_text(*dir_ / "reference" / "generations.csv"));
  EXPECT_EQ(testing::read_text(run / "best_trials.csv"),
            testing::read_text(*dir_ / "reference" / "best_trials.csv"));
}

// The walk with its rules switched on during the run, in seconds: rule 1 after 2 generations
// (so the first generations score and the rescore has something to lower), rule 2 after one
// more, rules 3 and 4 not within the run.
fs::path write_tiny_walk(const fs::path& file) {
  schema::Experiment e;
  parse_text_proto(testing::source_dir() / "experiments/aibo_walk.pbtxt", e);
  e.set_generations(4);
  e.mutable_esp()->set_subpopulation_size(4);
  e.mutable_esp()->set_trials_per_neuron(2);
  e.mutable_task()->set_episode_s(1.0);
  e.mutable_task()->clear_rule_switch();
  auto* first = e.mutable_task()->add_rule_switch();
  first->set_rule(1);
  first->set_after_generations(2);
  auto* second = e.mutable_task()->add_rule_switch();
  second->set_rule(2);
  second->set_after_generations(1);
  for (int rule : {3, 4}) {  // not within the run
    auto* later = e.mutable_task()->add_rule_switch();
    later->set_rule(rule);
    later->set_after_generations(50);
  }
  write_text_proto(file, e);
  return file;
}

// The rule schedule beside a shaping (the per-IHU credits): the optimiser's best-ever is its
// shaped fitness and the champion the best trial by the task's own; at a switch each is measured
// again under the new rules, and the champion carries the rules it was measured under, so that
// evaluate replays its fitness (the champion's own networks, not the optimiser's best).
TEST_F(CheckpointTest, AShapedRuleScheduleMeasuresItsChampionAgainAndItReplays) {
  schema::Experiment e;
  parse_text_proto(write_tiny_walk(*dir_ / "walk.pbtxt"), e);
  auto* shaping = e.mutable_task()->mutable_shaping();
  shaping->set_weight(0);
  shaping->set_relay_weight(1);
  shaping->set_ihu_credit_weight(4);
  shaping->set_lift_credit_cap(10);
  shaping->set_fitness_weight(50);
  shaping->set_survival_weight(2);
  const fs::path config = *dir_ / "shaped_walk.pbtxt";
  write_text_proto(config, e);
  const fs::path run = *dir_ / "shaped";
  std::string out;
  ASSERT_EQ(testing::run_command(fresh_run(config, run), out), 0) << out;
  const auto at = out.find("evolve: after generation 2 rule 1 switched on");
  ASSERT_NE(at, std::string::npos) << out;
  const std::string line = out.substr(at, out.find('\n', at) - at);
  EXPECT_NE(line.find(", shaped "), std::string::npos) << line;
  EXPECT_NE(line.find("; the champion scores "), std::string::npos) << line;
  schema::Champion champion;
  parse_text_proto(run / "champion.pbtxt", champion);
  EXPECT_EQ(champion.rules(), 3u) << "rules 1 and 2 were on at the end";
  ASSERT_EQ(testing::run_command({evolver(), "evaluate", "--inprocess", "--champion",
                                  (run / "champion.pbtxt").string()},
                                 out),
            0)
      << out;
  const auto fitness_at = out.find("\"fitness\":");
  ASSERT_NE(fitness_at, std::string::npos) << out;
  EXPECT_EQ(std::stod(out.substr(fitness_at + 10)), champion.fitness()) << out;
  EXPECT_NE(out.find("\"rules\":\"1,2\""), std::string::npos) << out;
}

TEST_F(CheckpointTest, RuleSwitchesAreLoggedRescoreTheChampionAndSurviveAResume) {
  const fs::path config = write_tiny_walk(*dir_ / "walk.pbtxt");
  std::string reference_out, out;
  ASSERT_EQ(testing::run_command(fresh_run(config, *dir_ / "walk_reference"), reference_out), 0)
      << reference_out;
  // "after generation 2 rule 1 switched on (...); rules on: 1; the best team scores A under them
  // (was B)"
  const auto at = reference_out.find(
      "evolve: after generation 2 rule 1 switched on (2 generations since the start); "
      "rules on: 1; the best team scores ");
  ASSERT_NE(at, std::string::npos) << reference_out;
  const std::string line = reference_out.substr(at, reference_out.find('\n', at) - at);
  double rescored = -1, before = -1;
  ASSERT_EQ(std::sscanf(line.substr(line.find("scores ")).c_str(),
                        "scores %lf under them (was %lf)", &rescored, &before),
            2)
      << line;
  EXPECT_GT(before, 0) << "no rule, so a forward step scores: " << line;
  EXPECT_NE(reference_out.find("evolve: after generation 3 rule 2 switched on (1 generations since "
                               "the previous switch); "
                               "rules on: 1,2"),
            std::string::npos)
      << reference_out;

  // stopped after the first switch: the champion is the rescored one, and it replays to that
  const fs::path run = *dir_ / "walk_resumed";
  auto argv = fresh_run(config, run);
  argv.insert(argv.end(), {"--generations", "2"});
  ASSERT_EQ(testing::run_command(argv, out), 0) << out;
  const std::string champion = testing::read_text(run / "champion.pbtxt");
  EXPECT_NE(champion.find("rules: 1\n"), std::string::npos) << champion;
  ASSERT_EQ(testing::run_command({evolver(), "evaluate", "--inprocess", "--champion",
                                  (run / "champion.pbtxt").string()},
                                 out),
            0)
      << out;
  char expected[64];
  std::snprintf(expected, sizeof expected, "%.6g", rescored);
  const auto fitness_at = out.find("\"fitness\":");
  ASSERT_NE(fitness_at, std::string::npos) << out;
  char replayed[64];
  std::snprintf(replayed, sizeof replayed, "%.6g", std::stod(out.substr(fitness_at + 10)));
  EXPECT_STREQ(replayed, expected) << out;
  EXPECT_NE(out.find("\"rules\":\"1\""), std::string::npos) << out;

  // resumed past the second switch: the run's files as the uninterrupted run's
  ASSERT_EQ(testing::run_command(resume_run(run, {"--generations", "4"}), out), 0) << out;
  EXPECT_NE(out.find("rules on: 1 (3 switch(es) to come)"), std::string::npos) << out;
  for (const char* f : kRunFiles) {
    EXPECT_EQ(testing::read_text(run / f), testing::read_text(*dir_ / "walk_reference" / f)) << f;
  }
  // rules.csv: how every generation's episodes ended, under the rules on in it
  const std::string rules = testing::read_text(*dir_ / "walk_reference" / "rules.csv");
  EXPECT_EQ(testing::read_text(run / "rules.csv"), rules);
  // steps.csv: how much every generation's episodes stepped, one row per generation
  const std::string steps = testing::read_text(*dir_ / "walk_reference" / "steps.csv");
  EXPECT_EQ(testing::read_text(run / "steps.csv"), steps);
  EXPECT_EQ(steps.substr(0, steps.find('\n')),
            "generation,episodes,any_paw_stepped,every_paw_stepped,most_steps_of_least_paw,mean_steps_lf_paw,"
            "mean_steps_rf_paw,mean_steps_lh_paw,mean_steps_rh_paw");
  EXPECT_EQ(std::count(steps.begin(), steps.end(), '\n'), 5) << steps;
  std::istringstream lines(rules);
  std::string row;
  std::getline(lines, row);
  EXPECT_EQ(row,
            "generation,rules_on,episodes,kept,broke_1,broke_2,broke_3,broke_4,median_broken_tick,"
            "median_ticks");
  const int expected_rules[] = {0, 0, 1, 3};  // rule 1 after generation 2, rule 2 after 3
  for (int g = 1; g <= 4; ++g) {
    ASSERT_TRUE(std::getline(lines, row)) << rules;
    int generation = 0, on = 0, episodes = 0, kept = 0;
    std::array<int, 4> broke{};
    ASSERT_EQ(std::sscanf(row.c_str(), "%d,%d,%d,%d,%d,%d,%d,%d", &generation, &on, &episodes,
                          &kept, &broke[0], &broke[1], &broke[2], &broke[3]),
              8)
        << row;
    EXPECT_EQ(generation, g);
    EXPECT_EQ(on, expected_rules[g - 1]) << row;
    EXPECT_EQ(kept + broke[0] + broke[1] + broke[2] + broke[3], episodes) << row;
    for (int r = 0; r < 4; ++r) {
      if (!((on >> r) & 1)) {
        EXPECT_EQ(broke[static_cast<std::size_t>(r)], 0) << "rule " << r + 1 << " off: " << row;
      }
    }
    if (on == 0) {
      EXPECT_EQ(kept, episodes) << row;
    }
  }
  EXPECT_FALSE(std::getline(lines, row)) << rules;
  // and its plot, drawn every generation
  const std::string plot = testing::read_text(run / "rules.svg");
  EXPECT_NE(plot.find("kept every rule on"), std::string::npos);
  EXPECT_NE(plot.find("broke rule 4 (lifts)"), std::string::npos);
  EXPECT_EQ(plot.find("nan"), std::string::npos);
}

// The stand-up with a start-pose schedule, in seconds: three stages of one generation each
// (from Sony's stand a third, then two thirds of the way to lying, then lying itself).
fs::path write_tiny_stand_up_schedule(const fs::path& file) {
  schema::Experiment e;
  parse_text_proto(testing::source_dir() / "experiments/aibo_stand_up.pbtxt", e);
  e.set_generations(4);
  e.clear_target_fitness();
  e.mutable_esp()->set_subpopulation_size(4);
  e.mutable_esp()->set_trials_per_neuron(2);
  e.mutable_task()->set_episode_s(0.5);
  auto* schedule = e.mutable_task()->mutable_start_schedule();
  schedule->set_from_pose("stand");
  schedule->set_stages(3);
  schedule->set_advance_at_fitness(10);  // never: each stage ends after its generation
  schedule->set_max_generations_per_stage(1);
  write_text_proto(file, e);
  return file;
}

TEST_F(CheckpointTest, AStartScheduleAdvancesJudgesTheChampionFromTheTasksStartAndSurvivesAResume) {
  const fs::path config = write_tiny_stand_up_schedule(*dir_ / "stand_up_schedule.pbtxt");
  std::string reference_out, out;
  ASSERT_EQ(testing::run_command(fresh_run(config, *dir_ / "schedule_reference"), reference_out), 0)
      << reference_out;
  EXPECT_NE(
      reference_out.find(
          "evolve: after generation 1 stage 2 of 3 begins (1 generations in the stage): joints "
          "66.6667 % of the way from stand to lying; the best team scores "),
      std::string::npos)
      << reference_out;
  EXPECT_NE(reference_out.find(
                "evolve: after generation 2 stage 3 of 3 begins (1 generations in the stage): the "
                "task's own start, lying; the best team scores "),
            std::string::npos)
      << reference_out;
  // schedule.csv: the stage of every generation, and its best trial's fitness from lying
  const std::string schedule = testing::read_text(*dir_ / "schedule_reference" / "schedule.csv");
  std::istringstream rows(schedule);
  std::string row;
  std::getline(rows, row);
  EXPECT_EQ(row, "generation,stage,blend,best,best_trial_task_fitness,champion_fitness");
  const int expected_stage[] = {1, 2, 3, 3};
  double champion = -1;
  for (int g = 1; g <= 4; ++g) {
    ASSERT_TRUE(std::getline(rows, row)) << schedule;
    int generation = 0, stage = 0;
    double blend = 0, best = 0, task = 0;
    ASSERT_EQ(std::sscanf(row.c_str(), "%d,%d,%lf,%lf,%lf,%lf", &generation, &stage, &blend, &best,
                          &task, &champion),
              6)
        << row;
    EXPECT_EQ(generation, g);
    EXPECT_EQ(stage, expected_stage[g - 1]) << row;
    EXPECT_DOUBLE_EQ(blend, stage / 3.0) << row;
    if (stage == 3) {
      EXPECT_EQ(best, task) << "the last stage is the task itself: " << row;
    }
    EXPECT_GE(champion, task) << row;
  }
  EXPECT_FALSE(std::getline(rows, row)) << schedule;
  // the champion is judged from lying: evaluate (from the task's start) replays its fitness
  const fs::path reference_champion = *dir_ / "schedule_reference" / "champion.pbtxt";
  ASSERT_EQ(
      testing::run_command(
          {evolver(), "evaluate", "--inprocess", "--champion", reference_champion.string()}, out),
      0)
      << out;
  const auto fitness_at = out.find("\"fitness\":");
  ASSERT_NE(fitness_at, std::string::npos) << out;
  EXPECT_EQ(std::stod(out.substr(fitness_at + 10)), champion) << out;

  // stopped in stage 2 and resumed: the uninterrupted run's files
  const fs::path run = *dir_ / "schedule_resumed";
  auto argv = fresh_run(config, run);
  argv.insert(argv.end(), {"--generations", "2"});
  ASSERT_EQ(testing::run_command(argv, out), 0) << out;
  ASSERT_EQ(testing::run_command(resume_run(run, {"--generations", "4"}), out), 0) << out;
  for (const char* f : {"champion.pbtxt", "generations.csv", "best_trials.csv", "schedule.csv"}) {
    EXPECT_EQ(testing::read_text(run / f), testing::read_text(*dir_ / "schedule_reference" / f))
        << f;
  }
}

// task.shaping: the optimiser ranks by the shaped fitness (generations.csv), the champion is
// the best on the task's own fitness (evaluate replays it), and a resumed run is the same run.
TEST_F(CheckpointTest,
       ShapingRanksByTheShapedFitnessJudgesTheChampionOnTheTasksAndSurvivesAResume) {
  schema::Experiment e;
  parse_text_proto(testing::source_dir() / "experiments/aibo_stand_up_shaped.pbtxt", e);
  e.set_generations(3);
  e.clear_target_fitness();
  e.mutable_esp()->set_subpopulation_size(4);
  e.mutable_esp()->set_trials_per_neuron(2);
  e.mutable_task()->set_episode_s(0.5);
  const fs::path config = *dir_ / "stand_up_shaped.pbtxt";
  write_text_proto(config, e);
  std::string reference_out, out;
  ASSERT_EQ(testing::run_command(fresh_run(config, *dir_ / "shaped_reference"), reference_out), 0)
      << reference_out;
  EXPECT_NE(reference_out.find(
                "evolve: the optimiser ranks fitness + 1 x closeness to pose 'stand' (12 joints)"),
            std::string::npos)
      << reference_out;
  const fs::path champion_file = *dir_ / "shaped_reference" / "champion.pbtxt";
  schema::Champion champion;
  parse_text_proto(champion_file, champion);
  // the shaped best-ever adds a closeness in (0, 1] to a task fitness no higher than the champion's
  const auto generations = testing::read_text(*dir_ / "shaped_reference" / "generations.csv");
  const double best_ever =
      std::stod(generations.substr(generations.rfind(',', generations.rfind(',') - 1) + 1));
  EXPECT_GT(best_ever, champion.fitness()) << generations;
  EXPECT_LE(best_ever, champion.fitness() + 1.0) << generations;
  ASSERT_EQ(testing::run_command(
                {evolver(), "evaluate", "--inprocess", "--champion", champion_file.string()}, out),
            0)
      << out;
  const auto fitness_at = out.find("\"fitness\":");
  ASSERT_NE(fitness_at, std::string::npos) << out;
  EXPECT_EQ(std::stod(out.substr(fitness_at + 10)), champion.fitness()) << out;
  const auto line = reference_out.find("the task's own fitness: best trial ");
  EXPECT_NE(line, std::string::npos) << reference_out;

  const fs::path run = *dir_ / "shaped_resumed";
  auto argv = fresh_run(config, run);
  argv.insert(argv.end(), {"--generations", "1"});
  ASSERT_EQ(testing::run_command(argv, out), 0) << out;
  ASSERT_EQ(testing::run_command(resume_run(run, {"--generations", "3"}), out), 0) << out;
  for (const char* f : {"generations.csv", "best_trials.csv"}) {
    EXPECT_EQ(testing::read_text(run / f), testing::read_text(*dir_ / "shaped_reference" / f)) << f;
  }
  // the same champion (its file holds the experiment as run when it was found: the first part's
  // --generations 1, perhaps)
  schema::Champion resumed;
  parse_text_proto(run / "champion.pbtxt", resumed);
  resumed.clear_experiment();
  champion.clear_experiment();
  EXPECT_EQ(resumed.DebugString(), champion.DebugString());
}

TEST_F(CheckpointTest, DamagedCheckpointIsRefusedAndThePreviousOneStillWorks) {
  const fs::path run = *dir_ / "damaged";
  std::string out;
  auto argv = fresh_run(config_, run);
  argv.insert(argv.end(), {"--generations", "4"});
  ASSERT_EQ(testing::run_command(argv, out), 0) << out;
  const std::string good = testing::read_text(run / "checkpoint.pb");
  ASSERT_GT(good.size(), 100u);

  struct Damage {
    const char* name;
    std::string bytes;
    const char* says;
  };
  std::string flipped = good;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x5a);
  const Damage damages[] = {{"truncated", good.substr(0, good.size() * 2 / 3), "truncated"},
                            {"bit-flipped", flipped, "corrupt"},
                            {"empty", "", "bad header"},
                            {"foreign", std::string(200, 'x'), "bad header"}};
  for (const Damage& d : damages) {
    testing::write_text(run / "checkpoint.pb", d.bytes);
    ASSERT_EQ(testing::run_command(resume_run(run, {"--generations", "8"}), out), 2)
        << d.name << ": " << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << d.name << ": " << out;
    EXPECT_NE(out.find("checkpoint.pb: checkpoint: "), std::string::npos) << out;
    EXPECT_NE(out.find(d.says), std::string::npos) << d.name << ": " << out;
    EXPECT_EQ(testing::read_text(run / "checkpoint.pb"), d.bytes)
        << "a refused checkpoint is left as it is";
  }
  // the generation before is still there and continues the run
  ASSERT_EQ(testing::run_command(
                resume_run(run, {"--checkpoint", (run / "checkpoint.previous.pb").string(),
                                 "--generations", "8"}),
                out),
            0)
      << out;
  EXPECT_NE(out.find("after generation 3"), std::string::npos) << out;
  EXPECT_EQ(testing::read_text(run / "generations.csv"),
            testing::read_text(*dir_ / "reference" / "generations.csv"));
}

TEST_F(CheckpointTest, ParkedRunRestoredElsewhereContinuesIdentically) {
  // launch_scripts/park_runs.sh: a run stopped after 3 generations, archived, unpacked under
  // another root (another machine, a later session) and resumed ends as the uninterrupted run
  const fs::path run = *dir_ / "parked_src" / "tiny_run";
  std::string out;
  auto argv = fresh_run(config_, run);
  argv.insert(argv.end(), {"--generations", "3"});
  ASSERT_EQ(testing::run_command(argv, out), 0) << out;
  const std::string park = (testing::source_dir() / "launch_scripts/park_runs.sh").string();
  const fs::path store = *dir_ / "parked_store";
  ASSERT_EQ(testing::run_command({park, "save", run.string(), "--to", store.string()}, out), 0)
      << out;
  ASSERT_TRUE(fs::exists(store / "tiny_run.tar.xz")) << out;
  const fs::path elsewhere = *dir_ / "parked_dst";
  ASSERT_EQ(
      testing::run_command(
          {park, "restore", "--from", store.string(), "--runs-root", elsewhere.string()}, out),
      0)
      << out;
  EXPECT_FALSE(fs::exists(elsewhere / "tiny_run" / "checkpoint.previous.pb"));
  ASSERT_EQ(testing::run_command(resume_run(elsewhere / "tiny_run", {"--generations", "8"}), out),
            0)
      << out;
  // (the champion file records the generation count it was asked for, 3 then 8: the CSVs are
  // the comparison, as for any extended run)
  for (const char* f : {"generations.csv", "best_trials.csv"}) {
    EXPECT_TRUE(testing::read_text(elsewhere / "tiny_run" / f) ==
                testing::read_text(*dir_ / "reference" / f))
        << f;
  }
  // a second restore keeps the live run (its checkpoint is newer than the archive)
  const std::string live = testing::read_text(elsewhere / "tiny_run" / "checkpoint.pb");
  ASSERT_EQ(
      testing::run_command(
          {park, "restore", "--from", store.string(), "--runs-root", elsewhere.string()}, out),
      0)
      << out;
  EXPECT_NE(out.find("kept"), std::string::npos) << out;
  EXPECT_EQ(testing::read_text(elsewhere / "tiny_run" / "checkpoint.pb"), live);
  // a run directory without a checkpoint is refused with one line
  EXPECT_EQ(testing::run_command(
                {park, "save", (*dir_ / "no_such_run").string(), "--to", store.string()}, out),
            2);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
}

TEST_F(CheckpointTest, ResumeRefusesAConfigOrSeedAndAMissingCheckpoint) {
  std::string out;
  const fs::path run = *dir_ / "nothing";
  fs::create_directories(run);
  EXPECT_EQ(testing::run_command(resume_run(run), out), 2) << out;
  EXPECT_NE(out.find("no such file"), std::string::npos) << out;
  EXPECT_EQ(
      testing::run_command(resume_run(*dir_ / "reference", {"--config", config_.string()}), out), 2)
      << out;
  EXPECT_NE(out.find("--config"), std::string::npos) << out;
  EXPECT_EQ(testing::run_command(resume_run(*dir_ / "reference", {"--seed", "5"}), out), 2) << out;
  EXPECT_NE(out.find("--seed"), std::string::npos) << out;
}

}  // namespace
}  // namespace ihu
