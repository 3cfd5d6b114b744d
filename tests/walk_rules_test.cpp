// The four gait rules of the walking experiment on hand-made traces: each rule breaks exactly
// when it should, at the tick it should, and not when it is switched off.

#include "tasks/walk_rules.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "robot.pb.h"
#include "tasks/posture.hpp"
#include "tasks/task.hpp"
#include "tasks/walk.hpp"

namespace ihu::tasks {
namespace {

// A leg-less robot of the rules' devices: 0 lf_j1, 1 lf_j3, 2 lf_paw, 3 rf_paw, 4 lh_paw, 5 rh_paw.
WalkRuleSpec spec() {
  WalkRuleSpec s;
  s.j1 = {0};
  s.j3 = {1};
  s.front_paws = {2, 3};
  s.back_paws = {4, 5};
  s.settle_ticks = 2;
  return s;
}
const std::vector<std::string> kNames = {"lf_j1", "lf_j3", "lf_paw", "rf_paw", "lh_paw", "rh_paw"};

// Sony's stand (J1 -5 degrees, J3 30 degrees) with the given paws down.
std::vector<double> pose(int lf, int rf, int lh, int rh, double j1 = -0.087, double j3 = 0.524) {
  return {j1, j3, double(lf), double(rf), double(lh), double(rh)};
}

std::optional<RuleBreak> run(const std::vector<std::vector<double>>& trace, unsigned rules = kAllWalkRules) {
  WalkRules w(spec(), kNames, rules);
  for (std::size_t t = 0; t < trace.size(); ++t) w.observe(static_cast<uint32_t>(t), trace[t]);
  return w.broken();
}

TEST(WalkRulesTest, AStillStandKeepsEveryRule) {
  EXPECT_FALSE(run({pose(1, 1, 1, 1), pose(1, 1, 1, 1), pose(1, 1, 1, 1)}).has_value());
}

TEST(WalkRulesTest, RuleOneIsTheOpenJ1RangeEveryTick) {
  // inside up to the edge, then on the edge: the range is open
  const auto b = run({pose(1, 1, 1, 1, 0.26), pose(1, 1, 1, 1, -0.697), pose(1, 1, 1, 1, 0.261)});
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->rule, 1);
  EXPECT_EQ(b->tick, 2u);
  EXPECT_EQ(b->reason, "tick 2: lf_j1 at 0.2610 rad, outside (-0.698, 0.261)");
  EXPECT_EQ(run({pose(1, 1, 1, 1, -0.7)})->rule, 1);
  EXPECT_FALSE(run({pose(1, 1, 1, 1, -0.7)}, kAllWalkRules & ~1u).has_value());  // rule 1 off
}

TEST(WalkRulesTest, RuleTwoIsTheOpenJ3RangeEveryTick) {
  const auto b = run({pose(1, 1, 1, 1, -0.087, 1.65), pose(1, 1, 1, 1, -0.087, 1.7)});
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->rule, 2);
  EXPECT_EQ(b->tick, 1u);
  EXPECT_EQ(run({pose(1, 1, 1, 1, -0.087, 0.349)})->rule, 2);
  EXPECT_FALSE(run({pose(1, 1, 1, 1, -0.087, 0.349)}, 0b1101).has_value());  // rule 2 off
  // a joint out of both ranges: the first rule checked is reported
  EXPECT_EQ(run({pose(1, 1, 1, 1, 0.5, 2.0)})->rule, 1);
}

TEST(WalkRulesTest, RuleThreeWantsThreePawsDownAfterTheRobotHasLanded) {
  // two paws down while landing (ticks 0-1) is allowed; three down at tick 2 keeps it
  EXPECT_FALSE(run({pose(1, 0, 0, 1), pose(1, 1, 0, 1), pose(1, 1, 0, 1), pose(1, 1, 1, 1)}).has_value());
  const auto b = run({pose(1, 1, 1, 1), pose(1, 1, 1, 1), pose(1, 1, 1, 1), pose(0, 1, 0, 1)});
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->rule, 3);
  EXPECT_EQ(b->tick, 3u);
  EXPECT_EQ(b->reason, "tick 3: 2 paws down, fewer than 3");
  EXPECT_FALSE(run({pose(1, 1, 1, 1), pose(1, 1, 1, 1), pose(1, 1, 1, 1), pose(0, 1, 0, 1)}, 0b1011).has_value());
}

