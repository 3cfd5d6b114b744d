// Behaviour cloning of the IHU society (issue 16, docs/stand_up.md "Can the society express
// it?"): fits the 31 IHU networks by supervised learning to a scripted stand-up or crawl, then
// runs the cloned society closed-loop. It separates a search failure from a limit of the architecture:
// if networks of the experiment's shape, each hearing only what it hears in the society, can
// be fitted to get the robot up, the stand-up is expressible and the optimiser's failure is
// the search's.
//   clone_society [--experiment experiments/aibo_stand_up.pbtxt] [--out FILE.pbtxt]
//                 [--dagger 10] [--epochs 3000] [--seed 1] [--reflex]
// The demonstration, by the experiment's task: for the stand-up, every servo stepping straight
// toward Sony's stand angles from the experiment's start (the scripted stand-up of
// tests/aibo_model_test.cpp, one command step per tick); for the walk, the rule-keeping crawl of
// docs/walk.md on the experiment's robot (bench/scripted_motion.hpp CrawlScript: the 12.5 mm/s
// crawl on raw paw switches, or the 26.8 mm/s one where the experiment debounces them over 2
// ticks, or on a robot with interpolated servos the 16.1 mm/s one that lifts every paw), judged under all four rules; or with --reflex the reflex crawl (scripted_motion.hpp
// ReflexCrawl), whose every command is a function of the sensors, so that DAgger's labels of the
// states a cloned society visits are the crawl's own; each for the experiment's episode. What each IHU hears at tick t is what it would hear in
// the society if every IHU had said at t-1 what the script makes it say: an actuator IHU the
// level of its scripted command (0, 0.5, 1), a sensor IHU its quantised reading; a sensor IHU
// hears its own reading in its own slot. Each network (the experiment's: 31 inputs, 8 logistic
// hidden units, one logistic output, no output bias; a recurrent one with its recurrent weights
// at 0) is fitted to those pairs by Adam on the
// squared error (actuator targets 1/6, 1/2, 5/6: the middles of the thirds the IHU maps to
// down, hold, up; sensor targets their levels). A cloned society drifts from the states it was
// shown; --dagger N then runs it closed-loop N times, labels every state it visits with the
// script's command for that state (the script is a function of the servo targets: DAgger, Ross,
// Gordon and Bagnell 2011) and refits on everything gathered.
// Prints, per round, the fit (the share of ticks each network's quantised output equals its
// target) and the closed-loop outcome (fitness, height, paws); writes the last round's
// networks as a champion whose fitness is the closed-loop one through the in-process society
// (the bridge, 31 IhuUnits and the farm), which the tool checks against its own run of the
// loop: `evolver_node evaluate --champion FILE` replays it, in-process or over DDS.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Dense>

#include "bench/scripted_motion.hpp"
#include "evolver_node/champion.hpp"
#include "evolver_node/composer.hpp"
#include "evolver_node/esp/rng.hpp"
#include "evolver_node/experiment.hpp"
#include "evolver_node/farm.hpp"
#include "physics_node/physics_bridge.hpp"
#include "physics_node/robot_model.hpp"
#include "physics_node/world.hpp"
#include "society/inprocess_bus.hpp"
#include "tasks/task.hpp"
#include "society/network.hpp"
#include "society/quantisation.hpp"
#include "society/input_error.hpp"
#include "society/text_proto.hpp"
#include "society/command_line.hpp"

namespace {

using ihu::DeviceKind;
using ihu::DeviceInfo;

// The scripted stand-up's command for every actuator from the world's readings (an actuator
// reads its target): one step toward Sony's stand angle unless within half a step.
std::vector<int> script_commands(const ihu::RobotDescription& robot, const std::vector<double>& goal,
                                 const std::vector<double>& raw) {
  std::vector<int> c(robot.devices.size(), 0);
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (robot.devices[i].kind != DeviceKind::kActuator || std::isnan(goal[i])) continue;
    const double half_step = 0.5 * robot.devices[i].command_step;
    c[i] = raw[i] < goal[i] - half_step ? 1 : (raw[i] > goal[i] + half_step ? -1 : 0);
  }
  return c;
}

