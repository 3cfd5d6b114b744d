// The MuJoCo bridge's world (issue 17) against the Bullet one, both built from the same robot
// folder: the Aibo holds Sony's stand at Bullet's height, within 5 mm; the two-wheeled robot
// drives as far and its infrared sensors see the block it drives at; an episode repeats bit
// for bit. (The scripted stand-up does not transfer: docs/bridges.md, "MuJoCo".)

#include <chrono>
#include <cmath>
#include <regex>
#include <thread>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bench/scripted_motion.hpp"
#include "evolver_node/champion.hpp"
#include "evolver_node/composer.hpp"
#include "evolver_node/experiment.hpp"
#include "mujoco_bridge/mujoco_world.hpp"
#include "physics_node/robot_model.hpp"
#include "physics_node/world.hpp"
#include "test_support.hpp"

namespace ihu::mujoco {
namespace {

using physics::BaseState;
using physics::Placement;
using physics::WorldSettings;

// the experiments' control timing: 0.032 s ticks of 8 substeps (4 ms)
const WorldSettings kSettings{0.032, 8, {}};

struct Robot {
  RobotDescription description;
  std::shared_ptr<const physics::RobotModel> model;
  std::shared_ptr<const MujocoModel> mujoco;
  explicit Robot(const std::string& name)
      : description(load_robot(default_robots_root(), name)),
        model(physics::build_robot_model(description)),
        mujoco(build_mujoco_model(model, kSettings.control_period_s / kSettings.substeps)) {}
  double reading(const std::vector<double>& raw, const std::string& device) const {
    const int i = description.device_index(device);
    EXPECT_GE(i, 0) << device;
    return i >= 0 ? raw[static_cast<std::size_t>(i)] : NAN;
  }
};

const Robot& aibo() {
  static const Robot robot("aibo_ers7");
  return robot;
}

// every servo holding the pose for `seconds`
template <class WorldT>
void hold(WorldT& world, std::size_t devices, double seconds) {
  const std::vector<int> still(devices, 0);
  while (world.time_s() < seconds - 1e-9) {
    world.command(still);
    world.step();
  }
}

TEST(MujocoWorld, TheAiboHoldsSonysStandWithin5mmOfBullet) {
  Placement placement;
  placement.pose = &aibo().description.pose("stand");
  MujocoWorld mj(aibo().mujoco, placement, kSettings);
  physics::World bullet(aibo().model, placement, kSettings);
  const std::size_t n = aibo().description.devices.size();
  hold(mj, n, 2.0);
  hold(bullet, n, 2.0);
  const BaseState m = mj.base(), b = bullet.base();
  std::vector<double> raw;
  mj.read_devices(raw);
  std::printf("stand after 2 s: MuJoCo trunk z %.4f m roll %.4f pitch %.4f; Bullet %.4f m roll %.4f pitch %.4f\n",
              m.z_m, m.roll_rad, m.pitch_rad, b.z_m, b.roll_rad, b.pitch_rad);
  std::printf("MuJoCo: accelerometer x %.3f y %.3f z %.3f; paws lf %g rf %g lh %g rh %g\n",
              aibo().reading(raw, "acc_x"), aibo().reading(raw, "acc_y"), aibo().reading(raw, "acc_z"),
              aibo().reading(raw, "lf_paw"), aibo().reading(raw, "rf_paw"), aibo().reading(raw, "lh_paw"),
              aibo().reading(raw, "rh_paw"));
  EXPECT_NEAR(m.z_m, b.z_m, 0.005);
  EXPECT_LT(std::fabs(m.roll_rad), 0.05);
  EXPECT_LT(std::fabs(m.pitch_rad), 0.1);
  EXPECT_NEAR(aibo().reading(raw, "acc_z"), 9.81, 0.5);
  for (const char* paw : {"lf_paw", "rf_paw", "lh_paw", "rh_paw"}) EXPECT_EQ(aibo().reading(raw, paw), 1.0) << paw;
  for (const char* leg : {"lf", "rf", "lh", "rh"}) {
    const std::string l(leg);
    EXPECT_NEAR(aibo().reading(raw, l + "_j1_angle"), -5 * M_PI / 180, 0.035) << leg;
    EXPECT_NEAR(aibo().reading(raw, l + "_j3_angle"), 30 * M_PI / 180, 0.035) << leg;
  }
}

TEST(MujocoWorld, AnEpisodeRepeatsBitForBit) {
  Placement placement;
  placement.pose = &aibo().description.pose("lying");
  const auto run = [&] {
    MujocoWorld w(aibo().mujoco, placement, kSettings);
    scripted::step_toward(w, aibo().description, aibo().description.pose("stand"), 60);
    std::vector<double> raw;
    w.read_devices(raw);
    const BaseState b = w.base();
    raw.insert(raw.end(), {b.x_m, b.y_m, b.z_m, b.roll_rad, b.pitch_rad, b.yaw_rad});
    return raw;
  };
  EXPECT_EQ(run(), run());
}

// The two-wheeled robot (velocity servos, infrared cones, boxes) drives toward block_a from its
// start in both engines: it goes as far, its sensors see the block, and it touches it.
TEST(MujocoWorld, TheTwoWheeledRobotDrivesAndSeesTheBlockAsInBullet) {
  const WorldSettings settings{0.05, 5, {}};
  const RobotDescription robot = load_robot(default_robots_root(), "two_wheeled");
  const auto model = physics::build_robot_model(robot);
  Placement placement;
  placement.pose = &robot.pose("start");  // (-0.3, -0.3) facing block_a at (0.2, 0.2)
  MujocoWorld mj(build_mujoco_model(model, settings.control_period_s / settings.substeps), placement, settings);
  physics::World bullet(model, placement, settings);
  std::vector<int> ahead(robot.devices.size(), 0);
  ahead[static_cast<std::size_t>(robot.device_index("left_wheel"))] = 1;
  ahead[static_cast<std::size_t>(robot.device_index("right_wheel"))] = 1;
  const std::vector<int> hold(robot.devices.size(), 0);
  double seen_mj = 0, seen_bullet = 0;
  bool touched_mj = false, touched_bullet = false;
  double x_mj_at_2s = 0, x_bullet_at_2s = 0;
  std::vector<double> raw;
  for (int t = 0; t < 200; ++t) {  // 10 s at 0.1 m/s
    mj.command(t == 0 ? ahead : hold);
    bullet.command(t == 0 ? ahead : hold);
    mj.step();
    bullet.step();
    mj.read_devices(raw);
    seen_mj = std::max(seen_mj, raw[static_cast<std::size_t>(robot.device_index("left_ir"))]);
    bullet.read_devices(raw);
    seen_bullet = std::max(seen_bullet, raw[static_cast<std::size_t>(robot.device_index("left_ir"))]);
    touched_mj = touched_mj || mj.touched_obstacle();
    touched_bullet = touched_bullet || bullet.touched_obstacle();
    if (t == 39) {
      x_mj_at_2s = mj.base().x_m;
      x_bullet_at_2s = bullet.base().x_m;
    }
  }
  std::printf("two-wheeled after 2 s: x MuJoCo %.4f m, Bullet %.4f m; left IR at most %.3f / %.3f; "
              "touched the block: %d / %d\n",
              x_mj_at_2s, x_bullet_at_2s, seen_mj, seen_bullet, touched_mj, touched_bullet);
  EXPECT_NEAR(x_mj_at_2s - (-0.3), x_bullet_at_2s - (-0.3), 0.01);
  EXPECT_GT(x_mj_at_2s - (-0.3), 0.1);
  EXPECT_GT(seen_mj, 0.5);
  EXPECT_GT(seen_bullet, 0.5);
  EXPECT_TRUE(touched_mj);
  EXPECT_TRUE(touched_bullet);
}

// The shipped champions through the in-process society on either engine (the same IHUs, farm
// and tasks; only the bridge differs): the Aibo stand champion stands on MuJoCo within 5 mm of
// Bullet's height on four paws, and the two-wheeled one avoids every obstacle on both.
EpisodeResult replay(const std::string& champion, Engine engine) {
  const evolver::LoadedChampion c =
      evolver::load_champion(testing::source_dir() / champion, testing::source_dir() / "robots");
  InProcessBus bus;
  evolver::InProcessSociety society(bus, c.robot, Wiring::kRelay, 0, engine);
  evolver::Farm farm(bus, {c.robot.name});
  farm.wait_for_societies(1);
  return farm.run({evolver::champion_request(c, evolver::default_episode(c.champion.experiment(), c.robot))}).front();
}

TEST(MujocoBridge, TheShippedChampionsTransfer) {
  const EpisodeResult stand_bullet = replay("robots/aibo_ers7/champions/stand_seed1.pbtxt", Engine::kBullet);
  const EpisodeResult stand_mujoco = replay("robots/aibo_ers7/champions/stand_seed1.pbtxt", Engine::kMujoco);
  std::printf("stand champion: Bullet %.4f m, %g paws; MuJoCo %.4f m, %g paws\n",
              stand_bullet.measurement("final_height_m"), stand_bullet.measurement("contacts_down"),
              stand_mujoco.measurement("final_height_m"), stand_mujoco.measurement("contacts_down"));
  EXPECT_NEAR(stand_mujoco.measurement("final_height_m"), stand_bullet.measurement("final_height_m"), 0.005);
  EXPECT_EQ(stand_mujoco.measurement("contacts_down"), 4);
  const EpisodeResult avoid = replay("robots/two_wheeled/champions/avoid_seed2.pbtxt", Engine::kMujoco);
  std::printf("two-wheeled champion on MuJoCo: fitness %.4f, %.3f m, %g obstacle ticks\n", avoid.fitness,
              avoid.measurement("distance_m"), avoid.measurement("obstacle_contact_ticks"));
  EXPECT_GT(avoid.measurement("distance_m"), 1.0);
  EXPECT_EQ(avoid.measurement("obstacle_contact_ticks"), 0);
}

// The same champion over real DDS processes (society.sh --engine mujoco: a physics_node on
// MuJoCo and an ihu_node per device) gives the in-process MuJoCo episode bit for bit, as the
// Bullet societies do.
TEST(MujocoBridge, ADdsSocietyOnMujocoReplaysTheInProcessEpisodeBitForBit) {
  testing::ScratchDir dir("ihu_mujoco_dds");
  const std::string domain = std::to_string(testing::private_domain());
  const std::string evolver = (testing::bin_dir() / "evolver_node").string();
  const std::string champion = (testing::source_dir() / "robots/two_wheeled/champions/avoid_seed2.pbtxt").string();
  std::string inprocess;
  ASSERT_EQ(testing::run_command({evolver, "evaluate", "--inprocess", "--engine", "mujoco", "--champion", champion},
                                 inprocess),
            0)
      << inprocess;
  testing::Child society({(testing::source_dir() / "launch_scripts/society.sh").string(), "--robot", "two_wheeled",
                          "--society", "0", "--domain", domain, "--pool", "mujoco", "--engine", "mujoco", "--run-dir",
                          (dir / "run").string()},
                         dir / "society.log");
  ASSERT_TRUE(testing::wait_for_society(dir / "run", 4)) << testing::read_text(dir / "society.log");
  EXPECT_NE(testing::read_text(dir / "run/bridge_s0.log").find("engine mujoco"), std::string::npos);
  std::string dds;
  ASSERT_EQ(testing::run_command({evolver, "evaluate", "--champion", champion, "--domain", domain, "--pool", "mujoco"},
                                 dds, std::chrono::milliseconds(60000)),
            0)
      << dds;
  const auto field = [](const std::string& json, const std::string& key) {
    std::smatch m;
    return std::regex_search(json, m, std::regex("\"" + key + "\":(-?[0-9.eE+-]+)")) ? m[1].str() : std::string("?");
  };
  std::printf("avoid champion on MuJoCo: in-process fitness %s, over DDS %s\n", field(inprocess, "fitness").c_str(),
              field(dds, "fitness").c_str());
  EXPECT_EQ(field(dds, "fitness"), field(inprocess, "fitness"));
  EXPECT_EQ(field(dds, "distance_m"), field(inprocess, "distance_m"));
  EXPECT_NE(field(inprocess, "fitness"), "?") << inprocess;
  society.stop();
}

}  // namespace
}  // namespace ihu::mujoco