TEST(WalkRulesTest, RuleFourWantsABackPawToLiftAfterEachFrontPaw) {
  // a crawl: LF lifts, RH lifts, RF lifts, LH lifts (one paw up at a time)
  const std::vector<std::vector<double>> crawl = {
      pose(1, 1, 1, 1), pose(0, 1, 1, 1), pose(1, 1, 1, 1), pose(1, 1, 1, 0), pose(1, 1, 1, 1),
      pose(1, 0, 1, 1), pose(1, 1, 1, 1), pose(1, 1, 0, 1), pose(1, 1, 1, 1)};
  WalkRules w(spec(), kNames, kAllWalkRules);
  for (std::size_t t = 0; t < crawl.size(); ++t) w.observe(static_cast<uint32_t>(t), crawl[t]);
  EXPECT_FALSE(w.broken().has_value());
  EXPECT_EQ(w.lifts(), (std::vector<int>{2, 5, 3, 4}));
  // LF, then RF with no back paw in between: broken when RF lifts
  const auto b = run({pose(1, 1, 1, 1), pose(0, 1, 1, 1), pose(1, 1, 1, 1), pose(1, 0, 1, 1)});
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->rule, 4);
  EXPECT_EQ(b->tick, 3u);
  EXPECT_EQ(b->reason, "tick 3: rf_paw lifted after lf_paw with no back paw lifting in between");
  // the same front paw twice is no better
  EXPECT_EQ(run({pose(1, 1, 1, 1), pose(0, 1, 1, 1), pose(1, 1, 1, 1), pose(0, 1, 1, 1)})->rule, 4);
  // back paws may lift any number of times; a front lift left waiting at the end is kept
  EXPECT_FALSE(run({pose(1, 1, 1, 1), pose(1, 1, 0, 1), pose(1, 1, 1, 1), pose(1, 1, 0, 1), pose(1, 1, 1, 1),
                    pose(0, 1, 1, 1)})
                   .has_value());
  // a back paw lifting in the same tick as a front paw follows it
  EXPECT_FALSE(run({pose(1, 1, 1, 1), pose(0, 1, 1, 0), pose(1, 1, 1, 1), pose(1, 0, 1, 1)}, 0b1000).has_value());
  EXPECT_FALSE(run({pose(1, 1, 1, 1), pose(0, 1, 1, 1), pose(1, 1, 1, 1), pose(1, 0, 1, 1)}, 0b0111).has_value());
}

TEST(WalkRulesTest, ADebouncedPawSwitchChangesStateOnlyAfterHoldingItForItsTicks) {
  WalkRuleSpec debounced = spec();
  debounced.paw_debounce_ticks = 2;
  const auto judge = [&](const std::vector<std::vector<double>>& trace) {
    WalkRules w(debounced, kNames, kAllWalkRules);
    for (std::size_t t = 0; t < trace.size(); ++t) w.observe(static_cast<uint32_t>(t), trace[t]);
    return std::pair{w.broken(), w.lifts()};
  };
  // LF and RH up for one tick together (two paws down for a tick): no lift, nothing broken
  const auto [blip, blip_lifts] = judge({pose(1, 1, 1, 1), pose(1, 1, 1, 1), pose(1, 1, 1, 1),
                                         pose(0, 1, 1, 0), pose(1, 1, 1, 1), pose(1, 1, 1, 1)});
  EXPECT_FALSE(blip.has_value());
  EXPECT_TRUE(blip_lifts.empty());
  // held for two ticks: the lifts count at the second, where rule 3 breaks
  const auto [held, held_lifts] = judge({pose(1, 1, 1, 1), pose(1, 1, 1, 1), pose(1, 1, 1, 1),
                                         pose(0, 1, 1, 0), pose(0, 1, 1, 0), pose(1, 1, 1, 1)});
  ASSERT_TRUE(held.has_value());
  EXPECT_EQ(held->rule, 3);
  EXPECT_EQ(held->tick, 4u);
  EXPECT_EQ(held_lifts, (std::vector<int>{2, 5}));
  // a one-tick touch-down between two front lifts does not separate them; a two-tick one does
  EXPECT_FALSE(judge({pose(1, 1, 1, 1), pose(0, 1, 1, 1), pose(0, 1, 1, 1), pose(1, 1, 1, 1),
                      pose(0, 1, 1, 1), pose(0, 1, 1, 1), pose(1, 1, 1, 1), pose(1, 1, 1, 1)})
                   .first.has_value());
  const auto [twice, twice_lifts] =
      judge({pose(1, 1, 1, 1), pose(0, 1, 1, 1), pose(0, 1, 1, 1), pose(1, 1, 1, 1),
             pose(1, 1, 1, 1), pose(0, 1, 1, 1), pose(0, 1, 1, 1)});
  ASSERT_TRUE(twice.has_value());
  EXPECT_EQ(twice->rule, 4);
  EXPECT_EQ(twice->tick, 6u);
  // the undebounced rules see every tick
  EXPECT_EQ(run({pose(1, 1, 1, 1), pose(1, 1, 1, 1), pose(1, 1, 1, 1), pose(0, 1, 1, 0)})->rule, 3);
}