// What every IHU says at a tick, if it says what the script makes it say: an actuator its
// command's level, a sensor its quantised reading.
std::vector<double> scripted_outputs(const ihu::RobotDescription& robot, const std::vector<double>& raw,
                                     const std::vector<int>& commands) {
  std::vector<double> o(robot.devices.size());
  for (std::size_t i = 0; i < o.size(); ++i) {
    const DeviceInfo& d = robot.devices[i];
    o[i] = d.kind == DeviceKind::kActuator ? ihu::command_level(static_cast<ihu::Command>(commands[i]))
                                           : ihu::quantise_sensor(d, raw[i]);
  }
  return o;
}

// The demonstration's policy: the script's commands at tick t for the world's readings (an
// actuator reads its target), so that a state a cloned society visits can be labelled too.
class Expert {
 public:
  Expert(const ihu::RobotDescription& robot, const ihu::schema::Experiment& e, bool reflex) : robot_(robot) {
    if (e.task().name() == "walk" && reflex) {
      reflex_ = std::make_unique<ihu::scripted::ReflexCrawl>(robot, ihu::scripted::Reflex{});
      what_ = "the reflex crawl of docs/walk.md (no clock: every command from the sensors)";
      return;
    }
    if (e.task().name() == "walk") {
      // docs/walk.md's rule-keeping crawl for the experiment's paw switches
      ihu::scripted::Crawl c = e.task().contact_debounce_ticks() <= 1 ? ihu::scripted::raw_switch_crawl()
                               : robot.spec.servo_model().interpolate_targets() ? ihu::scripted::interpolated_crawl()
                                                                                : ihu::scripted::debounced_crawl();
      c.paw_debounce_ticks = e.task().contact_debounce_ticks();
      crawl_ = std::make_unique<ihu::scripted::CrawlScript>(robot, c, e.control_period_s());
      what_ = "the crawl of docs/walk.md (cycle " + std::to_string(c.cycle_s).substr(0, 3) + " s)";
      return;
    }
    stand_.assign(robot.devices.size(), NAN);
    for (std::size_t i = 0; i < robot.devices.size(); ++i) {
      for (const auto& j : robot.pose("stand").joint()) {
        if (robot.devices[i].kind == DeviceKind::kActuator && j.joint() == robot.spec.device(static_cast<int>(i)).joint()) {
          stand_[i] = j.position_rad();
        }
      }
    }
    what_ = "every servo stepping toward Sony's stand";
  }
  std::vector<int> commands(int t, const std::vector<double>& raw) const {
    if (reflex_) {
      std::vector<int> c;
      reflex_->commands(raw, c);
      return c;
    }
    if (!crawl_) return script_commands(robot_, stand_, raw);
    std::vector<double> goals;
    std::vector<int> c;
    crawl_->goals(t, goals);
    ihu::scripted::crawl_commands(goals, raw, c);
    return c;
  }
  const std::string& what() const { return what_; }

 private:
  const ihu::RobotDescription& robot_;
  std::vector<double> stand_;
  std::unique_ptr<ihu::scripted::CrawlScript> crawl_;
  std::unique_ptr<ihu::scripted::ReflexCrawl> reflex_;
  std::string what_;
};

// One training pair per IHU and tick: its inputs and its target.
struct Samples {
  std::vector<Eigen::MatrixXd> inputs;   // per IHU: ticks x devices
  std::vector<Eigen::VectorXd> targets;  // per IHU: ticks
};

double fit_target(const DeviceInfo& d, double level) {
  if (d.kind != DeviceKind::kActuator) return level;
  return level < 0.25 ? 1.0 / 6 : level > 0.75 ? 5.0 / 6 : 0.5;
}

