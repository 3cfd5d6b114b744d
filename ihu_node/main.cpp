// ihu_node: one Intelligent Hardware Unit as its own process.
//   hears: ihu/manifest, ihu/chromosome, ihu/frame (+ ihu/output in the mesh wiring)
//   says:  ihu/output (o_i(t) every tick), ihu/ready (chromosome loaded)
#include <iostream>

#include <CLI/CLI.hpp>

#include "dds/dds_fabric.hpp"
#include "ihu_node/ihu_app.hpp"
#include "society/input_error.hpp"
#include "society/robot_description.hpp"
#include "society/shutdown_signal.hpp"
#include "society/command_line.hpp"

int main(int argc, char** argv) {
  ihu::ShutdownSignal shutdown;
  ihu::stop_with_launcher();
  CLI::App cli{"One IHU of a society: a network for one device, over Fast DDS"};
  ihu::add_version_flag(cli);
  ihu::IhuOptions options;
  std::string wiring = "relay";
  int domain = ihu::dds::default_domain();
  cli.add_option("--robot", options.robot, "robot folder name under robots/")->required();
  cli.add_option("--device", options.device, "device (IHU) name of the robot")->required();
  cli.add_option("--society", options.society, "society id")->required()->check(ihu::kNonNegativeInteger);
  cli.add_option("--wiring", wiring, "mesh or relay");
  cli.add_option("--domain", domain, "DDS domain id");
  std::string pool = ihu::dds::default_pool();
  cli.add_option("--pool", pool, "pool (experiment) of the society (default: $IHU_POOL or 'default')");
  std::string secure = ihu::dds::default_secure_dir().string();
  cli.add_option("--secure", secure, "DDS-Security: the society's directory from launch_scripts/secure_society.sh (default: $IHU_SECURE)");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& bad) {
    // a bad command line is bad input (status 2, which the launchers do not restart); --help
    // is no error
    return ihu::command_line_exit(cli, bad);
  }
  try {
    options.wiring = ihu::parse_wiring(wiring, "--wiring");
    // the device must exist in the robot folder, so a typo fails now and not silently
    const auto robot = ihu::load_robot(ihu::default_robots_root(), options.robot);
    if (robot.device_index(options.device) < 0) {
      throw ihu::InputError(robot.spec_file.string(), "device", "robot has no such device",
                            options.device);
    }
    // a relay IHU hears only its bridge and its evolver: it need not discover the other IHUs
    const auto discovery = options.wiring == ihu::Wiring::kRelay ? ihu::dds::Discovery::kLeaf
                                                                 : ihu::dds::Discovery::kEveryone;
    ihu::dds::DdsFabric fabric({domain,
                                {},
                                {},
                                "ihu_" + options.device,
                                ihu::parse_pool(pool, "--pool"),
                                secure,
                                "ihu_" + options.device,
                                discovery});
    ihu::IhuApp app(fabric, options);
    std::cout << "ihu_node " << options.device << ": society " << options.society << ", "
              << wiring << " wiring, domain " << domain << std::endl;
    while (!shutdown.wait_for(std::chrono::milliseconds(200))) {
      if (const std::string error = app.fatal_error(); !error.empty()) {
        std::cerr << "ihu_node " << options.device << ": " << error << std::endl;
        return ihu::kExitBadInput;
      }
    }
    std::cout << app.summary() << std::endl;
    return 0;
  } catch (const ihu::InputError& e) {
    std::cerr << e.what() << std::endl;
    return ihu::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "ihu_node: " << e.what() << std::endl;
    return 1;
  }
}