TEST(WalkRulesTest, TheFirstBrokenRuleIsKept) {
  // rule 4 breaks at tick 3, rule 1 at tick 4: rule 4 is reported
  const auto b = run({pose(1, 1, 1, 1), pose(0, 1, 1, 1), pose(1, 1, 1, 1), pose(1, 0, 1, 1), pose(1, 1, 1, 1, 0.3)});
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->rule, 4);
  EXPECT_EQ(b->tick, 3u);
}

// The same six devices as a robot's device list, roles set: what the walk task reads.
std::vector<DeviceInfo> devices() {
  const int roles[] = {schema::Device::SWING_ANGLE, schema::Device::KNEE_ANGLE, schema::Device::FRONT_FOOT,
                       schema::Device::FRONT_FOOT, schema::Device::HIND_FOOT, schema::Device::HIND_FOOT};
  std::vector<DeviceInfo> list;
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    DeviceInfo d;
    d.name = kNames[i];
    d.type = i < 2 ? schema::Device::JOINT_ANGLE : schema::Device::CONTACT;
    d.role = roles[i];
    list.push_back(d);
  }
  return list;
}

// One tick of a walk: the base at (x, y, z) heading `yaw`, the devices reading `readings`.
TickRecord tick(uint32_t t, double x, double y, double z, double yaw, std::vector<double> readings) {
  TickRecord r;
  r.tick = t;
  r.x_m = x;
  r.y_m = y;
  r.z_m = z;
  r.yaw_rad = yaw;
  r.devices = std::move(readings);
  return r;
}

TEST(WalkTaskTest, FitnessIsMeanHeightTimesForwardDistanceAlongTheFirstHeading) {
  // heading 90 degrees: forward is +y; the sideways drift in x does not count
  auto walk = make_task(kWalk, devices(), kAllWalkRules);
  walk->on_tick(tick(0, 0.0, 1.0, 0.14, 1.5707963267948966, pose(1, 1, 1, 1)));
  walk->on_tick(tick(1, 0.05, 1.1, 0.12, 0.3, pose(1, 1, 1, 1)));
  walk->on_tick(tick(2, 0.10, 1.3, 0.13, 0.3, pose(1, 1, 1, 1)));
  EXPECT_FALSE(walk->done());
  const TaskOutcome out = walk->finish();
  EXPECT_NEAR(out.fitness, 0.13 * 0.3, 1e-12);
  auto value = [&out](const std::string& name) {
    for (const auto& m : out.measurements) {
      if (m.name == name) return m.value;
    }
    ADD_FAILURE() << "no measurement " << name;
    return -1.0;
  };
  EXPECT_NEAR(value("walk_height_m"), 0.13, 1e-12);
  EXPECT_NEAR(value("walk_forward_m"), 0.3, 1e-12);
  EXPECT_EQ(value("rules_on"), 15);
  EXPECT_EQ(value("broken_rule"), 0);
  EXPECT_EQ(value("broken_tick"), -1);
}

TEST(WalkTaskTest, WalkingBackwardsScoresAsStandingStill) {
  auto walk = make_task(kWalk, devices(), kAllWalkRules);
  walk->on_tick(tick(0, 0.0, 0.0, 0.14, 0.0, pose(1, 1, 1, 1)));
  walk->on_tick(tick(1, -0.2, 0.0, 0.14, 0.0, pose(1, 1, 1, 1)));
  EXPECT_EQ(walk->finish().fitness, 0.0);
}