// Appends one episode's pairs: at tick t IHU i hears outputs[t-1] (zeros at t = 0) with its own
// slot its quantised reading (sensor) or its own previous output (actuator), and is to say
// labels[t].
void append(Samples& s, const ihu::RobotDescription& robot, const std::vector<std::vector<double>>& raw,
            const std::vector<std::vector<double>>& heard, const std::vector<std::vector<double>>& labels) {
  const std::size_t n = robot.devices.size(), ticks = raw.size();
  for (std::size_t i = 0; i < n; ++i) {
    const DeviceInfo& d = robot.devices[i];
    Eigen::MatrixXd x(ticks, static_cast<Eigen::Index>(n));
    Eigen::VectorXd y(static_cast<Eigen::Index>(ticks));
    for (std::size_t t = 0; t < ticks; ++t) {
      for (std::size_t j = 0; j < n; ++j) {
        x(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(j)) = t == 0 ? 0.0 : heard[t - 1][j];
      }
      x(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(i)) =
          d.kind == DeviceKind::kSensor ? ihu::quantise_sensor(d, raw[t][i]) : (t == 0 ? 0.0 : heard[t - 1][i]);
      y(static_cast<Eigen::Index>(t)) = fit_target(d, labels[t][i]);
    }
    if (s.inputs.size() < n) {
      s.inputs.push_back(x);
      s.targets.push_back(y);
    } else {
      Eigen::MatrixXd& X = s.inputs[i];
      Eigen::VectorXd& Y = s.targets[i];
      X.conservativeResize(X.rows() + x.rows(), Eigen::NoChange);
      X.bottomRows(x.rows()) = x;
      Y.conservativeResize(Y.size() + y.size());
      Y.tail(y.size()) = y;
    }
  }
}

// Fits one network (the society's layout, docs/network.md: per hidden unit its input weights,
// its bias, [its recurrent weights,] its output weight) to (x, y) by full-batch Adam on the mean
// squared error, from `w`. A recurrent network is fitted with its recurrent weights at 0: a
// feed-forward map is one of the networks of its shape.
void fit(std::vector<double>& w, const ihu::NetworkShape& shape, const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
         int epochs) {
  const Eigen::Index n = x.cols(), m = x.rows(), h = shape.hidden;
  const Eigen::Index genes = shape.neuron_genes();
  const Eigen::Index out_at = genes - 1;  // the output weight closes each neuron's genes
  for (Eigen::Index k = 0; k < h; ++k) {
    for (Eigen::Index r = n + 1; r < out_at; ++r) w[static_cast<std::size_t>(k * genes + r)] = 0;
  }
  Eigen::MatrixXd W(h, n);  // input weights
  Eigen::VectorXd b(h), v(h);
  for (Eigen::Index k = 0; k < h; ++k) {
    for (Eigen::Index i = 0; i < n; ++i) W(k, i) = w[static_cast<std::size_t>(k * genes + i)];
    b(k) = w[static_cast<std::size_t>(k * genes + n)];
    v(k) = w[static_cast<std::size_t>(k * genes + out_at)];
  }
  const double rate = 0.01, beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  Eigen::MatrixXd mW = Eigen::MatrixXd::Zero(h, n), sW = mW;
  Eigen::VectorXd mb = Eigen::VectorXd::Zero(h), sb = mb, mv = mb, sv = mb;
  const auto logistic = [](double z) { return 1.0 / (1.0 + std::exp(-z)); };
  for (int epoch = 1; epoch <= epochs; ++epoch) {
    const Eigen::MatrixXd a = ((x * W.transpose()).rowwise() + b.transpose()).unaryExpr(logistic);  // m x h
    const Eigen::VectorXd out = (a * v).unaryExpr(logistic);                                          // m
    const Eigen::VectorXd d_out = (2.0 / static_cast<double>(m)) * (out - y).cwiseProduct(out.cwiseProduct(
                                                                       Eigen::VectorXd::Ones(m) - out));
    const Eigen::VectorXd g_v = a.transpose() * d_out;
    const Eigen::MatrixXd d_a = (d_out * v.transpose()).cwiseProduct(a.cwiseProduct(Eigen::MatrixXd::Ones(m, h) - a));
    const Eigen::MatrixXd g_W = d_a.transpose() * x;
    const Eigen::VectorXd g_b = d_a.colwise().sum().transpose();
    const double c1 = 1 - std::pow(beta1, epoch), c2 = 1 - std::pow(beta2, epoch);
    mW = beta1 * mW + (1 - beta1) * g_W;
    sW = beta2 * sW + (1 - beta2) * g_W.cwiseProduct(g_W);
    mb = beta1 * mb + (1 - beta1) * g_b;
    sb = beta2 * sb + (1 - beta2) * g_b.cwiseProduct(g_b);
    mv = beta1 * mv + (1 - beta1) * g_v;
    sv = beta2 * sv + (1 - beta2) * g_v.cwiseProduct(g_v);
    W -= rate * (mW / c1).cwiseQuotient(((sW / c2).cwiseSqrt().array() + eps).matrix());
    b -= rate * (mb / c1).cwiseQuotient(((sb / c2).cwiseSqrt().array() + eps).matrix());
    v -= rate * (mv / c1).cwiseQuotient(((sv / c2).cwiseSqrt().array() + eps).matrix());
  }
  for (Eigen::Index k = 0; k < h; ++k) {
    for (Eigen::Index i = 0; i < n; ++i) w[static_cast<std::size_t>(k * genes + i)] = W(k, i);
    w[static_cast<std::size_t>(k * genes + n)] = b(k);
    w[static_cast<std::size_t>(k * genes + out_at)] = v(k);
  }
}

