// The Sony Aibo ERS-7 folder (robots/aibo_ers7) on the real Bullet world: it loads, builds, and
// holds Sony's stand pose upright at the reference's trunk height, with the accelerometer
// reading gravity and all four paw switches closed.

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "physics_node/robot_model.hpp"
#include "physics_node/world.hpp"

namespace ihu::physics {
namespace {

// ref 6.3: J1-plane height in Sony's stand, front 0.1437 m / rear 0.1481 m, mean 0.146 m
constexpr double kStandTrunkHeight_m = 0.146;
// the project's control timing: 0.032 s ticks of 16 substeps (2 ms)
const WorldSettings kSettings{0.032, 16};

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

}  // namespace
}  // namespace ihu::physics
