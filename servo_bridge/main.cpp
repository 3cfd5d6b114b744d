// servo_bridge_node: the bridge of one IHU society to a DYNAMIXEL servo bus, in real time.
//   hears: ihu/episode_start, ihu/ready, ihu/output;  the bus: status packets
//   says:  ihu/manifest (durable), ihu/frame (every 32 ms), ihu/episode_result;  the bus:
//          Sync Write of goals, Sync Read of positions each tick
#include <unistd.h>

#include <iostream>

#include <CLI/CLI.hpp>

#include "bridge/bridge_driver.hpp"
#include "bridge/bridge_node.hpp"
#include "servo_bridge/servo_bus_bridge.hpp"
#include "society/input_error.hpp"
#include "society/shutdown_signal.hpp"
#include "society/command_line.hpp"

int main(int argc, char** argv) {
  ihu::ShutdownSignal shutdown;
  ihu::stop_with_launcher();
  CLI::App cli{"Servo-bus bridge of one IHU society (DYNAMIXEL Protocol 2.0), over Fast DDS"};
  ihu::add_version_flag(cli);
  std::string robot_name, bus_file, port, host, wiring = "relay";
  uint32_t society = 0;
  int domain = ihu::dds::default_domain();
  std::string pool = ihu::dds::default_pool();
  bool list_devices = false, lockstep = false;
  int abandon_ms = 5000;
  double deadline_fraction = 0.5;
  cli.add_option("--robot", robot_name, "robot folder name under robots/")->required();
  cli.add_option("--bus", bus_file, "servo mapping, port and baud rate (default: robots/ROBOT/servo_bus.pbtxt)");
  cli.add_option("--port", port, "serial port, instead of the bus file's");
  cli.add_option("--society", society, "society id (default 0)")->check(ihu::kNonNegativeInteger);
  cli.add_flag("--list-devices", list_devices, "print the robot's IHU device names and exit");
  cli.add_option("--wiring", wiring, "mesh or relay");
  cli.add_option("--domain", domain, "DDS domain id");
  cli.add_option("--pool", pool, "pool (experiment) of the society (default: $IHU_POOL or 'default')");
  std::string secure = ihu::dds::default_secure_dir().string();
  cli.add_option("--secure", secure, "DDS-Security: the society's directory from launch_scripts/secure_society.sh (default: $IHU_SECURE)");
  cli.add_option("--host", host, "host label announced in the manifest (default: hostname)");
  cli.add_option("--abandon-after-ms", abandon_ms, "answer an episode lost when no IHU spoke this long")
      ->check(CLI::Range(100, 3600000));
  cli.add_option("--deadline-fraction", deadline_fraction,
                 "IHU outputs count if heard within this fraction of the period (default 0.5)")
      ->check(CLI::Range(0.01, 1.0));
  cli.add_flag("--lockstep", lockstep, "tick as fast as the society and the bus allow, not by the clock");
  int rt_priority = 0;
  cli.add_option("--rt-priority", rt_priority,
                 "real time: run the tick loop under SCHED_FIFO at this priority (1-99; needs root)")
      ->check(CLI::Range(1, 99));
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& bad) {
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
    if (bus_file.empty()) bus_file = (robot.directory / "servo_bus.pbtxt").string();
    const ihu::schema::Safety safety = robot.spec.safety();
    ihu::ServoBusBridge bridge(std::move(robot), bus_file, port);
    ihu::dds::DdsFabric fabric({domain, {}, {}, "bridge_" + robot_name, ihu::parse_pool(pool, "--pool"), secure, "bridge"});
    ihu::BridgeDriver driver(society, w, host, bridge);
    driver.set_abandon_after(std::chrono::milliseconds(abandon_ms));
    ihu::configure_safety(driver, safety, "servo_bridge_node");
    if (!lockstep) driver.set_real_time(deadline_fraction);
    if (rt_priority > 0) ihu::set_fifo_priority(rt_priority);
    auto endpoint = fabric.open(driver.endpoint_spec(), [&driver](const ihu::Message& m) { driver.on_message(m); });
    driver.attach(endpoint.get());
    endpoint->start();
    std::cout << "servo_bridge_node " << robot_name << ": society " << society << ", " << wiring << " wiring, "
              << bridge.devices().size() << " IHUs, bus " << bridge.port() << ", domain " << domain
              << (lockstep ? ", lockstep" : ", real time") << std::endl;
    ihu::run_bridge_node(fabric, driver, shutdown, "servo_bridge_node", bridge.devices().size(), [&] {
      const auto& c = bridge.counters();
      return std::to_string(c.ticks) + " bus ticks, " + std::to_string(c.retries) + " status packets asked again, " +
             std::to_string(c.missing) + " positions missed, " + std::to_string(c.status_errors) + " status errors";
    });
    return 0;
  } catch (const ihu::InputError& e) {
    std::cerr << e.what() << std::endl;
    return ihu::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "servo_bridge_node: " << e.what() << std::endl;
    return 1;
  }
}
