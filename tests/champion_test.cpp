// The shipped champions: their recorded fitness is reproduced exactly, and they keep their
// issue's bar: the two-wheeled one from a start never used in evolution (2 m in 60 s, no
// touch); the Aibo stand one for twice its evaluation time (>= 95 % of the stand height, a
// handful of movements, four paws down, every joint still at Sony's stand angles); the Aibo
// walk one keeps every gait rule for its 20 s.

#include "evolver_node/champion.hpp"

#include <gtest/gtest.h>

#include <algorithm>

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

const char* kAiboStand = "robots/aibo_ers7/champions/stand_seed1.pbtxt";

TEST(ChampionTest, AiboStandChampionReproducesItsFitness) {
  const LoadedChampion c = load_champion(testing::source_dir() / kAiboStand, testing::source_dir() / "robots");
  const auto starts = generation_starts(c.champion.experiment(), c.robot, c.champion.generation() - 1);
  ASSERT_EQ(starts.size(), 1u);
  EXPECT_EQ(run_inprocess(c, starts).front().fitness, c.champion.fitness());
}

TEST(ChampionTest, AiboStandChampionStandsStillForTwiceItsEvaluationTime) {
  const LoadedChampion c = load_champion(testing::source_dir() / kAiboStand, testing::source_dir() / "robots");
  schema::Experiment e = c.champion.experiment();
  e.mutable_task()->set_episode_s(20);
  const EpisodeResult r = run_inprocess(c, {default_episode(e, c.robot)}).front();
  EXPECT_EQ(r.ticks, 625u);
  EXPECT_GE(r.measurement("final_height_m"), 0.95 * 0.146);
  EXPECT_LE(r.measurement("movements", 1e9), 10.0);
  EXPECT_EQ(r.measurement("contacts_down", -1), 4.0);
  // Sony's stand: J1 -5, J2 3, J3 30 degrees on every leg (a step of 0.05 rad either way at most)
  const double deg = 3.14159265358979 / 180;
  for (const char* leg : {"lf", "rf", "lh", "rh"}) {
    const std::string p = std::string("final_") + leg;
    EXPECT_NEAR(r.measurement(p + "_j1_angle_rad", 9), -5 * deg, 0.06) << leg;
    EXPECT_NEAR(r.measurement(p + "_j2_angle_rad", 9), 3 * deg, 0.06) << leg;
    EXPECT_NEAR(r.measurement(p + "_j3_angle_rad", 9), 30 * deg, 0.06) << leg;
  }
}

const char* kAiboStandUp = "robots/aibo_ers7/champions/stand_up_seed3.pbtxt";

// The best stand-up of the three seeds (docs/results.md; not a solution: a crouch on four paws
// at 58 % of the stand height): its fitness bit for bit, from the lying pose.
TEST(ChampionTest, AiboStandUpChampionReproducesItsFitness) {
  const LoadedChampion c = load_champion(testing::source_dir() / kAiboStandUp, testing::source_dir() / "robots");
  const auto starts = generation_starts(c.champion.experiment(), c.robot, c.champion.generation() - 1);
  ASSERT_EQ(starts.size(), 1u);
  EXPECT_EQ(starts.front().pose, "lying");
  const EpisodeResult r = run_inprocess(c, starts).front();
  EXPECT_EQ(r.fitness, c.champion.fitness());
  EXPECT_EQ(r.ticks, 156u);  // 5 s of 32 ms ticks
  EXPECT_EQ(r.measurement("contacts_down", -1), 4.0);
}

// The best stand-up so far (docs/results.md, "Per-IHU CMA-ES"; not a solution: four paws at
// 87 % of the stand height, short of issue 16's 90 %), found by one CMA-ES per IHU: its
// fitness bit for bit from lying, on four paws, the trunk above the crouches of every ESP run.
// A stand-up champion from lying: its fitness bit for bit, on four paws; its final height.
double expect_stand_up_on_four_paws(const std::string& file) {
  SCOPED_TRACE(file);
  const LoadedChampion c = load_champion(testing::source_dir() / file, testing::source_dir() / "robots");
  const auto starts = generation_starts(c.champion.experiment(), c.robot, c.champion.generation() - 1);
  EXPECT_EQ(starts.size(), 1u);
  EXPECT_EQ(starts.front().pose, "lying");
  const EpisodeResult r = run_inprocess(c, starts).front();
  EXPECT_EQ(r.fitness, c.champion.fitness());
  EXPECT_EQ(r.measurement("contacts_down", -1), 4.0);
  return r.measurement("final_height_m", 0);
}

