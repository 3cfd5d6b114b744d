#include "evolver_node/experiment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "evolver_node/champion.hpp"
#include "evolver_node/checkpoint.hpp"
#include "society/input_error.hpp"
#include "society/text_proto.hpp"
#include "test_support.hpp"

namespace ihu::evolver {
namespace {

struct Loaded {
  RobotDescription robot = load_robot(testing::source_dir() / "robots", "two_wheeled");
  schema::Experiment experiment =
      load_experiment(testing::source_dir() / "experiments/two_wheeled_avoid.pbtxt",
                      testing::source_dir() / "robots");
};

// validate_experiment's message for `e` changed by `set`, or "" if it is taken.
std::string refusal_of(const schema::Experiment& e, const RobotDescription& robot,
                       const std::function<void(schema::Experiment&)>& set) {
  schema::Experiment k = e;
  set(k);
  try {
    validate_experiment(k, robot, "x.pbtxt");
  } catch (const InputError& err) {
    return std::string(err.what());
  }
  return std::string();
}

TEST(ExperimentTest, DefaultsAreTheIssuesTableOne) {
  schema::Experiment e;
  EXPECT_EQ(e.esp().hidden_units(), 8);
  EXPECT_EQ(e.esp().subpopulation_size(), 40);
  EXPECT_DOUBLE_EQ(e.esp().mutation_rate(), 0.4);
  EXPECT_EQ(e.esp().stagnation(), 20);
  EXPECT_EQ(e.esp().trials_per_neuron(), 10);
}

TEST(ExperimentTest, EveryShippedExperimentLoads) {
  int loaded = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(testing::source_dir() / "experiments")) {
    if (entry.path().extension() != ".pbtxt") continue;
    EXPECT_NO_THROW(load_experiment(entry.path(), testing::source_dir() / "robots"))
        << entry.path();
    ++loaded;
  }
  EXPECT_GE(loaded, 7);
}

TEST(ExperimentTest, TicksAndShapeFollowTheConfig) {
  Loaded l;
  EXPECT_EQ(episode_ticks(l.experiment), 300u);  // 15 s at 50 ms
  const NetworkShape shape = network_shape(l.experiment, l.robot);
  EXPECT_EQ(shape.inputs, 4);
  EXPECT_EQ(shape.hidden, 8);
}

TEST(ExperimentTest, RandomStartsAreSeededPerGenerationAndClearOfBoxes) {
  Loaded l;
  l.experiment.mutable_task()->set_random_starts(20);
  const auto a = generation_starts(l.experiment, l.robot, 3);
  const auto b = generation_starts(l.experiment, l.robot, 3);
  const auto c = generation_starts(l.experiment, l.robot, 4);
  ASSERT_EQ(a.size(), 22u);  // two configured starts first
  EXPECT_EQ(a[0].pose, "start");
  EXPECT_EQ(a[1].pose, "start_b");
  bool differs = false;
  for (std::size_t i = 2; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x_m, b[i].x_m);
    EXPECT_EQ(a[i].yaw_rad, b[i].yaw_rad);
    differs = differs || a[i].x_m != c[i].x_m;
    EXPECT_TRUE(a[i].place);
    // inside the walls, and 0.1 m from every box
    EXPECT_LT(std::fabs(a[i].x_m), 0.5 - 0.1 + 1e-9);
    EXPECT_LT(std::fabs(a[i].y_m), 0.5 - 0.1 + 1e-9);
    for (const auto& box : l.robot.spec.world().box()) {
      const bool inside = std::fabs(a[i].x_m - box.centre_m().x()) < box.size_m().x() / 2 &&
                          std::fabs(a[i].y_m - box.centre_m().y()) < box.size_m().y() / 2;
      EXPECT_FALSE(inside) << box.name();
    }
  }
  EXPECT_TRUE(differs);

  // no clearance asked for: still never inside a box (the world's bounding box is the walls'
  // outer edge, so a draw inside a wall is likely among 200)
  l.experiment.mutable_task()->set_start_clearance_m(0);
  l.experiment.mutable_task()->set_random_starts(200);
  for (const EpisodeStart& s : generation_starts(l.experiment, l.robot, 0)) {
    if (!s.place) continue;
    for (const auto& box : l.robot.spec.world().box()) {
      const double cs = std::cos(box.yaw_rad()), sn = std::sin(box.yaw_rad());
      const double dx = s.x_m - box.centre_m().x(), dy = s.y_m - box.centre_m().y();
      const bool inside = std::fabs(cs * dx + sn * dy) < box.size_m().x() / 2 &&
                          std::fabs(-sn * dx + cs * dy) < box.size_m().y() / 2;
      EXPECT_FALSE(inside) << box.name() << " " << s.x_m << "," << s.y_m;
    }
  }
  // a clearance no start can keep: refused when the experiment is loaded, naming the file
  l.experiment.mutable_task()->set_start_clearance_m(0.6);
  try {
    validate_experiment(l.experiment, l.robot, "x.pbtxt");
    ADD_FAILURE() << "accepted a clearance no start can keep";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "x.pbtxt: task.start_clearance_m: no free start found in the world of robot "
              "two_wheeled (value '0.6')");
  }
}

