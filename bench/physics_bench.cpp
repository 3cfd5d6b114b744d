// Microseconds per control period and per substep of a robot's Bullet world.
//   physics_bench [--robot two_wheeled] [--ticks 2000] [--period 0.05] [--substeps 10]
//       a fixed command pattern (every actuator stepped up, then alternating), no society code;
//   physics_bench --engines [--robot aibo_ers7 --period 0.032 --substeps 8] [--rounds 5]
//       the same pattern on Bullet and on MuJoCo (issue 17), side by side in one run: the two
//       alternate in rounds and the medians are reported;
//   physics_bench --champion FILE [--episodes 4] [--rounds 5]
//       the same run, in one process, of (a) a bare loop: a fresh World per episode stepped
//       with every actuator holding, no networks, no messages, no sensors read; and (b) the
//       champion's in-process society (bridge + one IhuUnit per device on the in-process bus,
//       the evolver's farm) for the same episodes. The ratio (b)/(a) is the cost of the
//       society code around the physics. The two alternate in rounds and the medians are
//       reported (this VM's speed drifts by 10-20 % over minutes). It compares like with like only when the champion
//       holds still (a standing champion; its movement count is printed).
#include <algorithm>
#include <chrono>
#include <iomanip>
#include <iostream>

#include <CLI/CLI.hpp>

#include "evolver_node/champion.hpp"
#include "evolver_node/composer.hpp"
#include "evolver_node/experiment.hpp"
#include "evolver_node/farm.hpp"
#include "bench/scripted_motion.hpp"
#include "mujoco_bridge/mujoco_world.hpp"
#include "physics_node/world.hpp"
#include "society/inprocess_bus.hpp"
#include "society/command_line.hpp"
#include "society/input_error.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// `ticks` control periods of the command pattern in 400-tick episodes, each in a fresh world
// as the bridge makes them; returns the microseconds and counts the episodes
template <class World, class Model>
double pattern_us(const ihu::RobotDescription& robot, const Model& model, int ticks, double period,
                  int substeps, int& episodes) {
  ihu::physics::Placement placement;
  placement.pose = &robot.pose(robot.default_pose_name());
  std::vector<int> commands(robot.devices.size(), 0);
  std::vector<double> raw;
  const auto t0 = Clock::now();
  episodes = 0;
  for (int done = 0; done < ticks; ++episodes) {
    World world(model, placement, {period, substeps, {}});
    for (int t = 0; t < 400 && done < ticks; ++t, ++done) {
      for (std::size_t i = 0; i < commands.size(); ++i) {
        commands[i] = robot.devices[i].kind == ihu::DeviceKind::kActuator ? (t < 4 ? 1 : (t / 20 + static_cast<int>(i)) % 3 - 1) : 0;
      }
      world.command(commands);
      world.step();
      world.read_devices(raw);
    }
  }
  return seconds_since(t0) * 1e6;
}

int pattern_run(const std::string& robot_name, int ticks, double period, int substeps) {
  const auto robot = ihu::load_robot(ihu::default_robots_root(), robot_name);
  const auto model = ihu::physics::build_robot_model(robot);
  int episodes = 0;
  const double us = pattern_us<ihu::physics::World>(robot, model, ticks, period, substeps, episodes);
  std::cout << "robot " << robot_name << ": " << ticks << " control periods (" << episodes
            << " episodes), " << us / ticks << " us per period, " << us / ticks / substeps
            << " us per substep (period " << period << " s, " << substeps << " substeps)\n";
  return 0;
}