TEST(ChampionTest, AiboStandUpByPerIhuCmaesReproducesItsFitnessOnFourPaws) {
  EXPECT_GT(expect_stand_up_on_four_paws("robots/aibo_ers7/champions/stand_up_cmaes_per_ihu_seed1.pbtxt"), 0.12);
}

// The stand-up solved (issue 16's bar: four paws at >= 90 % of the stand, 0.131 m), by one
// CMA-ES per IHU with the task's own fitness weighted 5 (experiments/
// aibo_stand_up_cmaes_per_ihu_task5.pbtxt): each shipped seed's fitness bit for bit from lying.
TEST(ChampionTest, AiboStandUpsOfTheTaskWeightedPerIhuCmaesStandOnFourPawsAboveTheBar) {
  for (const char* file : {"robots/aibo_ers7/champions/stand_up_cmaes_per_ihu_task5_seed1.pbtxt",
                           "robots/aibo_ers7/champions/stand_up_cmaes_per_ihu_task5_seed2.pbtxt",
                           "robots/aibo_ers7/champions/stand_up_cmaes_per_ihu_task5_seed3.pbtxt"}) {
    EXPECT_GE(expect_stand_up_on_four_paws(file), 0.131) << file;
  }
}

// The best walks so far (docs/results.md), on the rigid model and on compliant paws: each
// one's fitness under the rules it was measured with, bit for bit, and every rule kept for
// the whole 20 s episode.
TEST(ChampionTest, AiboWalkChampionsReproduceTheirFitnessKeepingEveryRule) {
  for (const char* file : {"robots/aibo_ers7/champions/walk_seed1.pbtxt",
                           "robots/aibo_ers7_soft_paws/champions/walk_small_burst_seed1.pbtxt"}) {
    SCOPED_TRACE(file);
    const LoadedChampion c =
        load_champion(testing::source_dir() / file, testing::source_dir() / "robots");
    ASSERT_EQ(c.champion.rules(), 15u);  // all four rules
    auto starts = generation_starts(c.champion.experiment(), c.robot, c.champion.generation() - 1);
    ASSERT_EQ(starts.size(), 1u);
    starts.front().rules = c.champion.rules();
    const EpisodeResult r = run_inprocess(c, starts).front();
    EXPECT_EQ(r.fitness, c.champion.fitness());
    EXPECT_GT(r.fitness, 0.0);
    EXPECT_EQ(r.ticks, 625u);
    EXPECT_EQ(r.measurement("broken_rule", -1), 0.0);
  }
}

// The walk's bar (issue 16): every rule kept for the 20 s on the paw switches debounced over 2
// ticks, every paw stepping at least 5 times and at least 15 mm/s (0.3 m). Each shipped seed was
// found by CMA-ES over the goals of a hand-built society (clone_society --hand-built --search,
// docs/walk.md "A hand-built society, then a search"; the fast one from a 1.2 s crawl) and
// replays bit for bit.
TEST(ChampionTest, AiboWalksSearchedFromAHandBuiltSocietyMeetTheBar) {
  for (const char* file :
       {"robots/aibo_ers7_soft_paws_interpolated/champions/walk_hand_built_search_seed1.pbtxt",
        "robots/aibo_ers7_soft_paws_interpolated/champions/walk_hand_built_search_seed2.pbtxt",
        "robots/aibo_ers7_soft_paws_interpolated/champions/walk_hand_built_search_seed3.pbtxt",
        "robots/aibo_ers7_soft_paws_interpolated/champions/"
        "walk_hand_built_search_fast_seed2.pbtxt"}) {
    SCOPED_TRACE(file);
    const LoadedChampion c =
        load_champion(testing::source_dir() / file, testing::source_dir() / "robots");
    ASSERT_EQ(c.champion.rules(), 15u);
    ASSERT_EQ(c.champion.experiment().task().contact_debounce_ticks(), 2);
    auto starts = generation_starts(c.champion.experiment(), c.robot,
                                    std::max(0, c.champion.generation() - 1));
    ASSERT_EQ(starts.size(), 1u);
    starts.front().rules = c.champion.rules();
    const EpisodeResult r = run_inprocess(c, starts).front();
    EXPECT_EQ(r.fitness, c.champion.fitness());
    EXPECT_EQ(r.ticks, 625u);
    EXPECT_EQ(r.measurement("broken_rule", -1), 0.0);
    EXPECT_GE(r.measurement("forward_m"), 0.3);
    for (const char* paw : {"steps_lf_paw", "steps_rf_paw", "steps_lh_paw", "steps_rh_paw"}) {
      EXPECT_GE(r.measurement(paw, 0), 5.0) << paw;
    }
  }
}

}  // namespace
}  // namespace ihu::evolver