TEST(WalkTaskTest, ABrokenRuleZeroesTheFitnessAndEndsTheEpisodeOnlyWhenTheRuleIsOn) {
  const std::vector<std::vector<double>> trace = {pose(1, 1, 1, 1), pose(1, 1, 1, 1, 0.3), pose(1, 1, 1, 1)};
  for (unsigned rules : {kAllWalkRules, kAllWalkRules & ~1u}) {
    auto walk = make_task(kWalk, devices(), rules);
    bool ended_at_break = false;
    for (uint32_t t = 0; t < trace.size(); ++t) {
      walk->on_tick(tick(t, 0.1 * t, 0.0, 0.14, 0.0, trace[t]));
      if (walk->done()) {
        ended_at_break = t == 1;
        break;
      }
    }
    const TaskOutcome out = walk->finish();
    if (rules & 1u) {
      EXPECT_TRUE(ended_at_break);
      EXPECT_EQ(out.fitness, 0.0);
    } else {
      EXPECT_FALSE(walk->done());
      EXPECT_NEAR(out.fitness, 0.14 * 0.2, 1e-12);
    }
  }
}

// lifts_<paw>: each paw's own lifts, counted until the episode ends (the walk's per-IHU credit)
// A task outcome's measurement by name; -1 when it has none.
double measurement(const TaskOutcome& out, const std::string& name) {
  for (const auto& m : out.measurements)
    if (m.name == name) return m.value;
  return -1.0;
}

TEST(WalkTaskTest, EveryPawsLiftsAreMeasuredUntilTheEpisodeEnds) {
  // a crawl: lf, rh, rf, lh, then lf again; then rf, after lf with no back paw, breaks rule 4
  std::vector<std::vector<double>> trace(12, pose(1, 1, 1, 1));
  for (const auto& up : {pose(0, 1, 1, 1), pose(1, 1, 1, 0), pose(1, 0, 1, 1), pose(1, 1, 0, 1), pose(0, 1, 1, 1),
                         pose(1, 1, 1, 1)}) {
    trace.push_back(up);
    trace.push_back(pose(1, 1, 1, 1));
  }
  trace.push_back(pose(1, 0, 1, 1));  // rf after lf with no back paw between: rule 4
  trace.push_back(pose(1, 1, 1, 1));
  trace.push_back(pose(0, 1, 1, 1));  // after the end: not counted
  auto walk = make_task(kWalk, devices(), kAllWalkRules);
  for (uint32_t t = 0; t < trace.size() && !walk->done(); ++t)
    walk->on_tick(tick(t, 0.01 * t, 0.0, 0.14, 0.0, trace[t]));
  const TaskOutcome out = walk->finish();
  const auto measured = [&](const std::string& name) { return measurement(out, name); };
  EXPECT_EQ(measured("broken_rule"), 4.0);
  EXPECT_EQ(measured("broken_device"), 3.0);  // rf_paw, out of turn
  EXPECT_EQ(measured("lifts_lf_paw"), 2.0);
  EXPECT_EQ(measured("lifts_rf_paw"), 2.0);  // the second is the one that broke rule 4
  EXPECT_EQ(measured("lifts_lh_paw"), 1.0);
  EXPECT_EQ(measured("lifts_rh_paw"), 1.0);
  EXPECT_EQ(measured("front_lifts"), 4.0);
  EXPECT_EQ(measured("hind_lifts"), 2.0);
  // steps: the lifts that landed again; rf's second lift broke the rule and never landed
  EXPECT_EQ(measured("steps_lf_paw"), 2.0);
  EXPECT_EQ(measured("steps_rf_paw"), 1.0);
  EXPECT_EQ(measured("steps_lh_paw"), 1.0);
  EXPECT_EQ(measured("steps_rh_paw"), 1.0);
}