bool has_pose(const ihu::RobotDescription& robot, const std::string& name) {
  for (const auto& p : robot.spec.pose()) {
    if (p.name() == name) return true;
  }
  return false;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Bullet and MuJoCo on the same pattern, alternating in rounds
int engines_run(const std::string& robot_name, int ticks, double period, int substeps, int rounds) {
  const auto robot = ihu::load_robot(ihu::default_robots_root(), robot_name);
  const auto model = ihu::physics::build_robot_model(robot);
  const auto mujoco = ihu::mujoco::build_mujoco_model(model, period / substeps);
  std::vector<double> bullet_us, mujoco_us;
  int episodes = 0;
  for (int r = 0; r < rounds; ++r) {
    bullet_us.push_back(pattern_us<ihu::physics::World>(robot, model, ticks, period, substeps, episodes) / ticks);
    mujoco_us.push_back(pattern_us<ihu::mujoco::MujocoWorld>(robot, mujoco, ticks, period, substeps, episodes) / ticks);
  }
  const double b = median(bullet_us), m = median(mujoco_us);
  // and, for a robot with Sony's two poses, the scripted stand-up on each (bench/scripted_motion)
  if (robot.spec.pose_size() > 0 && has_pose(robot, "lying") && has_pose(robot, "stand")) {
    const ihu::physics::WorldSettings settings{period, substeps, {}};
    const ihu::scripted::StandUpOutcome bullet = ihu::scripted::scripted_stand_up(robot, model, settings);
    ihu::physics::Placement lying;
    lying.pose = &robot.pose("lying");
    ihu::mujoco::MujocoWorld world(mujoco, lying, settings);
    const ihu::scripted::StandUpOutcome mj = ihu::scripted::stand_up_in(world, robot);
    const auto paws = [](const ihu::scripted::StandUpOutcome& o) { return o.paws[0] + o.paws[1] + o.paws[2] + o.paws[3]; };
    std::cout << std::fixed << std::setprecision(4) << "scripted stand-up, " << bullet.seconds << " s: bullet trunk "
              << bullet.base.z_m << " m, pitch " << bullet.base.pitch_rad << " rad, " << paws(bullet)
              << " paws; mujoco trunk " << mj.base.z_m << " m, pitch " << mj.base.pitch_rad << " rad, " << paws(mj)
              << " paws\n";
  }
  std::cout << std::fixed << std::setprecision(1) << "robot " << robot_name << ": " << rounds << " rounds of "
            << ticks << " control periods (" << episodes << " episodes) on each engine, period "
            << std::setprecision(3) << period << " s, " << substeps << " substeps\n"
            << std::setprecision(1) << "bullet: " << b << " us per period, " << b / substeps << " us per substep\n"
            << "mujoco: " << m << " us per period, " << m / substeps << " us per substep\n"
            << std::setprecision(3) << "ratio mujoco / bullet: " << m / b << "\n";
  return 0;
}

int champion_run(const std::filesystem::path& file, int episodes, int rounds) {
  const ihu::evolver::LoadedChampion champion = ihu::evolver::load_champion(file, ihu::default_robots_root());
  const auto& experiment = champion.champion.experiment();
  const ihu::RobotDescription& robot = champion.robot;
  const ihu::EpisodeStart episode = ihu::evolver::default_episode(experiment, robot);
  const int substeps = static_cast<int>(episode.substeps);
  const double ticks = static_cast<double>(episode.ticks) * episodes;

  // (a) and (b) alternate in rounds of `episodes` episodes each, so that a slower spell of
  // the machine hits both; the figures are the medians over the rounds
  const auto model = ihu::physics::build_robot_model(robot);
  ihu::physics::Placement placement;
  placement.pose = &robot.pose(episode.pose);
  const std::vector<int> hold(robot.devices.size(), 0);
  ihu::InProcessBus bus;
  ihu::evolver::InProcessSociety society(bus, robot, ihu::parse_wiring(experiment.wiring(), "wiring"), 0);
  ihu::evolver::Farm farm(bus, ihu::evolver::FarmOptions{robot.name});
  farm.wait_for_societies(1);
  const std::vector<ihu::evolver::EvaluationRequest> requests(static_cast<std::size_t>(episodes),
                                                               ihu::evolver::champion_request(champion, episode));
  std::vector<double> bare, composed;
  double movements = 0;
  for (int round = 0; round < rounds; ++round) {
    auto t0 = Clock::now();
    for (int e = 0; e < episodes; ++e) {
      ihu::physics::World world(model, placement, {episode.control_period_s, substeps, episode.physics});
      for (uint32_t t = 0; t < episode.ticks; ++t) {
        world.command(hold);
        world.step();
      }
    }
    bare.push_back(seconds_since(t0) * 1e6 / ticks);
    t0 = Clock::now();
    const auto results = farm.run(requests);
    composed.push_back(seconds_since(t0) * 1e6 / ticks);
    for (const auto& r : results) movements += r.measurement("movements");
  }
  const double bare_us = median(bare), society_us = median(composed);
  movements /= static_cast<double>(rounds);

  std::cout << std::fixed << std::setprecision(1) << "robot " << robot.name << ", champion " << file.string()
            << ": " << rounds << " rounds of " << episodes << " episodes of " << episode.ticks << " ticks, period "
            << std::setprecision(3) << episode.control_period_s << " s, " << substeps << " substeps\n"
            << std::setprecision(1)
            << "bare loop:          " << bare_us << " us per period, " << bare_us / substeps << " us per substep\n"
            << "in-process society: " << society_us << " us per period, " << society_us / substeps
            << " us per substep (" << experiment.wiring() << " wiring, " << movements / episodes
            << " movement commands per episode)\n"
            << std::setprecision(3) << "ratio society / bare: " << society_us / bare_us << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"Bullet world speed, bare and inside the society"};
  ihu::add_version_flag(cli);
  std::string robot_name = "two_wheeled";
  int ticks = 2000;
  double period = 0.05;
  int substeps = 10;
  std::filesystem::path champion;
  int episodes = 4;
  // every count at least 1: a median over no rounds (or a period of no substeps) is nothing
  // to print, and was a crash
  cli.add_option("--robot", robot_name);
  cli.add_option("--ticks", ticks)->check(CLI::Range(1, 100000000));
  cli.add_option("--period", period)->check(CLI::Range(1e-4, 1.0));
  cli.add_option("--substeps", substeps)->check(CLI::Range(1, 10000));
  cli.add_option("--champion", champion, "compare a bare loop with this champion's in-process society");
  cli.add_option("--episodes", episodes, "with --champion: episodes of each per round")->check(CLI::Range(1, 100000));
  int rounds = 5;
  cli.add_option("--rounds", rounds, "with --champion or --engines: rounds, alternating the two")->check(CLI::Range(1, 100000));
  bool engines = false;
  cli.add_flag("--engines", engines, "the command pattern on Bullet and on MuJoCo, side by side");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& bad) {
    return ihu::command_line_exit(cli, bad);  // bad input: 2, as every binary
  }
  try {
    if (engines && !champion.empty()) {
      throw ihu::InputError("command line", "--engines", "compares the command pattern, not a champion (drop --champion)", "");
    }
    if (engines) return engines_run(robot_name, ticks, period, substeps, rounds);
    return champion.empty() ? pattern_run(robot_name, ticks, period, substeps) : champion_run(champion, episodes, rounds);
  } catch (const std::exception& e) {
    std::cerr << "physics_bench: " << e.what() << std::endl;
    return 2;
  }
}
