// What the stand-up asks of the IHU networks, measured (issue 16, docs/stand_up.md "What a
// standing society needs"): how precisely must the joints be brought to Sony's stand, and how
// large must the networks' weights be to do it.
//   regulator_probe [--experiment experiments/aibo_stand_up.pbtxt] [--dead-bands 0.025,0.05,...]
//                   [--relay-gain 5] [--out-dead-band RAD --out FILE.pbtxt]
// Two scans over the dead band d (rad) of a bang-bang regulator: step a joint's servo up while
// its measured angle is below its stand angle by more than d, down while above by more than d,
// else hold.
//  1. The script: the regulator on the joint-angle sensors' quantised readings (1 degree), no
//     networks, in the experiment's world from its start, for its episode.
//  2. The hand-built society: the same regulator as IHU networks of the experiment's shape,
//     run by the in-process society (the bridge, 31 IhuUnits, the farm) and judged by the task.
//     A joint-angle sensor IHU relays its reading: r(x) = s(a (s(a (x - 1/2)) - 1/2)), s the
//     logistic, a the relay gain (two hidden units, one a constant as the output's bias; the
//     output has none); an actuator IHU hears its joint's sensor IHU and says "up" while
//     g (r* - r) > logit(1/2 + ln 2 / c), with c its output weight and r* the relay of the
//     stand angle, so g sets the dead band: g = logit(1/2 + ln 2 / c) / (d r'(x*) / range).
//     Every other weight is 0; paw and accelerometer IHUs say 1/2.
// Prints per dead band the script's and the society's outcome (fitness, trunk height, paws) and
// the largest weight the society needs, against ESP's initial range here ([-1, 1]).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "evolver_node/champion.hpp"
#include "evolver_node/composer.hpp"
#include "evolver_node/esp/rng.hpp"
#include "evolver_node/experiment.hpp"
#include "evolver_node/farm.hpp"
#include "physics_node/physics_bridge.hpp"
#include "physics_node/robot_model.hpp"
#include "physics_node/world.hpp"
#include "society/inprocess_bus.hpp"
#include "society/input_error.hpp"
#include "society/network.hpp"
#include "society/quantisation.hpp"
#include "society/text_proto.hpp"
#include "society/command_line.hpp"

