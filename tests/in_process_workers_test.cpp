// The in-process farm (evolver_node/composer.hpp InProcessWorkers): worker threads, each with a
// society of its own, evaluate a generation's episodes in parallel and give the run a single
// worker gives, file for file. bench/sanitizers.sh runs this test under ThreadSanitizer too.

#include "evolver_node/composer.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "evolver_node/evolution.hpp"
#include "evolver_node/experiment.hpp"
#include "test_support.hpp"
#include "tiny_experiment.hpp"

namespace ihu::evolver {
namespace {

TEST(InProcessWorkersTest, TwoAndThreeWorkersEvolveTheRunOneWorkerEvolves) {
  testing::ScratchDir dir("ihu_in_process_workers");
  const auto robots = testing::source_dir() / "robots";
  for (const std::string optimizer : {"esp", "cmaes_per_network"}) {
    SCOPED_TRACE(optimizer);
    const auto config = testing::write_tiny_experiment(dir / (optimizer + ".pbtxt"), 3, 4, 2, 2.0, optimizer);
    const schema::Experiment e = load_experiment(config, robots);
    const RobotDescription robot = load_robot(robots, e.robot());
    const auto run = [&](int workers) {
      const auto run_dir = dir / (optimizer + "_workers" + std::to_string(workers));
      InProcessWorkers evaluator(robot, Wiring::kRelay, workers);
      EXPECT_EQ(evaluator.workers(), workers);
      std::ostringstream log;
      EvolutionOptions options;
      options.run_dir = run_dir;
      options.progress = &log;
      const EvolutionSummary summary = evolve(e, robot, evaluator, options);
      EXPECT_EQ(summary.generations, 3) << log.str();
      EXPECT_GE(summary.evaluations, 3u * 8u) << log.str();  // 8 trials a generation, and any extras
      return std::make_pair(run_dir, summary.evaluations);
    };
    const auto [one, evaluations] = run(1);
    for (const int workers : {2, 3}) {
      const auto [many, many_evaluations] = run(workers);
      EXPECT_EQ(many_evaluations, evaluations);
      for (const char* f : {"champion.pbtxt", "generations.csv", "best_trials.csv"}) {
        EXPECT_EQ(testing::read_text(many / f), testing::read_text(one / f)) << workers << " workers: " << f;
      }
    }
    EXPECT_FALSE(testing::read_text(one / "champion.pbtxt").empty());
  }
}

}  // namespace
}  // namespace ihu::evolver
