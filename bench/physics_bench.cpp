// Microseconds per control period and per substep of a robot's Bullet world, with a fixed
// command pattern (both wheels / joints stepped up, then alternating), no society code.
//   physics_bench [--robot two_wheeled] [--ticks 2000] [--period 0.05] [--substeps 10]
#include <chrono>
#include <iostream>

#include <CLI/CLI.hpp>

#include "physics_node/world.hpp"

int main(int argc, char** argv) {
  CLI::App cli{"Bullet world speed"};
  std::string robot_name = "two_wheeled";
  int ticks = 2000;
  double period = 0.05;
  int substeps = 10;
  cli.add_option("--robot", robot_name);
  cli.add_option("--ticks", ticks);
  cli.add_option("--period", period);
  cli.add_option("--substeps", substeps);
  CLI11_PARSE(cli, argc, argv);

  const auto robot = ihu::load_robot(ihu::default_robots_root(), robot_name);
  const auto model = ihu::physics::build_robot_model(robot);
  ihu::physics::Placement placement;
  placement.pose = &robot.pose(robot.default_pose_name());
  std::vector<int> commands(robot.devices.size(), 0);
  std::vector<double> raw;
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  int episodes = 0;
  for (int done = 0; done < ticks; ++episodes) {
    // 400-tick episodes, each in a fresh world as the bridge does
    ihu::physics::World world(model, placement, {period, substeps});
    for (int t = 0; t < 400 && done < ticks; ++t, ++done) {
      for (std::size_t i = 0; i < commands.size(); ++i) {
        commands[i] = robot.devices[i].kind == ihu::DeviceKind::kActuator ? (t < 4 ? 1 : (t / 20 + static_cast<int>(i)) % 3 - 1) : 0;
      }
      world.command(commands);
      world.step();
      world.read_devices(raw);
    }
  }
  const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  std::cout << "robot " << robot_name << ": " << ticks << " control periods (" << episodes
            << " episodes), " << us / ticks << " us per period, " << us / ticks / substeps
            << " us per substep (period " << period << " s, " << substeps << " substeps)\n";
  return 0;
}