namespace {

using ihu::DeviceInfo;
using ihu::DeviceKind;

double logistic(double z) { return 1.0 / (1.0 + std::exp(-z)); }
double logit(double p) { return std::log(p / (1 - p)); }

// Each actuator's joint-angle sensor and stand angle.
struct Joint {
  std::size_t actuator = 0, sensor = 0;
  double stand_rad = 0;
};

std::vector<Joint> joints_of(const ihu::RobotDescription& robot) {
  std::vector<Joint> joints;
  for (std::size_t i = 0; i < robot.devices.size(); ++i) {
    if (robot.devices[i].kind != DeviceKind::kActuator) continue;
    const std::string& name = robot.spec.device(static_cast<int>(i)).joint();
    Joint j;
    j.actuator = i;
    bool sensed = false, posed = false;
    for (std::size_t k = 0; k < robot.devices.size(); ++k) {
      if (robot.devices[k].type == ihu::schema::Device::JOINT_ANGLE &&
          robot.spec.device(static_cast<int>(k)).joint() == name) {
        j.sensor = k;
        sensed = true;
      }
    }
    for (const auto& p : robot.pose("stand").joint()) {
      if (p.joint() == name) {
        j.stand_rad = p.position_rad();
        posed = true;
      }
    }
    if (!sensed || !posed) {
      throw ihu::InputError(robot.spec_file.string(), "device.joint",
                            "an actuator with no joint-angle sensor or no stand angle", name);
    }
    joints.push_back(j);
  }
  return joints;
}

struct Outcome {
  double fitness = 0, height_m = 0;
  int paws = 0;
};

// 1. The regulator on the quantised readings, in the experiment's world.
Outcome script(const ihu::RobotDescription& robot, const std::vector<Joint>& joints,
               const std::shared_ptr<const ihu::physics::RobotModel>& model,
               const ihu::physics::Placement& placement,
               const ihu::physics::WorldSettings& settings, uint32_t ticks, double dead_band) {
  ihu::physics::World world(model, placement, settings);
  std::vector<double> raw;
  std::vector<int> commands(robot.devices.size(), 0);
  for (uint32_t t = 0; t < ticks; ++t) {
    world.read_devices(raw);
    for (const Joint& j : joints) {
      const DeviceInfo& s = robot.devices[j.sensor];
      const double angle = s.min + ihu::quantise_sensor(s, raw[j.sensor]) * (s.max - s.min);
      commands[j.actuator] =
          angle < j.stand_rad - dead_band ? 1 : (angle > j.stand_rad + dead_band ? -1 : 0);
    }
    world.command(commands);
    world.step();
  }
  world.read_devices(raw);
  Outcome o;
  o.height_m = world.base().z_m;
  for (std::size_t i = 0; i < robot.devices.size(); ++i) {
    if (robot.devices[i].type == ihu::schema::Device::CONTACT && raw[i] > 0.5) ++o.paws;
  }
  o.fitness = o.paws * o.height_m;
  return o;
}

// 2. The regulator as networks of the experiment's shape (layout: society/network.hpp).
constexpr double kConstantBias = 20;  // a hidden unit at logistic(20) = 1 - 2e-9: the output's bias

struct Regulator {
  double relay_gain = 5;     // a
  double output_weight = 8;  // c: the actuator's output weight
  double dead_band = 0.1;    // rad
};

// The joints a subset names: "all", "none", "j1" / "j2" / "j3" (that joint of every leg), "front"
// / "hind" (every joint of those legs).
bool in_subset(const std::string& subset, const std::string& joint) {
  if (subset == "all") return true;
  if (subset == "none") return false;
  const bool front = joint.rfind("lf", 0) == 0 || joint.rfind("rf", 0) == 0;
  if (subset == "front") return front;
  if (subset == "hind") return !front;
  return joint.size() >= subset.size() &&
         joint.compare(joint.size() - subset.size(), subset.size(), subset) == 0;
}

// The society of regulators: joints outside `subset` hold (every weight of their actuator 0, so
// it says 1/2); `noise` > 0 adds weights uniform in [-noise, noise] to the weights the regulator
// leaves at 0 that `scope` names (the background a search starts from): "all" of them, those of
// the "unused" hidden units (2 and up), those of the "regulator" units (0 and 1: their other
// inputs), or "sparse:K" (K input weights of each hidden unit, drawn at random, nothing else).
std::vector<std::vector<double>> regulator_weights(
    const ihu::RobotDescription& robot, const ihu::NetworkShape& shape,
    const std::vector<Joint>& joints, const Regulator& reg, const std::string& subset, double noise,
    const std::string& scope, ihu::esp::Rng& rng, double& largest, double& largest_gain) {
  if (shape.hidden < 2)
    throw std::runtime_error("the hand-built society needs 2 hidden units per network");
  const std::size_t n = robot.devices.size();
  const std::size_t genes = static_cast<std::size_t>(shape.neuron_genes());
  const std::size_t bias = static_cast<std::size_t>(shape.inputs), out = genes - 1;
  std::vector<std::vector<double>> w(
      n, std::vector<double>(static_cast<std::size_t>(shape.weight_count()), 0.0));
  const double a = reg.relay_gain, c = reg.output_weight;
  const auto relay = [a](double x) { return logistic(a * (logistic(a * (x - 0.5)) - 0.5)); };
  const auto relay_slope = [a, relay](double x) {  // dr/dx
    const double h = logistic(a * (x - 0.5)), r = relay(x);
    return r * (1 - r) * a * h * (1 - h) * a;
  };
  largest_gain = 0;
  for (const Joint& j : joints) {
    // the sensor IHU relays its own reading (its own slot)
    std::vector<double>& s = w[j.sensor];
    s[j.sensor] = a;
    s[bias] = -a / 2;
    s[out] = a;
    s[genes + bias] = kConstantBias;
    s[genes + out] = -a / 2;
    // the actuator IHU: up while g (r* - r) clears the threshold
    if (!in_subset(subset, robot.spec.device(static_cast<int>(j.actuator)).joint())) continue;
    const DeviceInfo& d = robot.devices[j.sensor];
    const double x_star = ihu::quantise_sensor(d, j.stand_rad);
    const double threshold = logit(0.5 + std::log(2.0) / c);
    const double g = threshold / (reg.dead_band * relay_slope(x_star) / (d.max - d.min));
    largest_gain = std::max(largest_gain, g);
    std::vector<double>& u = w[j.actuator];
    u[j.sensor] = -g;
    u[bias] = g * relay(x_star);
    u[out] = c;
    u[genes + bias] = kConstantBias;
    u[genes + out] = -c / 2;
  }
  largest = 0;
  for (auto& net : w) {
    for (std::size_t k = 0; k < net.size(); ++k) {
      if (k % genes == bias && net[k] == kConstantBias)
        continue;  // the constant unit's saturation, any large bias
      largest = std::max(largest, std::abs(net[k]));
    }
    if (noise <= 0) continue;
    const int sparse = scope.rfind("sparse:", 0) == 0 ? std::stoi(scope.substr(7)) : 0;
    for (std::size_t h = 0; h < static_cast<std::size_t>(shape.hidden); ++h) {
      double* unit = net.data() + h * genes;
      if (sparse > 0) {
        for (int k = 0; k < sparse; ++k) {
          double& x =
              unit[static_cast<std::size_t>(rng.uniform() * static_cast<double>(shape.inputs))];
          if (x == 0) x = rng.uniform(-noise, noise);
        }
        continue;
      }
      if ((scope == "unused" && h < 2) || (scope == "regulator" && h >= 2)) continue;
      for (std::size_t k = 0; k < genes; ++k) {
        if (unit[k] == 0) unit[k] = rng.uniform(-noise, noise);
      }
    }
  }
  return w;
}

std::vector<double> parse_list(const std::string& text, const std::string& flag) {
  std::vector<double> v;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || item.empty() || !(x > 0))
      throw ihu::InputError("command line", flag, "a comma-separated list of numbers > 0", text);
    v.push_back(x);
    at = comma + 1;
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{
      "What the stand-up asks of the IHU networks: a regulator to Sony's stand (docs/stand_up.md)"};
  ihu::add_version_flag(cli);
  std::filesystem::path experiment_file = "experiments/aibo_stand_up.pbtxt", out_file;
  std::string bands = "0.025,0.05,0.1,0.2,0.3,0.4,0.6,0.8", noises = "0.1,0.2,0.3,0.5,1";
  std::string subsets = "none,j1,j2,j3,j1+j2,j1+j3,j2+j3,front,hind";
  Regulator reg;
  reg.dead_band = 0.3;
  std::string scope = "all", scans = "123";
  int samples = 20;
  uint64_t seed = 1;
  cli.add_option("--experiment", experiment_file,
                 "a stand-up experiment: robot, network, start, episode, physics");
  cli.add_option("--dead-bands", bands,
                 "scan 1: the regulator's dead bands (rad, comma-separated)");
  cli.add_option("--relay-gain", reg.relay_gain, "a: the sensor IHUs' relay gain")
      ->check(CLI::Range(0.1, 100.0));
  cli.add_option("--output-weight", reg.output_weight, "c: the actuator IHUs' output weight")
      ->check(CLI::Range(1.5, 100.0));
  cli.add_option("--dead-band", reg.dead_band, "scans 2 and 3, and --out: the dead band (rad)")
      ->check(CLI::PositiveNumber);
  cli.add_option("--subsets", subsets,
                 "scan 2: the joints that regulate (all, j1, j2, j3, front, hind, joined by +), "
                 "the rest hold");
  cli.add_option(
      "--noise", noises,
      "scan 3: background weights uniform in [-r, r] over the regulators (comma-separated r)");
  cli.add_option(
         "--noise-on", scope,
         "scan 3: which weights: all, unused (hidden units 2+), regulator (units 0-1), sparse:K")
      ->check([](const std::string& v) {
        if (v == "all" || v == "unused" || v == "regulator") return std::string();
        if (v.rfind("sparse:", 0) == 0 && v.size() > 7 &&
            v.find_first_not_of("0123456789", 7) == std::string::npos &&
            std::stoi(v.substr(7)) >= 1)
          return std::string();
        return "all, unused, regulator or sparse:K (K >= 1), not '" + v + "'";
      });
  cli.add_option("--samples", samples, "scan 3: societies per noise level")
      ->check(CLI::Range(1, 10000));
  cli.add_option("--seed", seed, "scan 3: the background weights' seed")->check(ihu::kNonNegativeInteger);
  cli.add_option("--scans", scans, "which scans to run, e.g. 13")->check([](const std::string& v) {
    return !v.empty() && v.find_first_not_of("123") == std::string::npos
               ? std::string()
               : "digits 1-3, not '" + v + "'";
  });
  cli.add_option("--out", out_file, "write the hand-built society at --dead-band as a champion");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& bad) {
    return ihu::command_line_exit(cli, bad);
  }
  try {
    const std::vector<double> dead_bands = parse_list(bands, "--dead-bands"),
                              noise_levels = parse_list(noises, "--noise");
    const auto root = ihu::default_robots_root();
    const ihu::schema::Experiment experiment = ihu::evolver::load_experiment(experiment_file, root);
    const ihu::RobotDescription robot = ihu::load_robot(root, experiment.robot());
    const ihu::NetworkShape shape = ihu::evolver::network_shape(experiment, robot);
    const std::vector<Joint> joints = joints_of(robot);
    const auto model = ihu::physics::build_robot_model(robot);
    const ihu::EpisodeStart start = ihu::evolver::default_episode(experiment, robot);
    const ihu::physics::Placement placement = ihu::physics::placement_for(robot, start);
    const ihu::physics::WorldSettings settings{start.control_period_s, start.substeps,
                                               start.physics};

    ihu::InProcessBus bus;
    ihu::evolver::InProcessSociety society(bus, robot,
                                           ihu::parse_wiring(experiment.wiring(), "wiring"), 0);
    ihu::evolver::Farm farm(bus, ihu::evolver::FarmOptions{robot.name});
    farm.wait_for_societies(1);
    ihu::evolver::LoadedChampion champion;
    champion.robot = robot;
    champion.shape = shape;
    const std::vector<int> hidden(robot.devices.size(), shape.hidden);
    const auto in_society = [&](const std::vector<std::vector<double>>& w) {
      champion.champion = ihu::evolver::make_champion(experiment, robot, shape, w, hidden, 0, 0);
      return farm.run({ihu::evolver::champion_request(champion, start)}).front();
    };
    const auto describe = [](const ihu::EpisodeResult& r) {
      char text[80];
      std::snprintf(text, sizeof text, "%.4f: %.4f m, %g paws", r.fitness,
                    r.measurement("final_height_m"), r.measurement("contacts_down"));
      return std::string(text);
    };
    ihu::esp::Rng rng(seed);
    double largest = 0, gain = 0;

    std::printf("%s: %s from '%s', %u ticks; relay gain a %g, actuator output weight c %g\n",
                experiment_file.string().c_str(), experiment.task().name().c_str(),
                start.pose.c_str(), start.ticks, reg.relay_gain, reg.output_weight);
    if (scans.find('1') != std::string::npos) {
      std::printf("1. every joint regulated\n%-10s | %-28s | %-28s | %s\n", "dead band",
                  "script on the readings", "hand-built society", "largest |w| (largest g)");
      for (const double band : dead_bands) {
        const Outcome s = script(robot, joints, model, placement, settings, start.ticks, band);
        Regulator r = reg;
        r.dead_band = band;
        const ihu::EpisodeResult e = in_society(
            regulator_weights(robot, shape, joints, r, "all", 0, "all", rng, largest, gain));
        std::printf("%6.3f rad | %.4f: %.4f m, %d paws     | %-28s | %.2f (%.2f)\n", band,
                    s.fitness, s.height_m, s.paws, describe(e).c_str(), largest, gain);
        std::fflush(stdout);
      }
    }
    if (scans.find('2') != std::string::npos) {
      std::printf("2. only some joints regulated (dead band %g rad), the rest hold\n",
                  reg.dead_band);
      std::size_t from = 0;
      while (from <= subsets.size()) {
        const std::size_t comma = std::min(subsets.find(',', from), subsets.size());
        const std::string item = subsets.substr(from, comma - from);
        from = comma + 1;
        // "j1+j2": the union of the parts
        std::vector<std::vector<double>> w;
        std::size_t at = 0;
        while (at <= item.size()) {
          const std::size_t plus = std::min(item.find('+', at), item.size());
          const std::string part = item.substr(at, plus - at);
          at = plus + 1;
          if (part != "all" && part != "none" && part != "j1" && part != "j2" && part != "j3" &&
              part != "front" && part != "hind") {
            throw ihu::InputError("command line", "--subsets",
                                  "all, none, j1, j2, j3, front or hind, joined by +", item);
          }
          const auto part_w =
              regulator_weights(robot, shape, joints, reg, part, 0, "all", rng, largest, gain);
          if (w.empty()) {
            w = part_w;
          } else {
            for (std::size_t i = 0; i < w.size(); ++i) {
              for (std::size_t k = 0; k < w[i].size(); ++k) {
                if (w[i][k] == 0) w[i][k] = part_w[i][k];
              }
            }
          }
        }
        std::printf("%-10s | %s\n", item.c_str(), describe(in_society(w)).c_str());
        std::fflush(stdout);
      }
    }
    if (scans.find('3') != std::string::npos) {
      std::printf(
          "3. every joint regulated (dead band %g rad) under background weights on %s, %d "
          "societies each (seed %llu)\n",
          reg.dead_band, scope.c_str(), samples, static_cast<unsigned long long>(seed));
      std::printf("%-10s | %-12s | %-12s | %s\n", "noise r", "mean fitness", "best",
                  "four paws at >= 0.131 m");
      for (const double noise : noise_levels) {
        double sum = 0, best = 0;
        int standing = 0;
        for (int k = 0; k < samples; ++k) {
          const ihu::EpisodeResult e = in_society(regulator_weights(
              robot, shape, joints, reg, "all", noise, scope, rng, largest, gain));
          sum += e.fitness;
          best = std::max(best, e.fitness);
          if (e.measurement("contacts_down") == 4 && e.measurement("final_height_m") >= 0.131)
            ++standing;
        }
        std::printf("%10g | %12.4f | %12.4f | %d of %d\n", noise, sum / samples, best, standing,
                    samples);
        std::fflush(stdout);
      }
    }

    if (!out_file.empty()) {
      const ihu::EpisodeResult e = in_society(
          regulator_weights(robot, shape, joints, reg, "all", 0, "all", rng, largest, gain));
      champion.champion.set_fitness(e.fitness);
      ihu::write_text_proto(out_file, champion.champion);
      std::printf("champion (dead band %g rad, fitness %.17g): %s\n", reg.dead_band, e.fitness,
                  out_file.string().c_str());
    }
    return 0;
  } catch (const ihu::InputError& e) {
    std::cerr << "regulator_probe: " << e.what() << std::endl;
    return ihu::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "regulator_probe: " << e.what() << std::endl;
    return 1;
  }
}
