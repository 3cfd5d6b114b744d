// physics_node: the Bullet bridge of one society, and its clock.
//   hears: ihu/episode_start, ihu/ready, ihu/output
//   says:  ihu/manifest (durable), ihu/frame (every tick), ihu/episode_result
#include <unistd.h>

#include <iostream>

#include <CLI/CLI.hpp>

#include "bridge/bridge_driver.hpp"
#include "bridge/bridge_node.hpp"
#include "dds/dds_fabric.hpp"
#include "dds/ros2_state.hpp"
#include "mujoco_bridge/engine.hpp"
#include "society/input_error.hpp"
#include "society/shutdown_signal.hpp"
#include "society/command_line.hpp"

int main(int argc, char** argv) {
  ihu::ShutdownSignal shutdown;
  ihu::stop_with_launcher();
  CLI::App cli{"Physics bridge of one IHU society (Bullet or MuJoCo), over Fast DDS"};
  ihu::add_version_flag(cli);
  std::string robot_name;
  uint32_t society = 0;
  std::string wiring = "relay";
  int domain = ihu::dds::default_domain();
  std::string host;
  cli.add_option("--robot", robot_name, "robot folder name under robots/")->required();
  bool list_devices = false;
  cli.add_option("--society", society, "society id (default 0)")->check(ihu::kNonNegativeInteger);
  cli.add_flag("--list-devices", list_devices, "print the robot's IHU device names and exit");
  cli.add_option("--wiring", wiring, "mesh or relay");
  cli.add_option("--domain", domain, "DDS domain id");
  std::string pool = ihu::dds::default_pool();
  cli.add_option("--pool", pool, "pool (experiment) of the society (default: $IHU_POOL or 'default')");
  std::string secure = ihu::dds::default_secure_dir().string();
  cli.add_option("--secure", secure, "DDS-Security: the society's directory from launch_scripts/secure_society.sh (default: $IHU_SECURE)");
  cli.add_option("--host", host, "host label announced in the manifest (default: hostname)");
  int abandon_ms = 5000;
  cli.add_option("--abandon-after-ms", abandon_ms,
                 "answer an episode lost when it makes no progress this long (an IHU died)")
      ->check(CLI::Range(100, 3600000));
  bool real_time = false;
  double deadline_fraction = 0.5;
  cli.add_flag("--real-time", real_time,
               "pace ticks by the wall clock at the control period, as a robot does (default: lockstep)");
  cli.add_option("--deadline-fraction", deadline_fraction,
                 "real time: IHU outputs count if heard within this fraction of the period (default 0.5)")
      ->check(CLI::Range(0.01, 1.0));
  std::string engine_text = "bullet";
  cli.add_option("--engine", engine_text, "physics engine: bullet (default) or mujoco");
  bool ros2 = false;
  cli.add_flag("--ros2", ros2,
               "also publish rt/joint_states and rt/trunk_pose under ROS 2's names and QoS (dds/ros2_state.hpp)");
  int rt_priority = 0;
  cli.add_option("--rt-priority", rt_priority,
                 "real time: run the tick loop under SCHED_FIFO at this priority (1-99; needs root)")
      ->check(CLI::Range(1, 99));
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& bad) {
    // a bad command line is bad input (status 2, which the launchers do not restart); --help
    // is no error
    return ihu::command_line_exit(cli, bad);
  }
  try {
    const ihu::Wiring w = ihu::parse_wiring(wiring, "--wiring");
    if (host.empty()) {
      char name[256] = {};
      gethostname(name, sizeof name - 1);
      host = name;
    }
    auto robot = ihu::load_robot(ihu::default_robots_root(), robot_name);
    if (list_devices) {
      for (const auto& d : robot.devices) std::cout << d.name << "\n";
      return 0;
    }
    const ihu::Engine engine = ihu::parse_engine(engine_text, "command line", "--engine");
    const ihu::schema::Safety safety = robot.spec.safety();
    const std::unique_ptr<ihu::Bridge> simulation = ihu::make_simulation_bridge(robot, engine);
    ihu::Bridge& bridge = *simulation;
    if (ros2 && !secure.empty()) {
      // the ROS 2 participant would need an identity of its own (SROS 2's enclaves)
      throw ihu::InputError("command line", "--ros2", "cannot be used with --secure (or IHU_SECURE)", secure);
    }
    ihu::dds::DdsFabric fabric({domain, {}, {}, "bridge_" + robot_name, ihu::parse_pool(pool, "--pool"), secure, "bridge"});
    ihu::BridgeDriver driver(society, w, host, bridge);
    driver.set_abandon_after(std::chrono::milliseconds(abandon_ms));
    ihu::configure_safety(driver, safety, "physics_node");
    if (real_time) driver.set_real_time(deadline_fraction);
    std::unique_ptr<ihu::dds::Ros2StatePublisher> ros2_state;
    if (ros2) {
      ros2_state = std::make_unique<ihu::dds::Ros2StatePublisher>(fabric, domain, robot);
      driver.set_tick_observer([&ros2_state](const ihu::TickRecord& r, const std::vector<double>&) {
        ros2_state->publish(r);
      });
    }
    if (rt_priority > 0) ihu::set_fifo_priority(rt_priority);
    auto endpoint = fabric.open(driver.endpoint_spec(),
                                [&driver](const ihu::Message& m) { driver.on_message(m); });
    driver.attach(endpoint.get());
    endpoint->start();
    std::cout << "physics_node " << robot_name << ": society " << society << ", " << wiring
              << " wiring, " << bridge.devices().size() << " IHUs, domain " << domain
              << (real_time ? ", real time" : "") << ", engine " << ihu::engine_name(engine) << std::endl;
    // secure: a society not complete within 30 s is started again (bridge/bridge_node.hpp)
    const auto join_limit = std::chrono::milliseconds(secure.empty() ? 0 : 30000);
    return ihu::run_bridge_node(fabric, driver, shutdown, "physics_node", bridge.devices().size(), {}, join_limit) ? 0
                                                                                                                  : 1;
  } catch (const ihu::InputError& e) {
    std::cerr << e.what() << std::endl;
    return ihu::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "physics_node: " << e.what() << std::endl;
    return 1;
  }
}