TEST(WalkTaskTest, APawsStepsAreItsSettledLiftsThatLandAgain) {
  // a bounce of lh on landing (ticks 3-4, before settle_ticks 10); then lh is lifted at tick 12
  // and held up to the end; rh steps twice; lf lifts once, then rh; lf lands after the end
  std::vector<std::vector<double>> trace(3, pose(1, 1, 1, 1));
  trace.push_back(pose(1, 1, 0, 1));
  trace.push_back(pose(1, 1, 1, 1));
  while (trace.size() < 12) trace.push_back(pose(1, 1, 1, 1));
  for (const auto& p : {pose(1, 1, 0, 1), pose(1, 1, 0, 1), pose(1, 1, 0, 1), pose(1, 1, 0, 1)})
    trace.push_back(p);
  const std::size_t held = trace.size();
  trace.resize(held + 8, pose(1, 1, 0, 1));
  // rh and lf may only lift while lh is down (three paws down): lh lands at held, lifts again after
  trace[held] = pose(1, 1, 1, 0);       // lh lands (its settled lift: a step), rh lifts
  trace[held + 1] = pose(1, 1, 1, 1);   // rh lands: a step
  trace[held + 2] = pose(1, 1, 1, 0);   // rh again
  trace[held + 3] = pose(1, 1, 1, 1);   // and lands: rh's second step
  trace[held + 4] = pose(0, 1, 1, 1);   // lf lifts ...
  trace[held + 5] = pose(1, 1, 0, 1);   // ... lands (a step), and lh lifts for good
  trace[held + 6] = pose(1, 1, 0, 1);
  trace[held + 7] = pose(1, 1, 0, 1);   // the episode ends with lh up: that lift is no step
  auto walk = make_task(kWalk, devices(), kAllWalkRules);
  for (uint32_t t = 0; t < trace.size(); ++t) walk->on_tick(tick(t, 0.01 * t, 0.0, 0.14, 0.0, trace[t]));
  ASSERT_FALSE(walk->done());
  const TaskOutcome out = walk->finish();
  const auto measured = [&](const std::string& name) { return measurement(out, name); };
  EXPECT_EQ(measured("lifts_lh_paw"), 2.0);  // the bounce is no lift after the landing
  EXPECT_EQ(measured("steps_lh_paw"), 1.0);  // the bounce landed, but before settling; the last lift never did
  EXPECT_EQ(measured("steps_rh_paw"), 2.0);
  EXPECT_EQ(measured("steps_lf_paw"), 1.0);
  EXPECT_EQ(measured("steps_rf_paw"), 0.0);
}

TEST(WalkTaskTest, TheTaskJudgesPawsThroughItsContactDebounce) {
  // two paws up for one tick after the landing (10 ticks): rule 3 broken on the raw switches,
  // not on switches debounced over two ticks
  std::vector<std::vector<double>> trace(12, pose(1, 1, 1, 1));
  trace.push_back(pose(0, 1, 1, 0));
  trace.push_back(pose(1, 1, 1, 1));
  for (uint32_t debounce : {1u, 2u}) {
    auto walk = make_task(kWalk, devices(), kAllWalkRules, debounce);
    for (uint32_t t = 0; t < trace.size(); ++t)
      walk->on_tick(tick(t, 0.1 * t, 0.0, 0.14, 0.0, trace[t]));
    EXPECT_EQ(walk->done(), debounce == 1) << debounce;
    EXPECT_EQ(walk->finish().fitness > 0, debounce == 2) << debounce;
  }
}