TEST(ExperimentTest, OutOfRangeFieldsAreNamed) {
  Loaded l;
  l.experiment.mutable_esp()->set_subpopulation_size(7);
  try {
    validate_experiment(l.experiment, l.robot, "x.pbtxt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("esp.subpopulation_size"), std::string::npos) << e.what();
  }
  Loaded m;
  m.experiment.mutable_task()->set_name("juggling");
  EXPECT_THROW(validate_experiment(m.experiment, m.robot, "x.pbtxt"), InputError);
  // sparse ESP: no more connections than the network has inputs (the two-wheeled robot: 4), a
  // pruning probability
  const auto refusal = [](const std::function<void(schema::EspConfig&)>& set) {
    Loaded k;
    set(*k.experiment.mutable_esp());
    try {
      validate_experiment(k.experiment, k.robot, "x.pbtxt");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(
      refusal([](schema::EspConfig& c) { c.set_init_connections(5); }).find("esp.init_connections"),
      std::string::npos);
  EXPECT_NE(refusal([](schema::EspConfig& c) { c.set_prune_rate(-0.1); }).find("esp.prune_rate"),
            std::string::npos);
  EXPECT_EQ(refusal([](schema::EspConfig& c) { c.set_init_connections(4); }), "");
}

// task.shaping: the closeness of the final joint angles to the pose, and its refusals.
TEST(ExperimentTest, ShapingMeasuresTheFinalAnglesClosenessToThePoseAndIsValidated) {
  const auto robots = testing::source_dir() / "robots";
  const RobotDescription aibo = load_robot(robots, "aibo_ers7");
  // JOINT_RANGE first: each joint scaled by its sensor's range, no term below 0
  schema::Experiment e =
      load_experiment(testing::source_dir() / "experiments/aibo_stand_up_shaped.pbtxt", robots);
  e.mutable_task()->mutable_shaping()->set_scale(schema::FitnessShaping::JOINT_RANGE);
  const std::optional<FitnessShaping> shaping = fitness_shaping(e, aibo);
  ASSERT_TRUE(shaping.has_value());
  ASSERT_EQ(shaping->joints.size(), 12u);
  EpisodeResult at_pose;
  at_pose.fitness = 0.25;
  for (const auto& j : shaping->joints) at_pose.measurements.push_back({j.measurement, j.pose_rad});
  EXPECT_DOUBLE_EQ(shaping->closeness(at_pose), 1.0);
  EXPECT_DOUBLE_EQ(shaping->fitness(at_pose), 1.25);
  // one joint half its range away, one beyond its range (0, not negative), one not measured
  EpisodeResult off = at_pose;
  off.measurements[0].value += 0.5 * shaping->joints[0].scale_rad;
  off.measurements[1].value -= 2 * shaping->joints[1].scale_rad;
  off.measurements.pop_back();
  EXPECT_DOUBLE_EQ(shaping->closeness(off), (12 - 0.5 - 1 - 1) / 12.0);

  // START_DISTANCE: a joint scores 0 where the start (lying) has it, 1 at the pose, -1 twice as
  // far away as at the start; a joint the start has near the pose is scaled by min_scale_rad
  schema::Experiment from_start = e;
  from_start.mutable_task()->mutable_shaping()->set_scale(schema::FitnessShaping::START_DISTANCE);
  from_start.mutable_task()->mutable_shaping()->set_min_scale_rad(0.25);
  const FitnessShaping progress = *fitness_shaping(from_start, aibo);
  EpisodeResult lying;
  for (const auto& j : aibo.pose("lying").joint())
    lying.measurements.push_back({"final_" + j.joint() + "_angle_rad", j.position_rad()});
  // every joint the start has away from the pose scores 0 there; the others (the front J3s, the
  // J2s) score by how near the pose they already are
  double expected = 0;
  for (const auto& j : progress.joints) {
    const double start = lying.measurement(j.measurement);
    const double term = 1 - std::fabs(start - j.pose_rad) / j.scale_rad;
    expected += j.scale_rad > 0.25 ? 0.0 : term;
    if (j.scale_rad > 0.25) {
      EXPECT_NEAR(term, 0.0, 1e-12) << j.measurement;
    }
  }
  EXPECT_NEAR(progress.closeness(lying), expected / 12, 1e-12);
  EXPECT_DOUBLE_EQ(progress.closeness(at_pose), 1.0);
  for (const auto& j : progress.joints) {
    if (j.measurement == "final_lh_j1_angle_rad") {
      EXPECT_NEAR(j.scale_rad, -0.0872665 + 2.0769418, 1e-6);
    }
    if (j.measurement == "final_lf_j3_angle_rad") {
      EXPECT_EQ(j.scale_rad, 0.25);  // lying's = stand's
    }
  }
  EpisodeResult far = at_pose;
  far.measurements[6].value += 2 * progress.joints[6].scale_rad;
  far.measurements[7].value += 5 * progress.joints[7].scale_rad;
  EXPECT_DOUBLE_EQ(progress.closeness(far), (10 - 1 - 1) / 12.0);

  // relay_weight: + relay_weight x (1 - the result's sensor_relay_error); a result without the
  // measurement counts as relaying nothing
  schema::Experiment relayed = from_start;
  relayed.mutable_task()->mutable_shaping()->set_relay_weight(2);
  const FitnessShaping with_relay = *fitness_shaping(relayed, aibo);
  EpisodeResult relaying = at_pose;
  relaying.measurements.push_back({"sensor_relay_error", 0.25});
  EXPECT_DOUBLE_EQ(with_relay.fitness(relaying), 0.25 + 1.0 + 2 * 0.75);
  EXPECT_DOUBLE_EQ(with_relay.fitness(at_pose), 0.25 + 1.0);

  // overshoot_scale_rad: past the pose, away from the start, a joint's term falls over it; a
  // joint the start has at the pose is past it on either side
  schema::Experiment overshooting = from_start;
  overshooting.mutable_task()->mutable_shaping()->set_overshoot_scale_rad(0.3);
  const FitnessShaping sharp = *fitness_shaping(overshooting, aibo);
  for (const auto& j : sharp.joints) {
    EpisodeResult moved = at_pose;
    for (auto& m : moved.measurements) {
      if (m.name == j.measurement) m.value += 0.15;  // lh_j1: lying is below the stand
    }
    EpisodeResult back = at_pose;
    for (auto& m : back.measurements) {
      if (m.name == j.measurement) m.value -= 0.15;
    }
    if (j.measurement == "final_lh_j1_angle_rad") {
      EXPECT_EQ(j.start_side, -1);
      EXPECT_DOUBLE_EQ(sharp.joint_term(moved, j), 0.5);
      EXPECT_DOUBLE_EQ(sharp.joint_term(back, j), 1 - 0.15 / j.scale_rad);
    }
    if (j.measurement == "final_lf_j1_angle_rad") {  // lying is above the stand
      EXPECT_EQ(j.start_side, 1);
      EXPECT_DOUBLE_EQ(sharp.joint_term(moved, j), 1 - 0.15 / j.scale_rad);
      EXPECT_DOUBLE_EQ(sharp.joint_term(back, j), 0.5);
    }
    if (j.measurement == "final_lf_j3_angle_rad") {
      EXPECT_EQ(j.start_side, 0);
      EXPECT_DOUBLE_EQ(sharp.joint_term(moved, j), 0.5);
      EXPECT_DOUBLE_EQ(sharp.joint_term(back, j), 0.5);
    }
  }

  // ihu_credit_weight: an actuator IHU of a pose joint is credited with its joint's term, a
  // sensor IHU with 1 - its own relay error (none measured: 0), the rest nothing
  schema::Experiment credited = relayed;
  credited.mutable_task()->mutable_shaping()->set_ihu_credit_weight(3);
  const FitnessShaping with_credit = *fitness_shaping(credited, aibo);
  ASSERT_EQ(with_credit.ihu_credit.size(), aibo.devices.size());
  EpisodeResult part = far;  // joints 6 and 7 at least twice lying's distance off the pose
  part.measurements.push_back({"relay_error_lh_j1_angle", 0.1});
  part.measurements.push_back({"relay_error_acc_z", 0.5});
  std::vector<double> credit(aibo.devices.size(), 1.0);
  with_credit.add_ihu_credit(part, credit);
  for (std::size_t i = 0; i < aibo.devices.size(); ++i) {
    const std::string& name = aibo.devices[i].name;
    const std::string final_angle = "final_" + name + "_angle_rad";
    double own = 0;  // a sensor without a relay error measured
    if (aibo.devices[i].kind == DeviceKind::kActuator) {
      const bool off_pose = final_angle == with_credit.joints[6].measurement ||
                            final_angle == with_credit.joints[7].measurement;
      own = off_pose ? 3 * -1.0 : 3 * 1.0;
    } else if (name == "lh_j1_angle") {
      own = 3 * 0.9;
    } else if (name == "acc_z") {
      own = 3 * 0.5;
    }
    EXPECT_DOUBLE_EQ(credit[i], 1.0 + own) << name;
  }
  EXPECT_DOUBLE_EQ(with_credit.fitness(part), with_relay.fitness(part));  // the trial's own

  // fitness_weight scales the task's own fitness and nothing else
  schema::Experiment weighted = relayed;
  weighted.mutable_task()->mutable_shaping()->set_fitness_weight(5);
  EpisodeResult scored = part;
  scored.fitness = 0.25;
  EXPECT_DOUBLE_EQ(fitness_shaping(weighted, aibo)->fitness(scored),
                   with_relay.fitness(scored) + 4 * 0.25);

  const auto refusal = [&](const std::function<void(schema::Experiment&)>& set) { return refusal_of(e, aibo, set); };
  EXPECT_EQ(refusal([](schema::Experiment&) {}), "");
  EXPECT_NE(refusal([](schema::Experiment& k) {
              k.mutable_task()->mutable_shaping()->set_pose("sitting");
            }).find("task.shaping.pose: robot aibo_ers7 has no such pose (value 'sitting')"),
            std::string::npos);
  EXPECT_NE(refusal([](schema::Experiment& k) {
              k.mutable_task()->mutable_shaping()->set_weight(0);
            }).find("task.shaping.weight"),
            std::string::npos);
  EXPECT_NE(refusal([](schema::Experiment& k) {
              k.mutable_task()->mutable_shaping()->set_scale(schema::FitnessShaping::JOINT_RANGE);
              k.mutable_task()->mutable_shaping()->set_overshoot_scale_rad(0.3);
            }).find("task.shaping.overshoot_scale_rad: needs scale: START_DISTANCE"),
            std::string::npos);
  EXPECT_NE(refusal([](schema::Experiment& k) {
              k.mutable_task()->mutable_shaping()->set_fitness_weight(0);
            }).find("task.shaping.fitness_weight"),
            std::string::npos);
  EXPECT_NE(refusal([](schema::Experiment& k) {
              k.mutable_task()->mutable_shaping()->set_ihu_credit_weight(-1);
            }).find("task.shaping.ihu_credit_weight"),
            std::string::npos);
  EXPECT_NE(refusal([](schema::Experiment& k) {
              k.mutable_task()->mutable_shaping()->set_ihu_credit_weight(1);
              k.clear_esp();
              k.mutable_optimizer()->mutable_cmaes();
            }).find("task.shaping.ihu_credit_weight: needs ESP or cmaes.per_network (CMA-ES credits whole trials"),
            std::string::npos);
  EXPECT_EQ(refusal([](schema::Experiment& k) {  // one CMA-ES per IHU credits each
              k.mutable_task()->mutable_shaping()->set_ihu_credit_weight(1);
              k.clear_esp();
              k.mutable_optimizer()->mutable_cmaes()->set_per_network(true);
            }),
            "");
  EXPECT_NE(refusal([](schema::Experiment& k) {
              k.clear_esp();
              k.mutable_optimizer()->mutable_cmaes()->set_per_network(true);
              k.mutable_optimizer()->mutable_cmaes()->set_restarts(true);
            }).find("optimizer.cmaes.restarts: not with per_network"),
            std::string::npos);
  EXPECT_NE(refusal([](schema::Experiment& k) {
              auto* sc = k.mutable_task()->mutable_start_schedule();
              sc->set_from_pose("stand");
              sc->set_stages(2);
              sc->set_advance_at_fitness(0.5);
            }).find("one way of helping the search per run"),
            std::string::npos);
  EXPECT_FALSE(fitness_shaping(
      load_experiment(testing::source_dir() / "experiments/aibo_stand_up.pbtxt", robots), aibo));
}

// lift_credit_cap: in the walk, an actuator IHU of a leg is credited with its paw's lifts up to
// the cap (contact_below_joint finds the paw from the URDF), a sensor with its relay, and the
// closeness needs no pose at weight 0
TEST(ExperimentTest, TheWalksLiftCreditPaysEachLegsActuatorsForTheirPawsLifts) {
  const auto robots = testing::source_dir() / "robots";
  const RobotDescription aibo = load_robot(robots, "aibo_ers7");
  EXPECT_EQ(aibo.devices[static_cast<std::size_t>(contact_below_joint(aibo, "lf_j1"))].name, "lf_paw");
  EXPECT_EQ(aibo.devices[static_cast<std::size_t>(contact_below_joint(aibo, "rh_j3"))].name, "rh_paw");
  EXPECT_EQ(contact_below_joint(aibo, "no_such_joint"), -1);
  const schema::Experiment e =
      load_experiment(testing::source_dir() / "experiments/aibo_walk_cmaes_per_ihu.pbtxt", robots);
  ASSERT_TRUE(e.task().shaping().lift_credit_cap() > 0);
  const FitnessShaping s = *fitness_shaping(e, aibo);
  EXPECT_TRUE(s.joints.empty());
  EpisodeResult r;
  r.fitness = 0.01;
  r.measurements = {{"lifts_lf_paw", 3}, {"lifts_rf_paw", 40}, {"relay_error_acc_x", 0.25},
                    {"sensor_relay_error", 0.5}};
  std::vector<double> credit(aibo.devices.size(), 0.0);
  s.add_ihu_credit(r, credit);
  const double w = e.task().shaping().ihu_credit_weight();
  const double cap = e.task().shaping().lift_credit_cap();
  for (std::size_t i = 0; i < aibo.devices.size(); ++i) {
    const std::string& name = aibo.devices[i].name;
    double own = 0;  // a sensor without its relay error measured, an actuator of no leg
    if (name.rfind("lf_j", 0) == 0 && aibo.devices[i].kind == DeviceKind::kActuator) own = 3 / cap;
    if (name.rfind("rf_j", 0) == 0 && aibo.devices[i].kind == DeviceKind::kActuator) own = 1;  // capped
    if (name == "acc_x") own = 0.75;
    EXPECT_DOUBLE_EQ(credit[i], w * own) << name;
  }
  EXPECT_DOUBLE_EQ(s.fitness(r), e.task().shaping().fitness_weight() * 0.01 + e.task().shaping().relay_weight() * 0.5);
  // the blame: the rule was broken by rf_j3's angle (rule 2): rf_j3's actuator loses 1, no other
  r.measurements.push_back({"broken_device", static_cast<double>(aibo.device_index("rf_j3_angle"))});
  std::vector<double> blamed(aibo.devices.size(), 0.0);
  s.add_ihu_credit(r, blamed);
  for (std::size_t i = 0; i < aibo.devices.size(); ++i)
    EXPECT_DOUBLE_EQ(blamed[i], credit[i] - (aibo.devices[i].name == "rf_j3" ? w : 0.0)) << aibo.devices[i].name;
  r.measurements.back().value = static_cast<double>(aibo.device_index("lh_paw"));  // rule 3 or 4: the leg
  std::fill(blamed.begin(), blamed.end(), 0.0);
  s.add_ihu_credit(r, blamed);
  for (std::size_t i = 0; i < aibo.devices.size(); ++i) {
    const bool leg = aibo.devices[i].kind == DeviceKind::kActuator && aibo.devices[i].name.rfind("lh_j", 0) == 0;
    EXPECT_DOUBLE_EQ(blamed[i], credit[i] - (leg ? w : 0.0)) << aibo.devices[i].name;
  }
  r.measurements.pop_back();
  // survival: the share of the episode that ran before a rule broke
  r.measurements.push_back({"time_s", 5.0});
  EXPECT_DOUBLE_EQ(s.fitness(r), e.task().shaping().fitness_weight() * 0.01 + e.task().shaping().relay_weight() * 0.5 +
                                     e.task().shaping().survival_weight() * 5.0 / 20.0);

  const auto refusal = [&](const std::function<void(schema::Experiment&)>& set) { return refusal_of(e, aibo, set); };
  EXPECT_EQ(refusal([](schema::Experiment&) {}), "");
  EXPECT_NE(refusal([](schema::Experiment& k) { k.mutable_task()->set_name("stand_up"); })
                .find("task.shaping.lift_credit_cap: needs task walk"),
            std::string::npos);
  EXPECT_NE(refusal([](schema::Experiment& k) { k.mutable_task()->mutable_shaping()->set_ihu_credit_weight(0); })
                .find("task.shaping.lift_credit_cap: needs ihu_credit_weight > 0"),
            std::string::npos);
  EXPECT_NE(refusal([](schema::Experiment& k) { k.mutable_task()->mutable_shaping()->set_lift_credit_cap(-1); })
                .find("task.shaping.lift_credit_cap"),
            std::string::npos);
}

TEST(ExperimentTest, TheWalksStepCreditAndGaitTermCountEveryPawsSteps) {
  const auto robots = testing::source_dir() / "robots";
  const schema::Experiment e =
      load_experiment(testing::source_dir() / "experiments/aibo_walk_cmaes_per_ihu_steps.pbtxt", robots);
  const RobotDescription aibo = load_robot(robots, e.robot());
  const schema::FitnessShaping& c = e.task().shaping();
  ASSERT_EQ(c.lift_credit_counts(), schema::FitnessShaping::STEPS);
  ASSERT_GT(c.gait_weight(), 0);
  const FitnessShaping s = *fitness_shaping(e, aibo);
  const double cap = c.lift_credit_cap(), w = c.ihu_credit_weight();
  EpisodeResult r;
  r.fitness = 0.02;
  // lh held up all along: one lift, no step; lf steps past the cap
  r.measurements = {{"lifts_lf_paw", 14}, {"steps_lf_paw", 13}, {"lifts_rf_paw", 4}, {"steps_rf_paw", 3},
                    {"lifts_lh_paw", 1},  {"steps_lh_paw", 0},  {"lifts_rh_paw", 6}, {"steps_rh_paw", 5},
                    {"sensor_relay_error", 0.5}, {"time_s", 20.0}};
  std::vector<double> credit(aibo.devices.size(), 0.0);
  s.add_ihu_credit(r, credit);
  for (std::size_t i = 0; i < aibo.devices.size(); ++i) {
    const std::string& name = aibo.devices[i].name;
    if (aibo.devices[i].kind != DeviceKind::kActuator) continue;
    const double own = name.rfind("lf_", 0) == 0 ? 1.0 : name.rfind("rf_", 0) == 0 ? 3 / cap
                       : name.rfind("rh_", 0) == 0 ? 5 / cap : 0.0;
    EXPECT_DOUBLE_EQ(credit[i], w * own) << name;
  }
  const double base = c.fitness_weight() * 0.02 + c.relay_weight() * 0.5 + c.survival_weight();
  EXPECT_DOUBLE_EQ(s.fitness(r), base);  // lh made no step: the least-stepping paw's share is 0
  r.measurements[5].value = 2;           // lh steps twice: now rf's 3 is not the least, lh's 2 is
  EXPECT_DOUBLE_EQ(s.fitness(r), base + c.gait_weight() * 2 / cap);
  for (auto& m : r.measurements)
    if (m.name.rfind("steps_", 0) == 0) m.value = 40;  // every paw past the cap
  EXPECT_DOUBLE_EQ(s.fitness(r), base + c.gait_weight());

  const auto refusal = [&](const std::function<void(schema::Experiment&)>& set) { return refusal_of(e, aibo, set); };
  EXPECT_EQ(refusal([](schema::Experiment&) {}), "");
  const auto no_cap = [](schema::Experiment& k) {
    k.mutable_task()->mutable_shaping()->clear_lift_credit_cap();
    k.mutable_task()->mutable_shaping()->set_ihu_credit_weight(0);
    k.mutable_task()->mutable_shaping()->set_pose("stand");
    k.mutable_task()->mutable_shaping()->set_weight(1);
  };
  EXPECT_NE(refusal(no_cap).find("task.shaping.gait_weight: needs lift_credit_cap > 0"), std::string::npos)
      << refusal(no_cap);
  EXPECT_NE(refusal([&](schema::Experiment& k) {
              no_cap(k);
              k.mutable_task()->mutable_shaping()->clear_gait_weight();
            }).find("task.shaping.lift_credit_counts: needs lift_credit_cap > 0 (value 'STEPS')"),
            std::string::npos);
  EXPECT_NE(refusal([](schema::Experiment& k) { k.mutable_task()->mutable_shaping()->set_gait_weight(-1); })
                .find("task.shaping.gait_weight"),
            std::string::npos);
}

TEST(ExperimentTest, SoftRulesRunEveryEpisodeToItsEndAndBlameALegByItsFaultShares) {
  const auto robots = testing::source_dir() / "robots";
  const schema::Experiment e =
      load_experiment(testing::source_dir() / "experiments/aibo_walk_cmaes_per_ihu_soft_rules.pbtxt", robots);
  const RobotDescription aibo = load_robot(robots, e.robot());
  const schema::FitnessShaping& c = e.task().shaping();
  ASSERT_GT(c.soft_rules_weight(), 0);
  for (const EpisodeStart& start : episode_starts(e, aibo)) EXPECT_TRUE(start.run_to_end);
  const FitnessShaping s = *fitness_shaping(e, aibo);
  const double cap = c.lift_credit_cap(), w = c.ihu_credit_weight();
  EpisodeResult r;
  r.fitness = 0;  // a rule broke
  r.measurements = {{"steps_lf_paw", 5}, {"steps_rf_paw", 10}, {"steps_lh_paw", 2}, {"steps_rh_paw", 4},
                    {"sensor_relay_error", 0.25}, {"time_s", 20.0}, {"walk_soft_fitness", 0.01},
                    {"fault_share_lf_j1_angle", 0.1}, {"fault_share_lf_j3_angle", 0.05},
                    {"fault_share_lf_paw", 0.2}, {"fault_share_rh_paw", 0.3},
                    {"broken_device", 0}};  // the first break's device is not the blame here
  EXPECT_DOUBLE_EQ(s.fitness(r), c.relay_weight() * 0.75 + c.gait_weight() * 2 / cap +
                                     c.soft_rules_weight() * 0.01);
  std::vector<double> credit(aibo.devices.size(), 0.0);
  s.add_ihu_credit(r, credit);
  for (std::size_t i = 0; i < aibo.devices.size(); ++i) {
    const std::string& name = aibo.devices[i].name;
    if (aibo.devices[i].kind != DeviceKind::kActuator) continue;
    // each actuator: its paw's steps less its paw's and its own joint's fault shares
    const double own = name == "lf_j1" ? 5 / cap - 0.2 - 0.1
                       : name == "lf_j2" ? 5 / cap - 0.2
                       : name == "lf_j3" ? 5 / cap - 0.2 - 0.05
                       : name.rfind("rf_", 0) == 0 ? 1.0
                       : name.rfind("lh_", 0) == 0 ? 2 / cap
                                                   : 4 / cap - 0.3;
    EXPECT_DOUBLE_EQ(credit[i], w * own) << name;
  }
  const auto refusal = [&](const std::function<void(schema::Experiment&)>& set) { return refusal_of(e, aibo, set); };
  EXPECT_EQ(refusal([](schema::Experiment&) {}), "");
  EXPECT_NE(refusal([](schema::Experiment& k) { k.mutable_task()->mutable_shaping()->set_soft_rules_weight(-1); })
                .find("task.shaping.soft_rules_weight"),
            std::string::npos);
  const std::string not_walk = refusal([](schema::Experiment& k) {
    k.mutable_task()->set_name("stand_up");
    k.mutable_task()->clear_contact_debounce_ticks();
    k.mutable_task()->mutable_shaping()->clear_lift_credit_cap();
    k.mutable_task()->mutable_shaping()->clear_gait_weight();
    k.mutable_task()->mutable_shaping()->clear_lift_credit_counts();
    k.mutable_task()->mutable_shaping()->set_ihu_credit_weight(0);
  });
  EXPECT_NE(not_walk.find("task.shaping.soft_rules_weight: needs task walk"), std::string::npos) << not_walk;
  // the swing credit: every actuator of a joint with an angle sensor is paid for its swings too
  schema::Experiment swinging = e;
  swinging.mutable_task()->mutable_shaping()->set_swing_credit_cap(10);
  r.measurements.push_back({"swings_lf_j1_angle", 4});
  r.measurements.push_back({"swings_rh_j2_angle", 25});  // past the cap
  std::vector<double> with_swings(aibo.devices.size(), 0.0);
  fitness_shaping(swinging, aibo)->add_ihu_credit(r, with_swings);
  for (std::size_t i = 0; i < aibo.devices.size(); ++i) {
    const std::string& name = aibo.devices[i].name;
    const double swings = name == "lf_j1" ? 0.4 : name == "rh_j2" ? 1.0 : 0.0;
    EXPECT_DOUBLE_EQ(with_swings[i], credit[i] + w * swings) << name;
  }
  EXPECT_NE(refusal([](schema::Experiment& k) { k.mutable_task()->mutable_shaping()->set_swing_credit_cap(-1); })
                .find("task.shaping.swing_credit_cap"),
            std::string::npos);
  const std::string no_soft = refusal([](schema::Experiment& k) {
    k.mutable_task()->mutable_shaping()->set_swing_credit_cap(10);
    k.mutable_task()->mutable_shaping()->clear_soft_rules_weight();
  });
  EXPECT_NE(no_soft.find("task.shaping.swing_credit_cap: needs soft_rules_weight > 0"), std::string::npos) << no_soft;
  // without soft rules the episodes end at their first break
  schema::Experiment hard = e;
  hard.mutable_task()->mutable_shaping()->clear_soft_rules_weight();
  EXPECT_FALSE(episode_starts(hard, aibo).front().run_to_end);
}

TEST(ExperimentTest, RuleSwitchesTurnTheWalkRulesOnInTheirOrder) {
  const auto robots = testing::source_dir() / "robots";
  const schema::Experiment e =
      load_experiment(testing::source_dir() / "experiments/aibo_walk.pbtxt", robots);
  ASSERT_EQ(e.task().rule_switch_size(), 3);
  EXPECT_EQ(rules_on(e, 0), 0b0001u);  // rule 1 from the start
  EXPECT_EQ(rules_on(e, 1), 0b0011u);
  EXPECT_EQ(rules_on(e, 3), 0b1111u);
  EXPECT_EQ(rules_text(rules_on(e, 2)), "1,2,3");
  EXPECT_EQ(rules_text(0), "none");
  EXPECT_EQ(episode_starts(e, load_robot(robots, "aibo_ers7")).front().rules, 1u);
  // after_generations counts from the previous switch; at_fitness on the best-ever
  std::string why;
  EXPECT_FALSE(rule_switch_due(e, 0, 4, true, 1.0, why));
  EXPECT_TRUE(rule_switch_due(e, 0, 5, true, 0.0, why));
  EXPECT_EQ(why, "5 generations since the start");
  EXPECT_FALSE(rule_switch_due(e, 3, 100, true, 1.0, why));  // none left
  schema::Experiment f = e;
  f.mutable_task()->mutable_rule_switch(1)->clear_after_generations();
  f.mutable_task()->mutable_rule_switch(1)->set_at_fitness(0.02);
  EXPECT_FALSE(rule_switch_due(f, 1, 50, true, 0.0199, why));
  EXPECT_FALSE(rule_switch_due(f, 1, 50, false, 0.5, why));  // no best yet
  EXPECT_TRUE(rule_switch_due(f, 1, 1, true, 0.02, why));
  EXPECT_EQ(why, "best fitness 0.02 reached 0.02");
  // a task without rules: nothing on, nothing to switch
  EXPECT_EQ(rules_on(Loaded{}.experiment, 0), 0u);
}

// the paper's rule schedule beside the per-IHU credits: the credits judge an episode under the
// rules that are on; a pose's closeness or soft rules beside the schedule are refused
TEST(ExperimentTest, TheRuleScheduleRunsBesideCreditsWithoutAPose) {
  const auto robots = testing::source_dir() / "robots";
  const schema::Experiment e = load_experiment(
      testing::source_dir() / "experiments/aibo_walk_cmaes_per_ihu_schedule.pbtxt", robots);
  const RobotDescription aibo = load_robot(robots, e.robot());
  ASSERT_EQ(e.task().rule_switch_size(), 3);
  EXPECT_EQ(rules_on(e, 0), 0b0001u);
  const auto starts = episode_starts(e, aibo);
  EXPECT_EQ(starts.front().rules, 1u);
  EXPECT_FALSE(starts.front().run_to_end);
  const auto shaping = fitness_shaping(e, aibo);
  ASSERT_TRUE(shaping);
  // a front leg's J1 actuator: its paw's steps, less 1 when its own joint broke a rule that is on
  EpisodeResult r;
  r.fitness = 0;
  r.measurements = {{"steps_lf_paw", 5}, {"broken_device", -1}};
  std::vector<double> kept(aibo.devices.size(), 0.0), broke(aibo.devices.size(), 0.0);
  shaping->add_ihu_credit(r, kept);
  int lf_j1 = -1, lf_j1_sensor = -1;
  for (std::size_t k = 0; k < aibo.devices.size(); ++k) {
    const schema::Device& dev = aibo.spec.device(static_cast<int>(k));
    if (dev.joint() != "lf_j1") continue;
    (dev.type() == schema::Device::JOINT_ANGLE ? lf_j1_sensor : lf_j1) = static_cast<int>(k);
  }
  ASSERT_GE(lf_j1, 0);
  ASSERT_GE(lf_j1_sensor, 0);
  EXPECT_DOUBLE_EQ(kept[static_cast<std::size_t>(lf_j1)], 4 * 0.5);
  r.measurements[1].value = lf_j1_sensor;
  shaping->add_ihu_credit(r, broke);
  EXPECT_DOUBLE_EQ(broke[static_cast<std::size_t>(lf_j1)], 4 * (0.5 - 1));

  const auto refusal = [&](const std::function<void(schema::Experiment&)>& set) {
    return refusal_of(e, aibo, set);
  };
  EXPECT_EQ(refusal([](schema::Experiment&) {}), "");
  EXPECT_NE(refusal([](schema::Experiment& k) {
              k.mutable_task()->mutable_shaping()->set_pose("stand");
            }).find("task.shaping.pose: set beside task.rule_switch"),
            std::string::npos);
  EXPECT_NE(refusal([](schema::Experiment& k) {
              k.mutable_task()->mutable_shaping()->set_soft_rules_weight(1);
            }).find("task.shaping.soft_rules_weight: set beside task.rule_switch"),
            std::string::npos);
}

TEST(ExperimentTest, NetworksLargerThanAChromosomeMessageAreRefused) {
  const auto robots = testing::source_dir() / "robots";
  RobotDescription big = load_robot(robots, "aibo_ers7");
  while (big.devices.size() < 64) big.devices.push_back(big.devices.back());  // 64 inputs
  schema::Experiment e =
      load_experiment(testing::source_dir() / "experiments/aibo_walk.pbtxt", robots);
  e.mutable_esp()->set_max_hidden_units(64);  // recurrent: 64 x (64 + 1 + 64 + 1) = 8320 weights
  try {
    validate_experiment(e, big, "x.pbtxt");
    ADD_FAILURE() << "accepted networks of 8320 weights";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              "x.pbtxt: esp.max_hidden_units: networks of 8320 weights exceed the 8192 a "
              "chromosome message "
              "carries (value '64')");
  }
  e.mutable_esp()->set_max_hidden_units(62);  // 62 x 128 = 7936
  EXPECT_NO_THROW(validate_experiment(e, big, "x.pbtxt"));
}

TEST(ExperimentTest, BadRuleSwitchesAreNamed) {
  const auto robots = testing::source_dir() / "robots";
  const RobotDescription aibo = load_robot(robots, "aibo_ers7");
  const schema::Experiment walk =
      load_experiment(testing::source_dir() / "experiments/aibo_walk.pbtxt", robots);
  const auto message = [&](const schema::Experiment& e, const RobotDescription& robot) {
    try {
      validate_experiment(e, robot, "x.pbtxt");
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  schema::Experiment e = walk;
  e.mutable_task()->mutable_rule_switch(2)->set_rule(5);
  EXPECT_NE(message(e, aibo).find("task.rule_switch[2].rule"), std::string::npos)
      << message(e, aibo);
  e = walk;
  e.mutable_task()->mutable_rule_switch(2)->set_rule(2);
  EXPECT_NE(message(e, aibo).find("switched on twice"), std::string::npos) << message(e, aibo);
  e = walk;
  e.mutable_task()->mutable_rule_switch(0)->clear_after_generations();
  EXPECT_NE(message(e, aibo).find("needs after_generations or at_fitness"), std::string::npos)
      << message(e, aibo);
  e = walk;
  e.mutable_task()->mutable_rule_switch(0)->set_after_generations(0);
  EXPECT_NE(message(e, aibo).find("task.rule_switch[0].after_generations"), std::string::npos);
  Loaded l;
  l.experiment.mutable_task()->add_rule_switch()->set_rule(1);
  EXPECT_NE(message(l.experiment, l.robot).find("has no rules to switch"), std::string::npos)
      << message(l.experiment, l.robot);
  // the contact debounce: 1..100 ticks, and only for a task that judges contacts
  e = walk;
  e.mutable_task()->set_contact_debounce_ticks(0);
  EXPECT_NE(message(e, aibo).find("task.contact_debounce_ticks"), std::string::npos)
      << message(e, aibo);
  e.mutable_task()->set_contact_debounce_ticks(2);
  EXPECT_EQ(message(e, aibo), "accepted");
  EXPECT_EQ(episode_starts(e, aibo).at(0).contact_debounce_ticks, 2u);
  EXPECT_EQ(episode_starts(walk, aibo).at(0).contact_debounce_ticks, 1u);
  Loaded still;
  still.experiment.mutable_task()->set_contact_debounce_ticks(2);
  EXPECT_NE(message(still.experiment, still.robot).find("judges no contacts"), std::string::npos)
      << message(still.experiment, still.robot);
  // the physics block: every field checked and named, and carried by every episode
  for (const auto& [field, damage] :
       std::vector<std::pair<std::string, std::function<void(schema::PhysicsConfig&)>>>{
           {"physics.solver_iterations",
            [](schema::PhysicsConfig& p) { p.set_solver_iterations(0); }},
           {"physics.solver_residual_threshold",
            [](schema::PhysicsConfig& p) { p.set_solver_residual_threshold(std::nan("")); }},
           {"physics.contact_erp", [](schema::PhysicsConfig& p) { p.set_contact_erp(-0.1); }},
           {"physics.collision_margin_m",
            [](schema::PhysicsConfig& p) { p.set_collision_margin_m(1.0); }}}) {
    e = walk;
    damage(*e.mutable_physics());
    EXPECT_NE(message(e, aibo).find(field), std::string::npos) << message(e, aibo);
  }
  EXPECT_EQ(episode_starts(walk, aibo).at(0).physics.solver_iterations,
            10);  // the old settings by default
  EXPECT_EQ(episode_starts(walk, aibo).at(0).physics.collision_margin_m, 0.0005);
  e = walk;
  e.mutable_physics()->set_solver_iterations(5);
  e.mutable_physics()->set_contact_erp(0.3);
  EXPECT_EQ(message(e, aibo), "accepted");
  EXPECT_EQ(episode_starts(e, aibo).at(0).physics.solver_iterations, 5);
  EXPECT_EQ(episode_starts(e, aibo).at(0).physics.contact_erp, 0.3);
  // the walk on a robot without gait roles
  Loaded two;
  schema::Experiment w = two.experiment;
  w.mutable_task()->set_name("walk");
  EXPECT_NE(message(w, two.robot).find("walk needs devices with role SWING_ANGLE"),
            std::string::npos)
      << message(w, two.robot);
}

TEST(ExperimentTest, CheckpointsKeepTheEspPhases) {
  esp::EspParams p;
  p.hidden_units = 3;
  p.subpopulation_size = 12;
  p.stagnation = 2;
  p.phases = true;
  esp::Esp e(p, 1, esp::NeuronLayout{3, true, 1}, 4);
  for (int g = 0; g < 9; ++g)
    e.tell(std::vector<double>(e.trials().size(), e.lesion_generation() ? 0.5 : 1.0));
  const esp::EspState before = e.state();
  ASSERT_TRUE(before.has_centre);
  ASSERT_FALSE(before.phase_neurons.empty());
  schema::Checkpoint c;
  store_esp_state(before, c);
  const esp::EspState after = load_esp_state(c);
  EXPECT_EQ(after.phase_has_best, before.phase_has_best);
  EXPECT_EQ(after.phase_best_fitness, before.phase_best_fitness);
  EXPECT_EQ(after.phase_gain, before.phase_gain);
  EXPECT_EQ(after.has_centre, before.has_centre);
  EXPECT_EQ(after.phase_neurons, before.phase_neurons);
  EXPECT_EQ(after.centre_neurons, before.centre_neurons);
  // a run without phases writes none of it
  schema::Checkpoint plain;
  store_esp_state(esp::Esp(esp::EspParams{}, 1, 3, 4).state(), plain);
  EXPECT_FALSE(plain.has_phase_has_best());
  EXPECT_EQ(plain.centre_neuron_size(), 0);
}

// Validation message of an experiment ("" if it passes).
std::string refusal(const schema::Experiment& e, const RobotDescription& robot) {
  try {
    validate_experiment(e, robot, "x.pbtxt");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(ExperimentTest, TheOptimizerBlockChoosesCosyneOrCmaesAndIsValidated) {
  Loaded l;
  schema::Experiment e = l.experiment;
  EXPECT_EQ(optimizer_name(e), "esp");
  EXPECT_EQ(refusal(e, l.robot), "");
  // beside the top-level esp block: refused
  e.mutable_optimizer()->mutable_cosyne();
  EXPECT_NE(refusal(e, l.robot).find("x.pbtxt: optimizer: set beside the top-level esp block"),
            std::string::npos)
      << refusal(e, l.robot);
  e.clear_esp();
  EXPECT_EQ(refusal(e, l.robot), "");
  EXPECT_EQ(optimizer_name(e), "cosyne");
  EXPECT_EQ(hidden_units(e), 8);
  const auto cosyne = make_optimizer(e, network_shape(e, l.robot));
  EXPECT_EQ(cosyne->name(), "cosyne");
  EXPECT_EQ(cosyne->trial_count(), 40);  // CoSyNE's default population
  e.mutable_optimizer()->mutable_cosyne()->set_population_size(3);
  EXPECT_NE(refusal(e, l.robot)
                .find("optimizer.cosyne.population_size: must be in [4, 100000] (value '3')"),
            std::string::npos)
      << refusal(e, l.robot);
  e.mutable_optimizer()->mutable_cosyne()->set_population_size(20);
  e.mutable_optimizer()->mutable_cosyne()->set_parent_fraction(0.5);
  EXPECT_NE(refusal(e, l.robot).find("optimizer.cosyne.parent_fraction"), std::string::npos)
      << refusal(e, l.robot);
  e.mutable_optimizer()->mutable_cmaes()->set_hidden_units(2);
  EXPECT_EQ(refusal(e, l.robot), "");
  const NetworkShape shape = network_shape(e, l.robot);
  EXPECT_EQ(shape.hidden, 2);
  const auto cmaes = make_optimizer(e, shape);
  EXPECT_EQ(cmaes->name(), "cmaes");
  // 4 networks x 2 units x (4 inputs + bias + output) = 48 weights: 4 + floor(3 ln 48) = 15
  EXPECT_EQ(cmaes->trial_count(), 15);
  EXPECT_EQ(cmaes->trial_weights(0, 3).size(), 12u);
  e.mutable_optimizer()->mutable_cmaes()->set_initial_sigma(std::nan(""));
  EXPECT_NE(refusal(e, l.robot).find("optimizer.cmaes.initial_sigma"), std::string::npos)
      << refusal(e, l.robot);
  e.mutable_optimizer()->mutable_cmaes()->set_initial_sigma(0.5);
  e.mutable_optimizer()->mutable_cmaes()->set_population(1);
  EXPECT_NE(
      refusal(e, l.robot).find("optimizer.cmaes.population: must be in [2, 100000] (value '1')"),
      std::string::npos)
      << refusal(e, l.robot);
  e.mutable_optimizer()->clear_algorithm();
  EXPECT_NE(refusal(e, l.robot).find("optimizer: needs one of esp, cosyne or cmaes"),
            std::string::npos)
      << refusal(e, l.robot);
  // optimizer { esp { ... } } is the top-level esp block
  *e.mutable_optimizer()->mutable_esp() = l.experiment.esp();
  e.mutable_optimizer()->mutable_esp()->set_subpopulation_size(7);
  EXPECT_NE(refusal(e, l.robot).find("optimizer.esp.subpopulation_size: must be even"),
            std::string::npos)
      << refusal(e, l.robot);
}

// optimizer.cmaes.initial_champion: CMA-ES starts from a champion's weights (every instance
// from its network's with per_network); a name outside the robot's champions/, a missing file
// and a champion of another shape are refused, naming the field
TEST(ExperimentTest, AWarmStartBeginsAtItsChampionAndAMismatchedOneIsRefused) {
  namespace fs = std::filesystem;
  testing::ScratchDir dir("ihu_warm_start");
  fs::create_directories(dir / "robots");
  fs::copy(testing::source_dir() / "robots/two_wheeled", dir / "robots/two_wheeled",
           fs::copy_options::recursive);
  const RobotDescription robot = load_robot(dir / "robots", "two_wheeled");
  schema::Experiment e = load_experiment(
      testing::source_dir() / "experiments/two_wheeled_avoid.pbtxt", dir / "robots");
  e.clear_esp();
  e.mutable_optimizer()->mutable_cmaes()->set_hidden_units(2);
  const NetworkShape shape = network_shape(e, robot);
  std::vector<std::vector<double>> weights(static_cast<std::size_t>(shape.inputs));
  for (std::size_t n = 0; n < weights.size(); ++n) {
    for (int k = 0; k < shape.weight_count(); ++k)
      weights[n].push_back(0.5 * static_cast<double>(n) - 0.01 * k);
  }
  fs::create_directories(dir / "robots/two_wheeled/champions");
  const std::vector<int> hidden(weights.size(), shape.hidden);
  write_text_proto(dir / "robots/two_wheeled/champions/start.pbtxt",
                   make_champion(e, robot, shape, weights, hidden, 0.5, 3));
  e.mutable_optimizer()->mutable_cmaes()->set_initial_champion("start.pbtxt");
  e.mutable_optimizer()->mutable_cmaes()->set_initial_sigma(1e-9);
  for (const bool per_network : {false, true}) {
    e.mutable_optimizer()->mutable_cmaes()->set_per_network(per_network);
    ASSERT_EQ(refusal(e, robot), "");
    const auto cmaes = make_optimizer(e, shape, &robot);
    EXPECT_NE(cmaes->describe().find("mean0 given"), std::string::npos) << cmaes->describe();
    for (int t = 0; t < cmaes->trial_count(); ++t) {
      for (int n = 0; n < shape.inputs; ++n) {
        const std::vector<double> w = cmaes->trial_weights(t, n);
        ASSERT_EQ(w.size(), weights[static_cast<std::size_t>(n)].size());
        for (std::size_t k = 0; k < w.size(); ++k)
          EXPECT_NEAR(w[k], weights[static_cast<std::size_t>(n)][k], 1e-7);
      }
    }
    EXPECT_THROW(make_optimizer(e, shape), std::invalid_argument);  // without the robot
  }
  const auto refused = [&](const std::string& name) {
    schema::Experiment k = e;
    k.mutable_optimizer()->mutable_cmaes()->set_initial_champion(name);
    return refusal(k, robot);
  };
  EXPECT_NE(refused("../start.pbtxt")
                .find("x.pbtxt: optimizer.cmaes.initial_champion: a file name in "
                      "robots/two_wheeled/champions/"),
            std::string::npos)
      << refused("../start.pbtxt");
  EXPECT_NE(refused("none.pbtxt").find("no such champion"), std::string::npos)
      << refused("none.pbtxt");
  schema::Experiment three = e;
  three.mutable_optimizer()->mutable_cmaes()->set_hidden_units(3);
  EXPECT_NE(refusal(three, robot)
                .find("are not the experiment's shape (two_wheeled, 4 inputs, 3 hidden)"),
            std::string::npos)
      << refusal(three, robot);
}

TEST(ExperimentTest, CheckpointsHoldEachOptimizersWholeStateAndOnlyItsOwn) {
  Loaded l;
  for (const char* name : {"cosyne", "cmaes"}) {
    schema::Experiment e = l.experiment;
    e.clear_esp();
    if (std::string(name) == "cosyne")
      e.mutable_optimizer()->mutable_cosyne()->set_population_size(8);
    else
      e.mutable_optimizer()->mutable_cmaes()->set_restarts(true);
    const NetworkShape shape = network_shape(e, l.robot);
    const auto a = make_optimizer(e, shape);
    for (int g = 0; g < 5; ++g) {
      std::vector<double> f;
      for (int t = 0; t < a->trial_count(); ++t) f.push_back(a->trial_weights(t, 0)[0] - 0.1 * t);
      a->tell(f);
    }
    schema::Checkpoint c;
    store_optimizer_state(*a, c);
    EXPECT_EQ(c.generation(), 5) << name;
    EXPECT_TRUE(std::string(name) == "cosyne" ? c.has_cosyne() : c.has_cmaes()) << name;
    const auto b = make_optimizer(e, shape);
    restore_optimizer_state(*b, c);
    ASSERT_EQ(b->trial_count(), a->trial_count()) << name;
    for (int t = 0; t < a->trial_count(); ++t)
      EXPECT_EQ(b->trial_weights(t, 2), a->trial_weights(t, 2)) << name;
    EXPECT_EQ(b->best_networks(), a->best_networks()) << name;
    EXPECT_EQ(b->best_fitness(), a->best_fitness()) << name;
    // another optimiser's checkpoint is refused
    schema::Experiment other = l.experiment;
    const auto esp = make_optimizer(other, network_shape(other, l.robot));
    EXPECT_THROW(restore_optimizer_state(*esp, c), std::invalid_argument) << name;
    schema::Checkpoint esp_checkpoint;
    store_optimizer_state(*esp, esp_checkpoint);
    EXPECT_THROW(restore_optimizer_state(*b, esp_checkpoint), std::invalid_argument) << name;
  }
}

TEST(ExperimentTest, AStartScheduleIsValidatedAndBlendsTheStartStageByStage) {
  const auto robots = testing::source_dir() / "robots";
  const RobotDescription aibo = load_robot(robots, "aibo_ers7");
  const schema::Experiment up =
      load_experiment(testing::source_dir() / "experiments/aibo_stand_up.pbtxt", robots);
  const auto message = [&](const schema::Experiment& e) {
    try {
      validate_experiment(e, aibo, "x.pbtxt");
      return std::string("accepted");
    } catch (const InputError& error) {
      return std::string(error.what());
    }
  };
  schema::Experiment e = up;
  auto* sc = e.mutable_task()->mutable_start_schedule();
  sc->set_from_pose("stand");
  sc->set_stages(4);
  sc->set_advance_at_fitness(0.526);
  EXPECT_EQ(message(e), "accepted");
  EXPECT_EQ(schedule_stages(e), 4);
  EXPECT_EQ(schedule_stages(up), 1);
  for (int stage = 1; stage <= 3; ++stage) {
    const auto starts = stage_starts(e, aibo, 0, stage);
    ASSERT_EQ(starts.size(), 1u);
    EXPECT_EQ(starts[0].pose, "stand");
    EXPECT_EQ(starts[0].blend_pose, "lying");
    EXPECT_EQ(starts[0].blend, stage / 4.0);
    EXPECT_TRUE(starts[0].place);
  }
  const auto last = stage_starts(e, aibo, 0, 4);
  EXPECT_EQ(last[0].pose, "lying");
  EXPECT_TRUE(last[0].blend_pose.empty());
  EXPECT_EQ(last[0].blend, 0);
  // each refusal names its field
  const std::vector<std::pair<std::string, std::function<void(schema::Experiment&)>>> bad{
      {"task.start_schedule.from_pose: robot aibo_ers7 has no such pose",
       [](schema::Experiment& x) {
         x.mutable_task()->mutable_start_schedule()->set_from_pose("sit");
       }},
      {"task.start_schedule.from_pose: is the task's start itself",
       [](schema::Experiment& x) {
         x.mutable_task()->mutable_start_schedule()->set_from_pose("lying");
       }},
      {"task.start_schedule.stages",
       [](schema::Experiment& x) { x.mutable_task()->mutable_start_schedule()->set_stages(1); }},
      {"task.start_schedule.advance_at_fitness: must be set",
       [](schema::Experiment& x) {
         x.mutable_task()->mutable_start_schedule()->clear_advance_at_fitness();
       }},
      {"task.start_schedule.advance_at_fitness: must be finite",
       [](schema::Experiment& x) {
         x.mutable_task()->mutable_start_schedule()->set_advance_at_fitness(std::nan(""));
       }},
      {"task.start_schedule.max_generations_per_stage",
       [](schema::Experiment& x) {
         x.mutable_task()->mutable_start_schedule()->set_max_generations_per_stage(-1);
       }},
      {"exactly one",
       [](schema::Experiment& x) { x.mutable_task()->add_start()->set_pose("stand"); }},
  };
  for (const auto& [expected, damage] : bad) {
    schema::Experiment x = e;
    damage(x);
    EXPECT_NE(message(x).find(expected), std::string::npos) << expected << " / " << message(x);
  }
  schema::Experiment walk =
      load_experiment(testing::source_dir() / "experiments/aibo_walk.pbtxt", robots);
  *walk.mutable_task()->mutable_start_schedule() = *sc;
  walk.mutable_task()->clear_start();
  walk.mutable_task()->add_start()->set_pose("lying");
  EXPECT_NE(message(walk).find("one kind of incremental evolution"), std::string::npos)
      << message(walk);
}

}  // namespace
}  // namespace ihu::evolver
