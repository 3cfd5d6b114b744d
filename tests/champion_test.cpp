// The shipped two-wheeled champion: its recorded fitness is reproduced exactly, and it
// keeps the bar from a start never used in evolution (2 m in 60 s, no touch).

#include <gtest/gtest.h>

#include "evolver_node/champion.hpp"
#include "evolver_node/composer.hpp"
#include "evolver_node/experiment.hpp"
#include "society/input_error.hpp"
#include "test_support.hpp"

namespace ihu::evolver {
namespace {

const char* kChampion = "robots/two_wheeled/champions/avoid_seed2.pbtxt";

std::vector<EpisodeResult> run_inprocess(const LoadedChampion& c, const std::vector<EpisodeStart>& starts) {
  InProcessBus bus;
  InProcessSociety society(bus, c.robot, Wiring::kRelay, 0);
  Farm farm(bus, {c.robot.name});
  farm.wait_for_societies(1);
  std::vector<EvaluationRequest> requests;
  for (const auto& s : starts) requests.push_back(champion_request(c, s));
  return farm.run(requests);
}

TEST(ChampionTest, ItsRecordedFitnessIsReproducedExactly) {
  const LoadedChampion c = load_champion(testing::source_dir() / kChampion, testing::source_dir() / "robots");
  // the episodes of the generation that found it
  // (generations count from 1 in files, from 0 in the code)
  const auto starts = generation_starts(c.champion.experiment(), c.robot, c.champion.generation() - 1);
  const auto results = run_inprocess(c, starts);
  double sum = 0;
  for (const auto& r : results) sum += r.fitness;
  EXPECT_EQ(sum / static_cast<double>(results.size()), c.champion.fitness());
}

TEST(ChampionTest, DrivesTwoMetresInSixtySecondsFromAnUnseenStartWithoutTouching) {
  const LoadedChampion c = load_champion(testing::source_dir() / kChampion, testing::source_dir() / "robots");
  schema::Experiment e = c.champion.experiment();
  e.mutable_task()->set_episode_s(60);
  EpisodeStart start = default_episode(e, c.robot);
  start.pose = "elsewhere";
  const EpisodeResult r = run_inprocess(c, {start}).front();
  EXPECT_EQ(r.ticks, 1200u);
  EXPECT_GE(r.measurement("distance_m"), 2.0);
  EXPECT_EQ(r.measurement("obstacle_contact_ticks", -1), 0.0);
}

}  // namespace
}  // namespace ihu::evolver