// One closed-loop episode of the networks, as the society runs it (bridge_driver.cpp and
// ihu_unit.cpp: at tick t every IHU hears o(t-1), a sensor IHU its quantised reading in its
// own slot; the actuators' levels become commands), recording what was read and heard and,
// for DAgger, the script's command at every state.
struct Episode {
  std::vector<std::vector<double>> raw, heard, labels;
  std::vector<double> z_m;  // the trunk's height after every tick
  ihu::physics::BaseState base;
  int paws = 0;
};

Episode closed_loop(const ihu::RobotDescription& robot, const std::shared_ptr<const ihu::physics::RobotModel>& model,
                    const ihu::physics::Placement& placement, const ihu::physics::WorldSettings& settings,
                    uint32_t ticks, std::vector<ihu::Network>& networks, const Expert& expert_policy) {
  const std::size_t n = robot.devices.size();
  ihu::physics::World world(model, placement, settings);
  for (auto& net : networks) net.reset();
  std::vector<double> previous(n, 0.0), input(n), raw;
  Episode e;
  for (uint32_t t = 0; t < ticks; ++t) {
    world.read_devices(raw);
    const std::vector<int> expert = expert_policy.commands(static_cast<int>(t), raw);
    std::vector<double> out(n);
    std::vector<int> commands(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const DeviceInfo& d = robot.devices[i];
      input = previous;
      input[i] = d.kind == DeviceKind::kSensor ? ihu::quantise_sensor(d, raw[i]) : previous[i];
      out[i] = ihu::quantise_output(d, networks[i].activate(input));
      if (d.kind == DeviceKind::kActuator) commands[i] = static_cast<int>(ihu::command_of_level(out[i]));
    }
    e.raw.push_back(raw);
    e.heard.push_back(out);
    e.labels.push_back(scripted_outputs(robot, raw, expert));
    world.command(commands);
    world.step();
    e.z_m.push_back(world.base().z_m);
    previous = out;
  }
  world.read_devices(raw);
  e.base = world.base();
  for (std::size_t i = 0; i < n; ++i) {
    if (robot.devices[i].type == ihu::schema::Device::CONTACT && raw[i] > 0.5) ++e.paws;
  }
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"Behaviour cloning of the IHU society to the scripted stand-up (docs/stand_up.md)"};
  ihu::add_version_flag(cli);
  std::filesystem::path experiment_file = "experiments/aibo_stand_up.pbtxt", out_file;
  int dagger = 10, epochs = 3000;
  uint64_t seed = 1;
  cli.add_option("--experiment", experiment_file, "a stand-up experiment: robot, network, episode, physics");
  cli.add_option("--out", out_file, "write the cloned society here as a champion");
  cli.add_option("--dagger", dagger, "DAgger rounds after the first fit")->check(CLI::Range(0, 1000));
  cli.add_option("--epochs", epochs, "Adam epochs per fit")->check(CLI::Range(1, 1000000));
  cli.add_option("--seed", seed, "the networks' initial weights")->check(ihu::kNonNegativeInteger);
  bool reflex = false;
  cli.add_flag("--reflex", reflex, "walk: clone the reflex crawl (no clock) instead of the clocked one");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& bad) {
    return ihu::command_line_exit(cli, bad);
  }
  try {
    const auto root = ihu::default_robots_root();
    ihu::schema::Experiment experiment = ihu::evolver::load_experiment(experiment_file, root);
    if (experiment.task().name() != "stand_up" && experiment.task().name() != "walk") {
      throw ihu::InputError(experiment_file.string(), "task.name", "clone_society clones the stand-up or the walk",
                            experiment.task().name());
    }
    const ihu::RobotDescription robot = ihu::load_robot(root, experiment.robot());
    const ihu::NetworkShape shape = ihu::evolver::network_shape(experiment, robot);
    const auto model = ihu::physics::build_robot_model(robot);
    ihu::EpisodeStart start = ihu::evolver::default_episode(experiment, robot);
    start.rules = (1u << ihu::tasks::task_rule_count(experiment.task().name())) - 1;  // every rule the task has
    const ihu::physics::Placement placement = ihu::physics::placement_for(robot, start);
    const ihu::physics::WorldSettings settings{start.control_period_s, start.substeps, start.physics};
    const std::size_t n = robot.devices.size();
    if (reflex && experiment.task().name() != "walk") {
      throw ihu::InputError(experiment_file.string(), "task.name", "--reflex clones a crawl: needs the walk",
                            experiment.task().name());
    }
    const Expert expert(robot, experiment, reflex);
    // the society's own verdict on a set of networks: the bridge, 31 IhuUnits and the farm
    ihu::InProcessBus bus;
    ihu::evolver::InProcessSociety society(bus, robot, ihu::parse_wiring(experiment.wiring(), "wiring"), 0);
    ihu::evolver::Farm farm(bus, ihu::evolver::FarmOptions{robot.name});
    farm.wait_for_societies(1);
    ihu::evolver::LoadedChampion champion;
    champion.robot = robot;
    champion.shape = shape;
    const std::vector<int> hidden(n, shape.hidden);
    const auto in_society = [&](const std::vector<std::vector<double>>& w) {
      champion.champion = ihu::evolver::make_champion(experiment, robot, shape, w, hidden, 0, 0);
      if (start.rules != 0) champion.champion.set_rules(start.rules);
      return farm.run({ihu::evolver::champion_request(champion, start)}).front();
    };
    const auto describe = [&](const ihu::EpisodeResult& r) {
      char text[200];
      std::snprintf(text, sizeof text, "fitness %.5f, trunk %.4f m, %g paws down, forward %.3f m in %u ticks%s",
                    r.fitness, r.measurement("final_height_m"), r.measurement("contacts_down"),
                    r.measurement("forward_m"), r.ticks,
                    r.measurement("broken_rule", 0) > 0
                        ? (", rule " + std::to_string(static_cast<int>(r.measurement("broken_rule"))) + " broken at tick " +
                           std::to_string(static_cast<int>(r.measurement("broken_tick"))))
                              .c_str()
                        : "");
      return std::string(text);
    };

    // the demonstration
    Samples samples;
    {
      ihu::physics::World world(model, placement, settings);
      std::vector<std::vector<double>> raw, heard;
      std::vector<double> r;
      for (uint32_t t = 0; t < start.ticks; ++t) {
        world.read_devices(r);
        const std::vector<int> c = expert.commands(static_cast<int>(t), r);
        raw.push_back(r);
        heard.push_back(scripted_outputs(robot, r, c));
        world.command(c);
        world.step();
      }
      std::printf("script: %s, %u ticks from %s (its world, no society): trunk %.4f m, forward %.3f m\n",
                  expert.what().c_str(), start.ticks, start.pose.c_str(), world.base().z_m, world.base().x_m);
      append(samples, robot, raw, heard, heard);
    }

    // the networks, from small random weights
    ihu::esp::Rng rng(seed);
    std::vector<std::vector<double>> weights(n, std::vector<double>(static_cast<std::size_t>(shape.weight_count())));
    for (auto& w : weights) {
      for (double& x : w) x = rng.uniform(-0.5, 0.5);
    }
    std::vector<ihu::Network> networks;
    Episode last;
    ihu::EpisodeResult verdict;
    for (int round = 0; round <= dagger; ++round) {
      networks.clear();
      int right = 0, total = 0, actuator_right = 0, actuator_total = 0;
      for (std::size_t i = 0; i < n; ++i) {
        fit(weights[i], shape, samples.inputs[i], samples.targets[i], epochs);
        networks.emplace_back(shape, weights[i]);
        const DeviceInfo& d = robot.devices[i];
        for (Eigen::Index t = 0; t < samples.inputs[i].rows(); ++t) {
          const Eigen::VectorXd row = samples.inputs[i].row(t).transpose();
          const double said = ihu::quantise_output(d, networks.back().activate(std::vector<double>(row.data(), row.data() + row.size())));
          const double want = samples.targets[i](t);
          const bool ok = d.kind == DeviceKind::kActuator ? ihu::actuator_command(said) == ihu::actuator_command(want)
                                                          : std::abs(said - want) <= 0.5 / ihu::sensor_steps(d) + 1e-12;
          right += ok ? 1 : 0;
          ++total;
          if (d.kind == DeviceKind::kActuator) {
            actuator_right += ok ? 1 : 0;
            ++actuator_total;
          }
        }
      }
      last = closed_loop(robot, model, placement, settings, start.ticks, networks, expert);
      // where the cloned society first commands what the demonstration would not, in the state
      // it is in: the tick, the actuator, what it said and what the demonstration says there
      std::string first_off = "none";
      for (std::size_t t = 0; t < last.heard.size() && first_off == "none"; ++t) {
        for (std::size_t i = 0; i < n; ++i) {
          if (robot.devices[i].kind != DeviceKind::kActuator) continue;
          const auto said = ihu::command_of_level(last.heard[t][i]), want = ihu::command_of_level(last.labels[t][i]);
          if (said == want) continue;
          const auto name = [](ihu::Command c) {
            return c == ihu::Command::kStepUp ? "up" : c == ihu::Command::kStepDown ? "down" : "hold";
          };
          first_off = "tick " + std::to_string(t) + ", " + robot.devices[i].name + " " + name(said) + " for " + name(want);
          break;
        }
      }
      int off = 0, actuator_ticks = 0;
      for (std::size_t t = 0; t < last.heard.size(); ++t) {
        for (std::size_t i = 0; i < n; ++i) {
          if (robot.devices[i].kind != DeviceKind::kActuator) continue;
          ++actuator_ticks;
          off += ihu::command_of_level(last.heard[t][i]) != ihu::command_of_level(last.labels[t][i]) ? 1 : 0;
        }
      }
      verdict = in_society(weights);
      std::printf("round %d: %ld samples per IHU; fit: %.1f %% of the actuators' commands, %.1f %% of the sensors' "
                  "levels; closed loop: %s; commands off the demonstration's: %d of %d, the first at %s\n",
                  round, static_cast<long>(samples.inputs[0].rows()), 100.0 * actuator_right / actuator_total,
                  100.0 * (right - actuator_right) / (total - actuator_total), describe(verdict).c_str(), off,
                  actuator_ticks, first_off.c_str());
      std::fflush(stdout);
      if (round < dagger) append(samples, robot, last.raw, last.heard, last.labels);
    }

    // how far from a search's start the fit lies: ESP draws weights from [-1, 1] here
    double largest = 0, squares = 0;
    std::size_t count = 0;
    for (const auto& w : weights) {
      for (double x : w) {
        largest = std::max(largest, std::abs(x));
        squares += x * x;
        ++count;
      }
    }
    std::printf("weights: %zu, root mean square %.3f, largest |w| %.3f\n", count, std::sqrt(squares / static_cast<double>(count)), largest);

    // the tool's loop ran what the society runs: the same trunk height at the society's last
    // tick, to the bit (the walk ends an episode at its first broken rule)
    if (verdict.ticks < 1 || verdict.ticks > last.z_m.size() ||
        verdict.measurement("final_height_m") != last.z_m[verdict.ticks - 1]) {
      std::cerr << "clone_society: the society's episode differs from the tool's loop" << std::endl;
      return 1;
    }
    const ihu::EpisodeResult& r = verdict;
    std::printf("in-process society: fitness %.17g; %s\n", r.fitness, describe(r).c_str());
    champion.champion.set_fitness(r.fitness);
    if (!out_file.empty()) {
      ihu::write_text_proto(out_file, champion.champion);
      std::printf("champion: %s\n", out_file.string().c_str());
    }
    return 0;
  } catch (const ihu::InputError& e) {
    std::cerr << "clone_society: " << e.what() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "clone_society: " << e.what() << std::endl;
    return 1;
  }
}