TEST(WalkTaskTest, JudgedOverTheWholeEpisodeTheRulesBecomeSharesOfIt) {
  // 20 ticks, landed by tick 10: lf and rh up together at 12-13 (rule 3 for 2 of the 10
  // judged ticks), lf_j1 out of range at 15 (rule 1 for 1 of 20), rf lifts at 16 and lf at 18
  // with no back lift between (rule 4 for 1 of the 3 front lifts)
  std::vector<std::vector<double>> trace(20, pose(1, 1, 1, 1));
  trace[12] = trace[13] = pose(0, 1, 1, 0);
  trace[15] = pose(1, 1, 1, 1, 0.3);
  trace[16] = pose(1, 0, 1, 1);
  trace[18] = pose(0, 1, 1, 1);
  const auto run_walk = [&](bool run_to_end) {
    auto walk = make_task(kWalk, devices(), kAllWalkRules, 1, run_to_end);
    uint32_t ran = 0;
    for (uint32_t t = 0; t < trace.size() && !walk->done(); ++t, ++ran)
      walk->on_tick(tick(t, 0.01 * t, 0.0, 0.14, 0.0, trace[t]));
    return std::make_pair(ran, walk->finish());
  };
  const auto [ran, out] = run_walk(true);
  EXPECT_EQ(ran, 20u);  // never ended early
  const auto measured = [&](const std::string& name) { return measurement(out, name); };
  EXPECT_EQ(out.fitness, 0.0);  // the task's fitness: a rule broke
  EXPECT_EQ(measured("broken_rule"), 3.0);
  EXPECT_EQ(measured("broken_tick"), 12.0);
  EXPECT_NEAR(measured("walk_soft_fitness"), 0.14 * 0.19 * (1 - 0.05) * (1 - 0.2) * (1 - 1.0 / 3), 1e-12);
  EXPECT_NEAR(measured("fault_share_lf_j1"), 1.0 / 20, 1e-12);
  EXPECT_EQ(measured("fault_share_lf_j3"), 0.0);
  EXPECT_NEAR(measured("fault_share_lf_paw"), 2.0 / 20, 1e-12);
  EXPECT_NEAR(measured("fault_share_rh_paw"), 2.0 / 20, 1e-12);
  EXPECT_EQ(measured("fault_share_rf_paw"), 0.0);  // up alone: three paws down
  EXPECT_EQ(measured("fault_share_lh_paw"), 0.0);
  // steps over the whole episode
  EXPECT_EQ(measured("steps_lf_paw"), 2.0);
  EXPECT_EQ(measured("steps_rf_paw"), 1.0);
  EXPECT_EQ(measured("steps_rh_paw"), 1.0);
  // the rules as shares of what was judged, on the rules object itself
  WalkRules rules(spec(), kNames, kAllWalkRules & ~8u);  // rule 4 off: no share
  for (uint32_t t = 0; t < trace.size(); ++t) rules.observe(t, trace[t]);
  EXPECT_NEAR(rules.broken_share(1), 1.0 / 20, 1e-12);
  EXPECT_EQ(rules.broken_share(2), 0.0);
  EXPECT_NEAR(rules.broken_share(3), 2.0 / 18, 1e-12);  // spec(): settled from tick 2
  EXPECT_EQ(rules.broken_share(4), 0.0);
  // by default the episode ends at the first break, and no shares are reported
  const auto [ran_default, out_default] = run_walk(false);
  EXPECT_EQ(ran_default, 13u);
  EXPECT_EQ(measurement(out_default, "walk_soft_fitness"), -1.0);
  EXPECT_EQ(measurement(out_default, "fault_share_lf_paw"), -1.0);
}

TEST(WalkTaskTest, AJointsSwingsAreItsReversalsAfterATenthOfARadianEachWay) {
  // lf_j1 from -0.087: +0.087 (not yet a move), +0.107 (moving up), on to 0.05, back 0.09 (not
  // yet), back 0.11 (a swing), on down, up 0.11 (a second swing); lf_j3 jitters by 0.05 (none)
  const std::vector<double> j1 = {-0.087, 0.0, 0.02, 0.05, -0.04, -0.06, -0.1, 0.01, 0.0};
  std::vector<std::vector<double>> trace;
  for (std::size_t t = 0; t < j1.size(); ++t) trace.push_back(pose(1, 1, 1, 1, j1[t], t % 2 ? 0.574 : 0.524));
  for (bool run_to_end : {true, false}) {
    auto walk = make_task(kWalk, devices(), kAllWalkRules, 1, run_to_end);
    for (uint32_t t = 0; t < trace.size(); ++t) walk->on_tick(tick(t, 0.0, 0.0, 0.14, 0.0, trace[t]));
    const TaskOutcome out = walk->finish();
    EXPECT_EQ(measurement(out, "swings_lf_j1"), run_to_end ? 2.0 : -1.0);  // only judged whole
    EXPECT_EQ(measurement(out, "swings_lf_j3"), run_to_end ? 0.0 : -1.0);
    EXPECT_EQ(measurement(out, "swings_lf_paw"), -1.0);  // not a joint
  }
}

TEST(WalkTaskTest, ARobotWithoutTheRolesIsRefusedNamingTheRole) {
  std::vector<DeviceInfo> list = devices();
  list[4].role = list[5].role = 0;
  try {
    make_task(kWalk, list, kAllWalkRules);
    FAIL() << "accepted a robot without hind feet";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "walk needs devices with role HIND_FOOT");
  }
  EXPECT_EQ(task_rule_count(kWalk), 4);
  EXPECT_EQ(task_rule_count(kStandUp), 0);
}

}  // namespace
}  // namespace ihu::tasks
