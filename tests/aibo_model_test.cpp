// The Sony Aibo ERS-7 folder (robots/aibo_ers7) on the real Bullet world: it loads, builds, and
// holds Sony's stand pose upright at the reference's trunk height, with the accelerometer
// reading gravity and all four paw switches closed.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bench/scripted_motion.hpp"
#include "physics_node/robot_model.hpp"
#include "physics_node/world.hpp"

namespace ihu::physics {
namespace {

// ref 6.3: J1-plane height in Sony's stand, front 0.1437 m / rear 0.1481 m, mean 0.146 m
constexpr double kStandTrunkHeight_m = 0.146;
// the project's control timing: 0.032 s ticks of 16 substeps (2 ms)
const WorldSettings kSettings{0.032, 16, {}};

const RobotDescription& aibo() {
  static const RobotDescription robot = load_robot(default_robots_root(), "aibo_ers7");
  return robot;
}

std::shared_ptr<const RobotModel> aibo_model() {
  static const std::shared_ptr<const RobotModel> model = build_robot_model(aibo());
  return model;
}

double reading(const std::vector<double>& raw, const std::string& device) {
  const int i = aibo().device_index(device);
  EXPECT_GE(i, 0) << device;
  return i >= 0 ? raw[static_cast<std::size_t>(i)] : NAN;
}

TEST(AiboModel, LoadsWith31Devices) {
  const RobotDescription& robot = aibo();
  ASSERT_EQ(robot.devices.size(), 31u);
  int actuators = 0;
  int sensors = 0;
  for (const auto& d : robot.devices) {
    (d.kind == DeviceKind::kActuator ? actuators : sensors) += 1;
  }
  EXPECT_EQ(actuators, 12);
  EXPECT_EQ(sensors, 19);
  EXPECT_EQ(robot.default_pose_name(), "stand");
  EXPECT_NO_THROW(robot.pose("lying"));
}

TEST(AiboModel, BuildsForBullet) {
  std::shared_ptr<const RobotModel> model;
  ASSERT_NO_THROW(model = aibo_model());
  double mass_kg = 0;
  for (const auto& l : model->links()) {
    mass_kg += l.mass_kg;
  }
  std::printf("aibo_ers7: %zu links, total mass %.4f kg\n", model->links().size(), mass_kg);
  EXPECT_NEAR(mass_kg, 1.628, 1e-6);  // ref 2.1, Webots masses
  for (const char* paw : {"lf_paw", "rf_paw", "lh_paw", "rh_paw"}) {
    EXPECT_GT(model->link_index(paw), 0) << paw;
  }
}

TEST(AiboModel, HoldsSonyStand) {
  Placement placement;
  placement.pose = &aibo().pose("stand");
  World world(aibo_model(), placement, kSettings);
  const std::vector<int> hold(aibo().devices.size(), 0);
  std::vector<double> raw;
  // 2 s of simulated time with every servo holding the pose
  while (world.time_s() < 2.0 - 1e-9) {
    world.command(hold);
    world.step();
  }
  const BaseState b = world.base();
  world.read_devices(raw);
  std::printf("stand after %.3f s: trunk z %.4f m (reference %.3f), roll %.4f pitch %.4f rad\n",
              world.time_s(), b.z_m, kStandTrunkHeight_m, b.roll_rad, b.pitch_rad);
  std::printf("accelerometer x %.3f y %.3f z %.3f m/s^2; paws lf %g rf %g lh %g rh %g\n",
              reading(raw, "acc_x"), reading(raw, "acc_y"), reading(raw, "acc_z"),
              reading(raw, "lf_paw"), reading(raw, "rf_paw"), reading(raw, "lh_paw"),
              reading(raw, "rh_paw"));
  EXPECT_LT(std::abs(b.roll_rad), 0.1);
  EXPECT_LT(std::abs(b.pitch_rad), 0.1);
  EXPECT_NEAR(b.z_m, kStandTrunkHeight_m, 0.01);
  EXPECT_NEAR(reading(raw, "acc_z"), 9.81, 1.0);
  EXPECT_NEAR(reading(raw, "acc_x"), 0.0, 1.0);
  EXPECT_NEAR(reading(raw, "acc_y"), 0.0, 1.0);
  for (const char* paw : {"lf_paw", "rf_paw", "lh_paw", "rh_paw"}) {
    EXPECT_EQ(reading(raw, paw), 1.0) << paw;
  }
  // the servos still hold the stand angles (within 2 degrees)
  for (const char* leg : {"lf", "rf", "lh", "rh"}) {
    const std::string l(leg);
    EXPECT_NEAR(reading(raw, l + "_j1_angle"), -5 * M_PI / 180, 0.035) << leg;
    EXPECT_NEAR(reading(raw, l + "_j2_angle"), 3 * M_PI / 180, 0.035) << leg;
    EXPECT_NEAR(reading(raw, l + "_j3_angle"), 30 * M_PI / 180, 0.035) << leg;
  }
}

// robots/aibo_ers7_soft_paws, the Aibo on compliant paw pads (robot.proto LinkContact
// stiffness_n_m / damping_n_s_m, a variant folder over aibo_ers7): the trunk settles lower
// than on rigid paws by about the paws' load over their stiffness, weight / (4 k).
TEST(AiboModel, CompliantPawsSinkByTheirLoad) {
  const RobotDescription soft = load_robot(default_robots_root(), "aibo_ers7_soft_paws");
  ASSERT_EQ(soft.devices.size(), aibo().devices.size());
  ASSERT_EQ(soft.spec.link_contact_size(), 4);
  const double stiffness_n_m = soft.spec.link_contact(0).stiffness_n_m();
  double mass_kg = 0;
  for (const auto& l : aibo_model()->links()) mass_kg += l.mass_kg;
  auto settled_height = [&](const std::shared_ptr<const RobotModel>& model) {
    Placement placement;
    placement.pose = &aibo().pose("stand");
    World world(model, placement, kSettings);
    const std::vector<int> hold(aibo().devices.size(), 0);
    for (int t = 0; t < 63; ++t) {  // 2 s
      world.command(hold);
      world.step();
    }
    return world.base().z_m;
  };
  const double sink_m = settled_height(aibo_model()) - settled_height(build_robot_model(soft));
  const double expected_m = mass_kg * 9.81 / (4 * stiffness_n_m);  // 0.64 mm
  std::printf("compliant paws: trunk %.3f mm lower than on rigid paws (weight / 4k = %.3f mm)\n",
              1e3 * sink_m, 1e3 * expected_m);
  EXPECT_NEAR(sink_m, expected_m, 0.25 * expected_m);
}

TEST(AiboModel, RestsInLyingPose) {
  Placement placement;
  placement.pose = &aibo().pose("lying");
  World world(aibo_model(), placement, kSettings);
  const std::vector<int> hold(aibo().devices.size(), 0);
  while (world.time_s() < 1.0 - 1e-9) {
    world.command(hold);
    world.step();
  }
  const BaseState b = world.base();
  std::printf("lying after %.3f s: trunk z %.4f m, roll %.4f pitch %.4f rad\n", world.time_s(),
              b.z_m, b.roll_rad, b.pitch_rad);
  // ref 6.3: the J1 plane about 0.05-0.057 m up, trunk on the floor
  EXPECT_NEAR(b.z_m, 0.0535, 0.006);
  EXPECT_LT(std::abs(b.roll_rad), 0.1);
  EXPECT_LT(std::abs(b.pitch_rad), 0.1);
}

std::vector<int> all_actuators(int command) {
  std::vector<int> c(aibo().devices.size(), 0);
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (aibo().devices[i].kind == DeviceKind::kActuator) {
      c[i] = command;
    }
  }
  return c;
}

TEST(AiboModel, HoldsStandFor20Seconds) {
  Placement placement;
  placement.pose = &aibo().pose("stand");
  World world(aibo_model(), placement, kSettings);
  const std::vector<int> hold(aibo().devices.size(), 0);
  double z_min = 1e9, z_max = -1e9, tilt_max = 0;
  while (world.time_s() < 20.0 - 1e-9) {
    world.command(hold);
    world.step();
    const BaseState b = world.base();
    tilt_max = std::max({tilt_max, std::abs(b.roll_rad), std::abs(b.pitch_rad)});
    EXPECT_LT(std::abs(b.roll_rad), 0.1) << "t " << world.time_s();
    EXPECT_LT(std::abs(b.pitch_rad), 0.1) << "t " << world.time_s();
    if (world.time_s() > 0.5) {
      z_min = std::min(z_min, b.z_m);
      z_max = std::max(z_max, b.z_m);
      EXPECT_NEAR(b.z_m, kStandTrunkHeight_m, 0.005) << "t " << world.time_s();
    }
  }
  std::printf("stand 0.5-20 s: trunk z min %.4f max %.4f m (reference %.3f), max |roll|,|pitch| "
              "%.4f rad\n", z_min, z_max, kStandTrunkHeight_m, tilt_max);
}

TEST(AiboModel, LyingRestsOnBelly) {
  const schema::Pose& lying = aibo().pose("lying");
  Placement placement;
  placement.pose = &lying;
  World world(aibo_model(), placement, kSettings);
  const std::vector<int> hold(aibo().devices.size(), 0);
  while (world.time_s() < 2.0 - 1e-9) {
    world.command(hold);
    world.step();
  }
  const BaseState b = world.base();
  std::vector<double> raw;
  world.read_devices(raw);
  std::printf("lying after %.3f s: trunk z %.4f m (pose z %.4f), roll %.4f pitch %.4f rad; paws "
              "lf %g rf %g lh %g rh %g\n", world.time_s(), b.z_m, lying.z_m(), b.roll_rad,
              b.pitch_rad, reading(raw, "lf_paw"), reading(raw, "rf_paw"),
              reading(raw, "lh_paw"), reading(raw, "rh_paw"));
  // the trunk box bottom is 0.053 m below the J1 plane: z near the pose's z means it is on the floor
  EXPECT_NEAR(b.z_m, lying.z_m(), 0.01);
  EXPECT_LT(std::abs(b.roll_rad), 0.1);
  EXPECT_LT(std::abs(b.pitch_rad), 0.1);
  // robot.pbtxt: the folded rear paw balls are the trunk's co-lowest points (0.0535 m below J1),
  // the front paws 0.0465 m, about 7 mm off the floor
  EXPECT_EQ(reading(raw, "lh_paw"), reading(raw, "rh_paw"));
  EXPECT_EQ(reading(raw, "lf_paw"), 0.0);
  EXPECT_EQ(reading(raw, "rf_paw"), 0.0);
}

// Runs `ticks` ticks of `commands`, checking every tick that every JOINT_ANGLE reading stays
// within its device range (+ tol) and every actuator target within its range.
void expect_limits_hold(World& world, const std::vector<int>& commands, int ticks,
                        const char* label) {
  constexpr double kTol = 0.02;
  std::vector<double> raw;
  double worst = 0;  // largest excursion of a JOINT_ANGLE beyond its range
  int at_bound = 0;  // JOINT_ANGLE readings sitting on a range end (read_devices clamps them)
  const auto& devices = aibo().devices;
  for (int t = 0; t < ticks; ++t) {
    world.command(commands);
    world.step();
    world.read_devices(raw);
    for (std::size_t i = 0; i < devices.size(); ++i) {
      const auto& d = devices[i];
      if (d.kind == DeviceKind::kActuator) {
        EXPECT_LE(raw[i], d.max) << label << " tick " << t << " " << d.name;
        EXPECT_GE(raw[i], d.min) << label << " tick " << t << " " << d.name;
      } else if (d.type == schema::Device::JOINT_ANGLE) {
        // the joint itself, unclamped: the reading is clamped to the range and cannot show
        // an overshoot
        const double q = world.joint_position(i);
        worst = std::max({worst, q - d.max, d.min - q});
        at_bound += (t == ticks - 1 && (raw[i] == d.max || raw[i] == d.min)) ? 1 : 0;
        EXPECT_LE(q, d.max + kTol) << label << " tick " << t << " " << d.name;
        EXPECT_GE(q, d.min - kTol) << label << " tick " << t << " " << d.name;
      }
    }
  }
  std::printf("limits %s: worst JOINT_ANGLE excursion beyond range %.4f rad; %d of 12 angles on a "
              "range end at the last tick\n", label, worst, at_bound);
}

TEST(AiboModel, JointLimitsHoldUnderSaturatingCommands) {
  Placement placement;
  placement.pose = &aibo().pose("stand");
  World world(aibo_model(), placement, kSettings);
  expect_limits_hold(world, all_actuators(+1), 200, "+1");
  std::vector<double> raw;
  world.read_devices(raw);
  for (std::size_t i = 0; i < aibo().devices.size(); ++i) {
    if (aibo().devices[i].kind == DeviceKind::kActuator) {
      EXPECT_EQ(raw[i], aibo().devices[i].max) << aibo().devices[i].name;  // saturated
    }
  }
  expect_limits_hold(world, all_actuators(-1), 200, "-1");
  world.read_devices(raw);
  for (std::size_t i = 0; i < aibo().devices.size(); ++i) {
    if (aibo().devices[i].kind == DeviceKind::kActuator) {
      EXPECT_EQ(raw[i], aibo().devices[i].min) << aibo().devices[i].name;
    }
  }
}

TEST(AiboModel, PawSwitchesCloseOnlyOnTouch) {
  schema::Pose high = aibo().pose("stand");
  high.set_z_m(0.5);
  Placement placement;
  placement.pose = &high;
  World world(aibo_model(), placement, kSettings);
  const std::vector<int> hold(aibo().devices.size(), 0);
  std::vector<double> raw;
  world.command(hold);
  world.step();
  world.read_devices(raw);
  const double a = std::hypot(reading(raw, "acc_x"), reading(raw, "acc_y"), reading(raw, "acc_z"));
  std::printf("in the air (z %.4f m) after %.3f s: |a| %.3f m/s^2; paws lf %g rf %g lh %g rh %g\n",
              world.base().z_m, world.time_s(), a, reading(raw, "lf_paw"),
              reading(raw, "rf_paw"), reading(raw, "lh_paw"), reading(raw, "rh_paw"));
  EXPECT_LT(a, 1.0);
  for (const char* paw : {"lf_paw", "rf_paw", "lh_paw", "rh_paw"}) {
    EXPECT_EQ(reading(raw, paw), 0.0) << paw;
  }
  while (world.time_s() < 2.0 - 1e-9) {
    world.command(hold);
    world.step();
  }
  const BaseState b = world.base();
  world.read_devices(raw);
  std::printf("landed after %.3f s: trunk z %.4f m, roll %.4f pitch %.4f rad; acc z %.3f; paws "
              "lf %g rf %g lh %g rh %g\n", world.time_s(), b.z_m, b.roll_rad, b.pitch_rad,
              reading(raw, "acc_z"), reading(raw, "lf_paw"), reading(raw, "rf_paw"),
              reading(raw, "lh_paw"), reading(raw, "rh_paw"));
  // it lands upright on its four paws, back in a stand
  EXPECT_LT(std::abs(b.roll_rad), 0.1);
  EXPECT_LT(std::abs(b.pitch_rad), 0.1);
  EXPECT_NEAR(b.z_m, kStandTrunkHeight_m, 0.01);
  for (const char* paw : {"lf_paw", "rf_paw", "lh_paw", "rh_paw"}) {
    EXPECT_EQ(reading(raw, paw), 1.0) << paw;
  }
}

// Runs one 300-tick episode from the stand with an LCG command sequence; records every tick.
void run_episode(std::vector<BaseState>& bases, std::vector<std::vector<double>>& readings) {
  Placement placement;
  placement.pose = &aibo().pose("stand");
  World world(aibo_model(), placement, kSettings);
  std::uint64_t lcg = 12345;
  std::vector<int> commands(aibo().devices.size(), 0);
  std::vector<double> raw;
  for (int t = 0; t < 300; ++t) {
    for (std::size_t i = 0; i < commands.size(); ++i) {
      lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
      commands[i] = aibo().devices[i].kind == DeviceKind::kActuator
                        ? static_cast<int>((lcg >> 33) % 3) - 1
                        : 0;
    }
    world.command(commands);
    world.step();
    bases.push_back(world.base());
    world.read_devices(raw);
    readings.push_back(raw);
  }
}

TEST(AiboModel, EpisodeRepeatsBitIdentically) {
  std::vector<BaseState> b1, b2;
  std::vector<std::vector<double>> r1, r2;
  run_episode(b1, r1);
  run_episode(b2, r2);
  ASSERT_EQ(b1.size(), b2.size());
  int differing = 0;
  for (std::size_t t = 0; t < b1.size(); ++t) {
    const bool same = b1[t].x_m == b2[t].x_m && b1[t].y_m == b2[t].y_m && b1[t].z_m == b2[t].z_m &&
                      b1[t].roll_rad == b2[t].roll_rad && b1[t].pitch_rad == b2[t].pitch_rad &&
                      b1[t].yaw_rad == b2[t].yaw_rad && r1[t] == r2[t];
    differing += same ? 0 : 1;
    EXPECT_TRUE(same) << "tick " << t;
  }
  std::printf("repeat: %zu ticks, %d differ; end trunk (%.4f, %.4f, %.4f) m\n", b1.size(),
              differing, b1.back().x_m, b1.back().y_m, b1.back().z_m);
}

// A start-pose schedule's stage: the joints part of the way from the stand to lying, the robot
// resting on the ground 1 mm above it whatever the poses' heights, and settling there.
TEST(AiboModel, ABlendedStartRestsOnTheGround) {
  const schema::Pose& stand = aibo().pose("stand");
  const schema::Pose& lying = aibo().pose("lying");
  const auto start = [&](double blend) {
    Placement placement;
    placement.pose = &stand;
    placement.blend_toward = &lying;
    placement.blend = blend;
    return std::make_unique<World>(aibo_model(), placement, kSettings);
  };
  // blend 0: the stand's joints, rested (its rear paws start 0.3 mm up, so 0.7 mm higher)
  EXPECT_NEAR(start(0)->base().z_m, stand.z_m() + 0.0007, 0.0002);
  // blend 1: lying's joints; its pose height leaves the same 1 mm
  EXPECT_NEAR(start(1)->base().z_m, lying.z_m(), 0.0002);
  const std::size_t lf_j3 = static_cast<std::size_t>(aibo().device_index("lf_j3"));
  const std::size_t lh_j1 = static_cast<std::size_t>(aibo().device_index("lh_j1"));
  for (double blend : {0.25, 0.5, 0.75}) {
    auto world = start(blend);
    const auto joint = [&](const schema::Pose& p, const std::string& name) {
      for (const auto& j : p.joint()) {
        if (j.joint() == name) return j.position_rad();
      }
      return std::nan("");
    };
    EXPECT_NEAR(world->joint_position(lh_j1), joint(stand, "lh_j1") + blend * (joint(lying, "lh_j1") - joint(stand, "lh_j1")),
                1e-12);
    EXPECT_NEAR(world->joint_position(lf_j3), joint(stand, "lf_j3") + blend * (joint(lying, "lf_j3") - joint(stand, "lf_j3")),
                1e-12);
    const double z0 = world->base().z_m;
    EXPECT_GT(z0, lying.z_m() - 0.001) << blend;
    EXPECT_LT(z0, stand.z_m() + 0.002) << blend;
    const std::vector<int> hold(aibo().devices.size(), 0);
    while (world->time_s() < 2.0 - 1e-9) {
      world->command(hold);
      world->step();
    }
    // it settles onto what it rests on: no drop, no bounce
    const BaseState b = world->base();
    std::printf("blend %.2f: rests at z %.4f m, after 2 s %.4f m, roll %.3f pitch %.3f rad\n", blend, z0, b.z_m,
                b.roll_rad, b.pitch_rad);
    EXPECT_NEAR(b.z_m, z0, 0.02) << blend;
    EXPECT_LT(std::abs(b.roll_rad), 0.1) << blend;
  }
}

// The model-fidelity options (robot.proto ServoModel, ContactSwitch): an interpolated servo
// reaches the same target, more gently; a pressure switch closes under the paw's load and not
// under a load it never carries.
TEST(AiboModel, InterpolatedServosReachTheTargetMoreGently) {
  const auto peak_speed = [](bool interpolate, double& final_angle) {
    RobotDescription robot = aibo();
    robot.spec.mutable_servo_model()->set_interpolate_targets(interpolate);
    Placement placement;
    placement.pose = &robot.pose("stand");
    World world(build_robot_model(robot), placement, kSettings);
    const std::size_t j = static_cast<std::size_t>(robot.device_index("lf_j1"));
    std::vector<int> commands(robot.devices.size(), 0);
    const std::vector<int> hold(robot.devices.size(), 0);
    for (int t = 0; t < 30; ++t) {  // settle
      world.command(hold);
      world.step();
    }
    double previous = world.joint_position(j), peak = 0;
    commands[j] = 1;
    world.command(commands);
    // one tick's motion, seen substep by substep through four one-substep worlds is not
    // possible; the tick's average speed and the next ticks' tell the same
    for (int t = 0; t < 4; ++t) {
      world.step();
      const double now = world.joint_position(j);
      peak = std::max(peak, std::abs(now - previous) / 0.032);
      previous = now;
      world.command(hold);
    }
    final_angle = previous;
    return peak;
  };
  double jump_angle = 0, smooth_angle = 0;
  const double jump = peak_speed(false, jump_angle), smooth = peak_speed(true, smooth_angle);
  std::printf("one 0.05 rad step of lf_j1: peak tick speed %.3f rad/s jumping, %.3f interpolated; angle after 4 "
              "ticks %.4f / %.4f rad\n", jump, smooth, jump_angle, smooth_angle);
  EXPECT_LT(smooth, jump);
  EXPECT_NEAR(smooth_angle, jump_angle, 0.005);
}

TEST(AiboModel, APressureSwitchClosesUnderThePawsLoadOnly) {
  // the paws that read 1 in Sony's stand after 2 s, for a range of thresholds: the stand's load
  // is shared unevenly (a rigid trunk on four rigid legs is statically indeterminate)
  const RobotDescription soft = load_robot(default_robots_root(), "aibo_ers7_soft_paws");
  const auto paws_down = [&](double threshold, bool compliant = false) {
    RobotDescription robot = compliant ? soft : aibo();
    robot.spec.mutable_contact_switch()->set_normal_force_threshold_n(threshold);
    Placement placement;
    placement.pose = &robot.pose("stand");
    World world(build_robot_model(robot), placement, kSettings);
    const std::vector<int> hold(robot.devices.size(), 0);
    for (int t = 0; t < 60; ++t) {
      world.command(hold);
      world.step();
    }
    std::vector<double> raw;
    world.read_devices(raw);
    std::string down;
    for (const char* paw : {"lf_paw", "rf_paw", "lh_paw", "rh_paw"}) {
      down += raw[static_cast<std::size_t>(robot.device_index(paw))] > 0.5 ? "1" : "0";
    }
    return down;
  };
  for (double threshold : {0.05, 0.25, 0.5, 1.0, 2.0, 4.0, 6.0, 8.0}) {
    std::printf("pressure switches at %.2f N in the stand: lf rf lh rh %s rigid, %s compliant paws\n", threshold,
                paws_down(threshold).c_str(), paws_down(threshold, true).c_str());
  }
  // the rigid stand rests on three paws (the fourth within the distance switch's 1 mm, unloaded)
  const std::string rigid = paws_down(0.05);
  EXPECT_EQ(std::count(rigid.begin(), rigid.end(), '1'), 3) << rigid;
  EXPECT_EQ(paws_down(1.0, true), "1111");   // compliant pads share the 16 N
  EXPECT_EQ(paws_down(100.0), "0000");       // no paw carries 100 N
  EXPECT_EQ(paws_down(100.0, true), "0000");
}

// The stand-up task is reachable with the paper's actuation: from the lying pose, every servo
// stepping straight toward Sony's stand angles brings the trunk up onto four paws within the
// task's 10 s (313 ticks). A controller that gets there exists, so a crouch is not the model's
// ceiling.
TEST(AiboModel, ScriptedStandUpFromLying) {
  const scripted::StandUpOutcome up = scripted::scripted_stand_up(aibo(), aibo_model(), kSettings);
  const BaseState& b = up.base;
  std::printf("scripted stand-up after %.3f s: trunk z %.4f m (stand %.3f), roll %.4f pitch %.4f "
              "rad; paws lf %d rf %d lh %d rh %d\n", up.seconds, b.z_m, kStandTrunkHeight_m,
              b.roll_rad, b.pitch_rad, up.paws[0], up.paws[1], up.paws[2], up.paws[3]);
  EXPECT_GE(b.z_m, 0.9 * kStandTrunkHeight_m);
  for (std::size_t p = 0; p < up.paws.size(); ++p) {
    EXPECT_EQ(up.paws[p], 1) << "paw " << p << " (lf, rf, lh, rh)";
  }
}

// The reflex crawl (bench/scripted_motion.hpp ReflexCrawl, docs/walk.md "A crawl without a
// clock"): its commands come from the sensors alone, its swings follow the lateral sequence, and
// on the compliant, interpolated Aibo it keeps every rule for 20 s on switches debounced over 2
// ticks (0.346 m measured).
TEST(AiboModel, AReflexCrawlKeepsTheRulesWithoutAClock) {
  const RobotDescription robot =
      load_robot(default_robots_root(), "aibo_ers7_soft_paws_interpolated");
  const auto model = build_robot_model(robot);
  const scripted::ReflexCrawl crawl(robot, scripted::Reflex{});
  std::vector<std::string> swings;  // the leg of each swing's start (its knee's first bend)
  bool sensors_only = true;
  const scripted::Policy policy = [&](int, const std::vector<double>& raw,
                                      std::vector<int>& commands) {
    crawl.commands(raw, commands);
    std::vector<double> moved = raw;  // the actuators' readings (their targets) changed
    for (std::size_t i = 0; i < moved.size(); ++i) {
      if (robot.devices[i].kind == DeviceKind::kActuator) moved[i] += 0.3;
    }
    std::vector<int> again;
    crawl.commands(moved, again);
    sensors_only = sensors_only && again == commands;
    for (const std::string leg : {"lf", "rh", "rf", "lh"}) {
      const double knee = raw[static_cast<std::size_t>(robot.device_index(leg + "_j3_angle"))];
      if (commands[static_cast<std::size_t>(robot.device_index(leg + "_j3"))] == 1 &&
          knee < 0.5236 + 0.06 && (swings.empty() || swings.back() != leg)) {
        swings.push_back(leg);
      }
    }
  };
  const scripted::CrawlOutcome o = scripted::run_policy(robot, model, policy, 2, 20.0, kSettings);
  std::printf("reflex crawl: %.3f m in %.2f s, lifts lf %zu rf %zu lh %zu rh %zu, %zu swings\n",
              o.forward_m, o.seconds, o.paw_lifts[0], o.paw_lifts[1], o.paw_lifts[2],
              o.paw_lifts[3], swings.size());
  EXPECT_TRUE(sensors_only);
  EXPECT_FALSE(o.broken) << o.broken->reason;
  EXPECT_GT(o.forward_m, 0.3);
  EXPECT_GE(o.paw_lifts[2], 10u);
  EXPECT_GE(o.paw_lifts[3], 10u);
  // every swing is the one after the previous in LF, RH, RF, LH
  ASSERT_GE(swings.size(), 20u);
  const std::vector<std::string> order = {"lf", "rh", "rf", "lh"};
  for (std::size_t k = 1; k < swings.size(); ++k) {
    const auto at = std::find(order.begin(), order.end(), swings[k - 1]) - order.begin();
    EXPECT_EQ(swings[k], order[static_cast<std::size_t>((at + 1) % 4)]) << "swing " << k;
  }
}

}  // namespace
}  // namespace ihu::physics
