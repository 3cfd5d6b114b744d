// emergency_stop: engages (or releases) the emergency stop of every bridge of a pool, or of one
// society's. Any participant may; each bridge turns its robot's torque off, loses the episode
// in hand and runs none until every source that engaged it released it.
// --hold keeps it engaged until Ctrl-C / TERM, then releases it (a stop button); meanwhile a
// bridge that starts hears it too (the sample is durable while its writer runs).
//   says: ihu/emergency_stop (reliable, transient-local)
#include <unistd.h>

#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>

#include "dds/dds_fabric.hpp"
#include "society/input_error.hpp"
#include "society/messages.hpp"
#include "society/shutdown_signal.hpp"
#include "society/command_line.hpp"

int main(int argc, char** argv) {
  ihu::ShutdownSignal shutdown;
  CLI::App cli{"Emergency stop of the IHU bridges of a pool, over Fast DDS"};
  ihu::add_version_flag(cli);
  bool release = false;
  int64_t society = -1;
  std::string reason, source;
  int domain = ihu::dds::default_domain();
  std::string pool = ihu::dds::default_pool();
  double wait_s = 5;
  bool hold = false;
  cli.add_flag("--release", release, "release the stop this source engaged");
  cli.add_flag("--hold", hold, "stay engaged until Ctrl-C / TERM, then release");
  cli.add_option("--society", society, "only this society's bridge (default: every bridge of the pool)")
      ->check(CLI::Range(int64_t{0}, int64_t{0xFFFFFFFE}));
  cli.add_option("--reason", reason, "why, for the bridges' logs");
  cli.add_option("--source", source, "who (default: emergency_stop@HOST)");
  cli.add_option("--domain", domain, "DDS domain id");
  cli.add_option("--pool", pool, "pool of the bridges (default: $IHU_POOL or 'default')");
  std::string secure = ihu::dds::default_secure_dir().string();
  cli.add_option("--secure", secure, "DDS-Security: the society's directory from launch_scripts/secure_society.sh (default: $IHU_SECURE)");
  cli.add_option("--wait-s", wait_s, "wait this long for the bridges to be heard (default 5)")->check(CLI::Range(0.1, 600.0));
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& bad) {
    return ihu::command_line_exit(cli, bad);
  }
  try {
    if (source.empty()) {
      char host[256] = {};
      gethostname(host, sizeof host - 1);
      source = std::string("emergency_stop@") + host;
    }
    ihu::dds::DdsFabric fabric({domain, {}, {}, "emergency_stop", ihu::parse_pool(pool, "--pool"), secure, "operator"});
    ihu::EndpointSpec spec;
    spec.name = "emergency_stop";
    spec.says = {ihu::Topic::kEmergencyStop};
    auto endpoint = fabric.open(spec, [](const ihu::Message&) {});
    endpoint->start();
    // give the bridges time to match, then say it; wait for them to take it (reliable)
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
    int bridges = 0;
    while (std::chrono::steady_clock::now() < deadline) {
      fabric.spin_until([&] { bridges = endpoint->matched_readers(ihu::Topic::kEmergencyStop); return true; },
                        std::chrono::milliseconds(0));
      if (bridges > 0) {
        // more may still be matching: a little longer
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        fabric.spin_until([&] { bridges = endpoint->matched_readers(ihu::Topic::kEmergencyStop); return true; },
                          std::chrono::milliseconds(0));
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    ihu::EmergencyStop stop;
    stop.society = society < 0 ? ihu::kAllSocieties : static_cast<uint32_t>(society);
    stop.engaged = !release;
    stop.source = source;
    stop.reason = reason;
    fabric.spin_until([&] { endpoint->send(stop); return true; }, std::chrono::milliseconds(0));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    std::cout << "emergency_stop: " << (release ? "released" : "engaged") << " by " << source << " for "
              << (society < 0 ? "every society" : "society " + std::to_string(society)) << " of pool " << pool
              << " on domain " << domain << "; " << bridges << " bridge(s) heard" << std::endl;
    if (hold && !release) {
      std::cout << "emergency_stop: holding; Ctrl-C releases" << std::endl;
      while (!shutdown.wait_for(std::chrono::milliseconds(100))) {
      }
      stop.engaged = false;
      fabric.spin_until([&] { endpoint->send(stop); return true; }, std::chrono::milliseconds(0));
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      std::cout << "emergency_stop: released by " << source << std::endl;
    }
    return bridges > 0 ? 0 : 1;
  } catch (const ihu::InputError& e) {
    std::cerr << e.what() << std::endl;
    return ihu::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "emergency_stop: " << e.what() << std::endl;
    return 1;
  }
}
