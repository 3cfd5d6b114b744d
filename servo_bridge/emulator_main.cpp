// servo_emulator: a DYNAMIXEL Protocol 2.0 bus of emulated servos on a pseudo-terminal, for
// running a servo-bus bridge end to end without hardware.
//   hears: instruction packets on the pty (ping, read, write, sync read, sync write, reboot)
//   says:  status packets after --latency-ms, each lost with probability --drop (seeded)
#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <random>
#include <thread>

#include <CLI/CLI.hpp>

#include "servo_bridge/serial_port.hpp"
#include "servo_bridge/servo_emulator.hpp"
#include "society/input_error.hpp"
#include "society/shutdown_signal.hpp"
#include "society/command_line.hpp"

namespace {

// "1-12" or "1,2,5" -> ids; throws InputError naming the value.
std::vector<uint8_t> parse_ids(const std::string& text) {
  std::vector<uint8_t> ids;
  const auto bad = [&] { return ihu::InputError("--ids: not a list of servo ids 0-252 (value '" + text + "')"); };
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t comma = text.find(',', at);
    const std::string part = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    const std::size_t dash = part.find('-');
    int first = 0, last = 0;
    try {
      std::size_t used = 0;
      first = std::stoi(part.substr(0, dash), &used);
      if (used != (dash == std::string::npos ? part.size() : dash)) throw bad();
      last = first;
      if (dash != std::string::npos) {
        last = std::stoi(part.substr(dash + 1), &used);
        if (used != part.size() - dash - 1) throw bad();
      }
    } catch (const std::logic_error&) {
      throw bad();
    }
    if (first < 0 || last > ihu::dynamixel::kMaxId || first > last) throw bad();
    for (int id = first; id <= last; ++id) ids.push_back(static_cast<uint8_t>(id));
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  if (ids.empty()) throw bad();
  return ids;
}

}  // namespace

int main(int argc, char** argv) {
  ihu::ShutdownSignal shutdown;
  CLI::App cli{"Emulated DYNAMIXEL Protocol 2.0 servos on a pseudo-terminal"};
  ihu::add_version_flag(cli);
  std::string ids_text = "1";
  std::string link;
  double latency_ms = 0.5, drop = 0, time_constant_s = 0.02, max_speed = 3400;
  uint64_t seed = 1;
  int baud = 1000000;
  cli.add_option("--ids", ids_text, "servo ids on the bus, e.g. 1-12 or 1,2,7 (default 1)");
  cli.add_option("--link", link, "also make this path a symlink to the pty (removed on exit)");
  cli.add_option("--latency-ms", latency_ms, "delay before each status packet (default 0.5)")->check(CLI::Range(0.0, 1000.0));
  cli.add_option("--drop", drop, "probability that a status packet is lost (default 0)")->check(CLI::Range(0.0, 1.0));
  cli.add_option("--seed", seed, "seed of the lost packets (default 1)")->check(ihu::kNonNegativeInteger);
  cli.add_option("--time-constant-s", time_constant_s, "first-order lag of each servo (default 0.02)")
      ->check(CLI::Range(1e-4, 10.0));
  cli.add_option("--max-speed-units-s", max_speed, "speed limit, position units per second (default 3400)")
      ->check(CLI::Range(1.0, 1e6));
  cli.add_option("--baud", baud, "baud rate the pty is set to (default 1000000)");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& bad) {
    return ihu::command_line_exit(cli, bad);
  }
  try {
    const std::vector<uint8_t> ids = parse_ids(ids_text);
    if (!ihu::SerialPort::supported_baud_rate(baud)) {
      throw ihu::InputError("--baud: not a rate termios can set (value '" + std::to_string(baud) + "')");
    }
    const int master = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0 || !ihu::make_raw(master, baud)) {
      std::cerr << "servo_emulator: cannot make a pseudo-terminal\n";
      return 1;
    }
    const std::string slave_path = ptsname(master);
    // hold the slave side open ourselves, so the master never sees a hang-up between clients
    const int slave_hold = ::open(slave_path.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (slave_hold < 0 || !ihu::make_raw(slave_hold, baud)) {
      std::cerr << "servo_emulator: cannot open " << slave_path << "\n";
      return 1;
    }
    if (!link.empty()) {
      ::unlink(link.c_str());
      if (::symlink(slave_path.c_str(), link.c_str()) != 0) {
        throw ihu::InputError("--link: cannot create a symlink there (value '" + link + "')");
      }
    }
    ihu::dynamixel::EmulatedServoSettings settings;
    settings.time_constant_s = time_constant_s;
    settings.max_speed_units_s = max_speed;
    ihu::dynamixel::ServoEmulator bus(ids, settings);
    std::cout << "servo_emulator: " << ids.size() << " servos (ids " << ids_text << ") on " << slave_path
              << (link.empty() ? "" : " (" + link + ")") << ", latency " << latency_ms << " ms, drop " << drop
              << ", seed " << seed << std::endl;

    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    ihu::dynamixel::Decoder decoder;
    uint64_t instructions = 0, answers = 0, dropped = 0;
    const auto start = std::chrono::steady_clock::now();
    const auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    std::vector<uint8_t> buffer(4096);
    while (!shutdown.wait_for(std::chrono::milliseconds(0))) {
      pollfd p{master, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      const ssize_t n = ::read(master, buffer.data(), buffer.size());
      if (n <= 0) continue;
      decoder.feed(std::span<const uint8_t>(buffer.data(), static_cast<std::size_t>(n)));
      while (auto packet = decoder.next()) {
        ++instructions;
        for (const auto& answer : bus.handle(*packet, seconds())) {
          if (uniform(rng) < drop) {
            ++dropped;
            continue;
          }
          std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(latency_ms));
          const auto bytes = ihu::dynamixel::encode(answer);
          if (::write(master, bytes.data(), bytes.size()) == static_cast<ssize_t>(bytes.size())) ++answers;
        }
      }
    }
    if (!link.empty()) ::unlink(link.c_str());
    std::cout << "servo_emulator: " << instructions << " instructions, " << answers << " status packets sent, "
              << dropped << " dropped, " << decoder.crc_errors() << " CRC errors" << std::endl;
    ::close(slave_hold);
    ::close(master);
    return 0;
  } catch (const ihu::InputError& e) {
    std::cerr << "servo_emulator: " << e.what() << "\n";
    return ihu::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "servo_emulator: " << e.what() << "\n";
    return 1;
  }
}
