// Behaviour cloning of the IHU society (issue 16, docs/stand_up.md "Can the society express
// it?"): fits the 31 IHU networks by supervised learning to a scripted stand-up or crawl, then
// runs the cloned society closed-loop. It separates a search failure from a limit of the
// architecture: if networks of the experiment's shape, each hearing only what it hears in the
// society, can be fitted to get the robot up, the stand-up is expressible and the optimiser's
// failure is the search's.
//   clone_society [--experiment experiments/aibo_stand_up.pbtxt] [--out FILE.pbtxt]
//                 [--dagger 10] [--epochs 3000] [--seed 1] [--reflex | --clock] [--balance]
//                 [--heard-relays] [--crawl C] [--harmonics N]
//   clone_society --experiment WALK --hand-built [--crawl C] [--harmonics N] [--epochs E]
//                 [--seed S] [--deadband 0.025] [--margin 0.003] [--no-own-command]
//                 [--search G [--search-sigma 0.003] [--search-population 20] [--search-csv F]]
//                 [--out FILE.pbtxt]
// --hand-built builds the walk's society instead of fitting it to commands (see GoalFit below:
// a clock, phase features and a tracker of the crawl's goal in every actuator IHU, a relay in
// every sensor IHU), and --search then runs CMA-ES over the built goals alone (search_goals);
// docs/walk.md "A hand-built society, then a search".
// The demonstration, by the experiment's task: for the stand-up, every servo stepping straight
// toward Sony's stand angles from the experiment's start (the scripted stand-up of
// tests/aibo_model_test.cpp, one command step per tick); for the walk, the rule-keeping crawl of
// docs/walk.md on the experiment's robot (bench/scripted_motion.hpp CrawlScript: the 12.5 mm/s
// crawl on raw paw switches, or the 26.8 mm/s one where the experiment debounces them over 2
// ticks, or on a robot with interpolated servos the 16.1 mm/s one that lifts every paw), judged
// under all four rules; or with --reflex the reflex crawl (scripted_motion.hpp ReflexCrawl),
// whose every command is a function of the sensors, so that DAgger's labels of the states a
// cloned society visits are the crawl's own; each for the experiment's episode.
// What each IHU hears at tick t is what it would hear in the society if every IHU had said at
// t-1 what the script makes it say: an actuator IHU the level of its scripted command (0, 0.5,
// 1), a sensor IHU its quantised reading; a sensor IHU hears its own reading in its own slot.
// Each network (the experiment's: 31 inputs, 8 logistic hidden units, one logistic output, no
// output bias; a recurrent one with its recurrent weights at 0, or with --clock an actuator's
// clock units fixed and the rest fitted around them, see Clock) is fitted to those pairs by Adam
// on the squared error (actuator targets 1/6, 1/2, 5/6: the middles of the thirds the IHU maps
// to down, hold, up; sensor targets their levels; --balance weights an actuator's commands by
// the inverse of their share, --heard-relays fits the actuators on what the fitted sensor IHUs
// say). A cloned society drifts from the states it was shown; --dagger N then runs it
// closed-loop N times, labels every state it visits with the script's command for that state
// (the script is a function of the servo targets and, for a clocked crawl, the time: DAgger,
// Ross, Gordon and Bagnell 2011) and refits on everything gathered.
// Prints, per round, the fit (the share of ticks each network's quantised output equals its
// target), the closed-loop outcome (fitness, height, paws), how many of the closed loop's
// commands differ from the script's and where the first does, and a diagnosis: the same loop
// with every sensor IHU relaying its sensor exactly. Writes the last round's networks as a
// champion whose fitness is the closed-loop one through the in-process society (the bridge, 31
// IhuUnits and the farm), which the tool checks against its own run of the loop: `evolver_node
// evaluate --champion FILE` replays it, in-process or over DDS.
#include <CLI/CLI.hpp>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bench/scripted_motion.hpp"
#include "evolver_node/champion.hpp"
#include "evolver_node/composer.hpp"
#include "evolver_node/esp/rng.hpp"
#include "evolver_node/experiment.hpp"
#include "evolver_node/farm.hpp"
#include "evolver_node/optimizer/cmaes.hpp"
#include "physics_node/physics_bridge.hpp"
#include "physics_node/robot_model.hpp"
#include "physics_node/world.hpp"
#include "society/command_line.hpp"
#include "society/inprocess_bus.hpp"
#include "society/input_error.hpp"
#include "society/network.hpp"
#include "society/quantisation.hpp"
#include "society/text_proto.hpp"
#include "tasks/task.hpp"
#include "tasks/walk.hpp"
#include "tasks/walk_rules.hpp"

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
  Expert(const ihu::RobotDescription& robot, const ihu::schema::Experiment& e, bool reflex,
         const std::optional<ihu::scripted::Crawl>& crawl = std::nullopt, int harmonics = 0)
      : robot_(robot) {
    if (e.task().name() == "walk" && reflex) {
      reflex_ = std::make_unique<ihu::scripted::ReflexCrawl>(robot, ihu::scripted::Reflex{});
      what_ = "the reflex crawl of docs/walk.md (no clock: every command from the sensors)";
      return;
    }
    if (e.task().name() == "walk") {
      // docs/walk.md's rule-keeping crawl for the experiment's paw switches
      ihu::scripted::Crawl c =
          e.task().contact_debounce_ticks() <= 1           ? ihu::scripted::raw_switch_crawl()
          : robot.spec.servo_model().interpolate_targets() ? ihu::scripted::interpolated_crawl()
                                                           : ihu::scripted::debounced_crawl();
      if (crawl) c = *crawl;
      c.paw_debounce_ticks = e.task().contact_debounce_ticks();
      cycle_s_ = c.cycle_s;
      grow_cycles_ = c.grow_cycles;
      crawl_ =
          std::make_unique<ihu::scripted::SmoothedGoals>(robot, c, e.control_period_s(), harmonics);
      char text[120];
      std::snprintf(text, sizeof text, "the crawl of docs/walk.md (cycle %.4f s%s)", c.cycle_s,
                    harmonics > 0
                        ? (", goals cut to " + std::to_string(harmonics) + " harmonic(s)").c_str()
                        : "");
      what_ = text;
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
  // the clocked crawl's goal angles at tick t (NaN where it leaves a device alone)
  void goals(int t, std::vector<double>& out) const { crawl_->goals(t, out); }
  const std::string& what() const { return what_; }
  double cycle_s() const { return cycle_s_; }
  double grow_cycles() const { return grow_cycles_; }

 private:
  const ihu::RobotDescription& robot_;
  std::vector<double> stand_;
  std::unique_ptr<ihu::scripted::SmoothedGoals> crawl_;
  std::unique_ptr<ihu::scripted::ReflexCrawl> reflex_;
  std::string what_;
  double cycle_s_ = 0, grow_cycles_ = 0;
};

// One training pair per IHU and tick: its inputs and its target.
struct Samples {
  std::vector<Eigen::MatrixXd> inputs;   // per IHU: ticks x devices
  std::vector<Eigen::VectorXd> targets;  // per IHU: ticks
  std::vector<int> ticks;                // each row's tick in its episode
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
  for (std::size_t t = 0; t < ticks; ++t) s.ticks.push_back(static_cast<int>(t));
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

// Each sample's weight in a fit: 1 for a sensor; for an actuator, --balance: its command's
// class (down, hold, up) weighted by the inverse of its share, so that the rare commands (a
// swing's start, a knee's last step) count as much as the many holds; the mean weight is 1.
Eigen::VectorXd sample_weights(const DeviceInfo& d, const Eigen::VectorXd& y, bool balance) {
  Eigen::VectorXd w = Eigen::VectorXd::Ones(y.size());
  if (!balance || d.kind != DeviceKind::kActuator || y.size() == 0) return w;
  std::array<double, 3> count{};
  const auto cls = [](double target) { return target < 0.25 ? 0 : target > 0.75 ? 2 : 1; };
  for (Eigen::Index r = 0; r < y.size(); ++r) count[static_cast<std::size_t>(cls(y(r)))] += 1;
  int present = 0;
  for (const double c : count) present += c > 0 ? 1 : 0;
  for (Eigen::Index r = 0; r < y.size(); ++r) {
    w(r) = static_cast<double>(y.size()) / (present * count[static_cast<std::size_t>(cls(y(r)))]);
  }
  return w;
}

// Fits one network (the society's layout, docs/network.md: per hidden unit its input weights,
// its bias, [its recurrent weights,] its output weight) to (x, y) by full-batch Adam on the mean
// squared error, from `w`. A recurrent network is fitted with its recurrent weights at 0: a
// feed-forward map is one of the networks of its shape.
void fit(std::vector<double>& w, const ihu::NetworkShape& shape, const Eigen::MatrixXd& x,
         const Eigen::VectorXd& y, const Eigen::VectorXd& weight, int epochs) {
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
    const Eigen::VectorXd d_out =
        (2.0 / static_cast<double>(m)) * (out - y).cwiseProduct(weight).cwiseProduct(
                                             out.cwiseProduct(Eigen::VectorXd::Ones(m) - out));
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

// --clock: the clock every actuator IHU carries in its own recurrent hidden units, so that a
// cloned society can run a crawl whose commands follow a clock (the scripted crawl is a function
// of time and the servo targets). All 31 networks are reset together at an episode's start, so
// the 12 clocks tick in step without hearing each other. Units 0 and 1: a logistic oscillator,
// h(t) = logistic(W h(t-1) + b) with W = gain x the rotation by theta and b putting its fixed
// point at (1/2, 1/2); with a gain above 4 the fixed point is unstable and the state circles a
// limit cycle, whose period is set to the crawl's cycle by theta. Unit 2: a timer, logistic(w h +
// b) with b just past the tangency of its low fixed point, so that it creeps up from 0 and
// jumps to 1 at the end of the crawl's growth from the stand: it tells the growing cycles from
// the full ones, which the oscillator alone repeats alike. No input reaches them; the other
// hidden units read them through their recurrent weights, and the output through its own.
struct Clock {
  static constexpr int kUnits = 3;
  double gain = 4.5, theta = 0.134, timer_w = 8, timer_b = 0;
  std::array<double, 2> osc_bias{};

  // the oscillator's period set to `period` ticks (theta by bisection; the period falls as theta
  // grows), the timer's crossing to `timer_ticks`
  Clock(double period, double timer_ticks) {
    double lo = 0.08, hi = 0.2;
    for (int k = 0; k < 40; ++k) {
      theta = 0.5 * (lo + hi);
      set_bias();
      (period_ticks() > period ? lo : hi) = theta;
    }
    set_timer(timer_ticks);
  }
  void set_bias() {
    const double c = std::cos(theta), s = std::sin(theta);
    osc_bias = {-0.5 * gain * (c - s), -0.5 * gain * (s + c)};
  }
  void set_timer(double timer_ticks) {
    // the timer's bias: the tangency by bisection, then the nudge past it that crosses 1/2 at
    // timer_ticks (the crossing comes sooner the further past)
    const auto f = [&](double h, double b) { return logistic(timer_w * h + b); };
    double lo = -10, hi = 0;
    for (int k = 0; k < 60; ++k) {
      const double b = 0.5 * (lo + hi);
      double least = 1;
      for (int x = 0; x <= 500; ++x) least = std::min(least, f(x / 1000.0, b) - x / 1000.0);
      (least > 0 ? hi : lo) = b;
    }
    double near = 0, far = 0.5;
    for (int k = 0; k < 60; ++k) {
      const double eps = 0.5 * (near + far);
      (crossing(hi + eps) > timer_ticks ? near : far) = eps;
    }
    timer_b = hi + far;
  }
  static double logistic(double z) { return 1.0 / (1.0 + std::exp(-z)); }
  int crossing(double b) const {
    double h = 0;
    for (int t = 0; t < 100000; ++t) {
      h = logistic(timer_w * h + b);
      if (h > 0.5) return t;
    }
    return 100000;
  }
  // the three units' states at ticks 0 .. ticks-1 (all 0 before tick 0)
  std::vector<std::array<double, 3>> states(int ticks) const {
    std::vector<std::array<double, 3>> out;
    std::array<double, 3> h{0, 0, 0};
    const double c = std::cos(theta), s = std::sin(theta);
    for (int t = 0; t < ticks; ++t) {
      const std::array<double, 3> p = h;
      h[0] = logistic(gain * (c * p[0] - s * p[1]) + osc_bias[0]);
      h[1] = logistic(gain * (s * p[0] + c * p[1]) + osc_bias[1]);
      h[2] = logistic(timer_w * p[2] + timer_b);
      out.push_back(h);
    }
    return out;
  }
  // the oscillator's period (ticks), from its upward crossings of 1/2 after the first 200 ticks
  double period_ticks() const {
    const auto h = states(5000);
    int first = -1, last = -1, count = 0;
    for (int t = 201; t < 5000; ++t) {
      if (h[static_cast<std::size_t>(t - 1)][0] < 0.5 && h[static_cast<std::size_t>(t)][0] >= 0.5) {
        if (first < 0) first = t;
        last = t;
        ++count;
      }
    }
    return count > 1 ? static_cast<double>(last - first) / (count - 1) : 0.0;
  }
  // writes the three units' genes into a network's weights (their input weights 0)
  void write(std::vector<double>& w, const ihu::NetworkShape& shape) const {
    const int n = shape.inputs, genes = shape.neuron_genes();
    const double c = std::cos(theta), s = std::sin(theta);
    const double rec[3][3] = {{gain * c, -gain * s, 0}, {gain * s, gain * c, 0}, {0, 0, timer_w}};
    const double bias[3] = {osc_bias[0], osc_bias[1], timer_b};
    for (int k = 0; k < kUnits; ++k) {
      double* g = w.data() + k * genes;
      for (int r = 0; r < genes - 1; ++r) g[r] = 0;
      g[n] = bias[k];
      for (int j = 0; j < kUnits; ++j) g[n + 1 + j] = rec[k][j];
    }
  }
};

// Fits an actuator's network around its clock: the hidden units after the clock's read the
// inputs and (through their recurrent weights) the clock's state at t-1; the output reads every
// hidden unit, the clock's at t too. Full-batch Adam on the squared error, as fit().
void fit_clocked(std::vector<double>& w, const ihu::NetworkShape& shape, const Clock& clock,
                 const std::vector<std::array<double, 3>>& clock_states, const Eigen::MatrixXd& x,
                 const Eigen::VectorXd& y, const Eigen::VectorXd& weight,
                 const std::vector<int>& ticks, int epochs) {
  const Eigen::Index n = x.cols(), m = x.rows(), K = Clock::kUnits, h = shape.hidden - K;
  const Eigen::Index genes = shape.neuron_genes(), out_at = genes - 1;
  clock.write(w, shape);
  Eigen::MatrixXd before(m, K), now(m, K);  // the clock's state at t-1 and at t, per row
  for (Eigen::Index r = 0; r < m; ++r) {
    const int t = ticks[static_cast<std::size_t>(r)];
    for (Eigen::Index k = 0; k < K; ++k) {
      before(r, k) =
          t == 0 ? 0.0 : clock_states[static_cast<std::size_t>(t - 1)][static_cast<std::size_t>(k)];
      now(r, k) = clock_states[static_cast<std::size_t>(t)][static_cast<std::size_t>(k)];
    }
  }
  Eigen::MatrixXd W(h, n), U(h, K);
  Eigen::VectorXd b(h), v(h), vc(K);
  for (Eigen::Index k = 0; k < h; ++k) {
    const double* g = w.data() + (k + K) * genes;
    for (Eigen::Index i = 0; i < n; ++i) W(k, i) = g[i];
    b(k) = g[n];
    for (Eigen::Index j = 0; j < K; ++j) U(k, j) = g[n + 1 + j];
    v(k) = g[out_at];
  }
  for (Eigen::Index k = 0; k < K; ++k) vc(k) = w[static_cast<std::size_t>(k * genes + out_at)];
  const double rate = 0.01, beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  struct Moments {
    Eigen::MatrixXd m, s;
  };
  const auto adam = [&](Eigen::MatrixXd& p, Moments& mo, const Eigen::MatrixXd& g, int epoch) {
    if (mo.m.size() == 0) mo.m = mo.s = Eigen::MatrixXd::Zero(p.rows(), p.cols());
    mo.m = beta1 * mo.m + (1 - beta1) * g;
    mo.s = beta2 * mo.s + (1 - beta2) * g.cwiseProduct(g);
    const double c1 = 1 - std::pow(beta1, epoch), c2 = 1 - std::pow(beta2, epoch);
    p -= rate * (mo.m / c1).cwiseQuotient(((mo.s / c2).cwiseSqrt().array() + eps).matrix());
  };
  Moments mW, mU, mb, mv, mvc;
  Eigen::MatrixXd bm = b, vm = v, vcm = vc;
  const auto logistic = [](double z) { return 1.0 / (1.0 + std::exp(-z)); };
  for (int epoch = 1; epoch <= epochs; ++epoch) {
    const Eigen::MatrixXd a =
        ((x * W.transpose() + before * U.transpose()).rowwise() + bm.col(0).transpose())
            .unaryExpr(logistic);
    const Eigen::VectorXd out = (a * vm.col(0) + now * vcm.col(0)).unaryExpr(logistic);
    const Eigen::VectorXd d_out =
        (2.0 / static_cast<double>(m)) * (out - y).cwiseProduct(weight).cwiseProduct(
                                             out.cwiseProduct(Eigen::VectorXd::Ones(m) - out));
    const Eigen::MatrixXd d_a = (d_out * vm.col(0).transpose())
                                    .cwiseProduct(a.cwiseProduct(Eigen::MatrixXd::Ones(m, h) - a));
    adam(W, mW, d_a.transpose() * x, epoch);
    adam(U, mU, d_a.transpose() * before, epoch);
    adam(bm, mb, d_a.colwise().sum().transpose(), epoch);
    adam(vm, mv, a.transpose() * d_out, epoch);
    adam(vcm, mvc, now.transpose() * d_out, epoch);
  }
  for (Eigen::Index k = 0; k < h; ++k) {
    double* g = w.data() + (k + K) * genes;
    for (Eigen::Index i = 0; i < n; ++i) g[i] = W(k, i);
    g[n] = bm(k, 0);
    for (Eigen::Index j = 0; j < shape.hidden; ++j) g[n + 1 + j] = j < K ? U(k, j) : 0.0;
    g[out_at] = vm(k, 0);
  }
  for (Eigen::Index k = 0; k < K; ++k) w[static_cast<std::size_t>(k * genes + out_at)] = vcm(k, 0);
}

// --hand-built: a society built, not fitted to commands, to show whether the architecture can
// express a clocked crawl at all. Every actuator IHU's eight recurrent hidden units:
// - units 0-2, the clock (Clock above);
// - unit 3, "on": logistic(30), 1 from tick 0 on; read through the recurrent weights it is 0 at
//   tick 0 (the reset state) and 1 after, and the output reads it as its bias;
// - units 4-6, phase features f_k(t) = logistic(B_k . clock(t-1) + b_k);
// - unit 7, the tracker: u = logistic(K (g - h)), where g, the goal angle, is alpha . [clock,
//   on, features](t-1) + c, and h is what the IHU hears of its joint: the angle its sensor IHU
//   said at t-1 plus its own last command's step (its own slot: level 0, 1/2, 1 for down, hold,
//   up); the output logistic(2A u - A on) steps up beyond g - h > deadband, down below
//   -deadband, and holds between (K sets that deadband, the thresholds being exact).
// alpha, c, B and b are fitted (fit_goal) to the intervals that give a demonstration's commands
// on what the IHU heard in it. Every sensor IHU relays its own reading (relay_sensor).
struct GoalFit {
  std::array<std::array<double, 3>, 3> B{};
  std::array<double, 3> b{};
  std::array<double, 7> alpha{};  // clock 0-2, on, features 0-2
  double c = 0;
};

// What the goal reads at tick t: the clock, "on" and the features at t-1 (the features read the
// clock at t-2); all 0 at tick 0, a network's reset state.
std::array<double, 7> goal_inputs(const GoalFit& g, const std::vector<std::array<double, 3>>& clock,
                                  int t) {
  std::array<double, 7> p{};
  if (t < 1) return p;
  for (std::size_t k = 0; k < 3; ++k) p[k] = clock[static_cast<std::size_t>(t - 1)][k];
  p[3] = 1;
  for (std::size_t k = 0; k < 3; ++k) {
    double z = g.b[k];
    for (std::size_t j = 0; j < 3 && t >= 2; ++j)
      z += g.B[k][j] * clock[static_cast<std::size_t>(t - 2)][j];
    p[4 + k] = 1.0 / (1.0 + std::exp(-z));
  }
  return p;
}

double fitted_goal(const GoalFit& g, const std::vector<std::array<double, 3>>& clock, int t) {
  const std::array<double, 7> p = goal_inputs(g, clock, t);
  double y = g.c;
  for (std::size_t k = 0; k < 7; ++k) y += g.alpha[k] * p[k];
  return y;
}

// Fits the goal to intervals: at tick t it must lie in [lo[t], hi[t]] (normalised; +-inf for a
// one-sided bound), by full-batch Adam on the squared excess beyond each bound drawn in by
// `margin`, from `restarts` random starts; the fit with the fewest ticks outside their interval.
GoalFit fit_goal(const std::vector<std::array<double, 3>>& clock, const std::vector<double>& lo,
                 const std::vector<double>& hi, double margin, ihu::esp::Rng& rng, int epochs,
                 int restarts, int& outside) {
  constexpr std::size_t kParams = 20;  // alpha 7, c, b 3, B 9
  GoalFit best;
  outside = static_cast<int>(lo.size()) + 1;
  const int m = static_cast<int>(lo.size());
  const auto mid = [&](int t) {
    const double l = lo[static_cast<std::size_t>(t)], h = hi[static_cast<std::size_t>(t)];
    return std::isfinite(l) && std::isfinite(h) ? 0.5 * (l + h) : std::isfinite(l) ? l : h;
  };
  double level = 0;
  for (int t = 1; t < m; ++t) level += mid(t) / (m - 1);
  for (int r = 0; r < restarts; ++r) {
    GoalFit g;
    for (auto& row : g.B) {
      for (double& x : row) x = rng.uniform(-6, 6);
    }
    for (double& x : g.b) x = rng.uniform(-3, 3);
    g.c = mid(0);
    g.alpha[3] = level - g.c;
    std::array<double*, kParams> param{};
    for (std::size_t k = 0; k < 7; ++k) param[k] = &g.alpha[k];
    param[7] = &g.c;
    for (std::size_t k = 0; k < 3; ++k) param[8 + k] = &g.b[k];
    for (std::size_t k = 0; k < 3; ++k) {
      for (std::size_t j = 0; j < 3; ++j) param[11 + 3 * k + j] = &g.B[k][j];
    }
    std::array<double, kParams> m1{}, m2{};
    const double rate = 0.003, beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
    for (int epoch = 1; epoch <= epochs; ++epoch) {
      std::array<double, kParams> grad{};
      for (int t = 0; t < m; ++t) {
        const std::array<double, 7> p = goal_inputs(g, clock, t);
        double y = g.c;
        for (std::size_t k = 0; k < 7; ++k) y += g.alpha[k] * p[k];
        const double low = lo[static_cast<std::size_t>(t)] + margin,
                     high = hi[static_cast<std::size_t>(t)] - margin;
        double e = y < low ? y - low : y > high ? y - high : 0.0;
        if (e == 0.0) continue;
        e *= 2.0 / m;
        for (std::size_t k = 0; k < 7; ++k) grad[k] += e * p[k];
        grad[7] += e;
        if (t < 1) continue;
        for (std::size_t k = 0; k < 3; ++k) {
          const double f = p[4 + k], d = e * g.alpha[4 + k] * f * (1 - f);
          grad[8 + k] += d;
          for (std::size_t j = 0; j < 3 && t >= 2; ++j)
            grad[11 + 3 * k + j] += d * clock[static_cast<std::size_t>(t - 2)][j];
        }
      }
      const double c1 = 1 - std::pow(beta1, epoch), c2 = 1 - std::pow(beta2, epoch);
      for (std::size_t q = 0; q < kParams; ++q) {
        m1[q] = beta1 * m1[q] + (1 - beta1) * grad[q];
        m2[q] = beta2 * m2[q] + (1 - beta2) * grad[q] * grad[q];
        *param[q] -= rate * (m1[q] / c1) / (std::sqrt(m2[q] / c2) + eps);
      }
    }
    int out = 0;
    for (int t = 0; t < m; ++t) {
      const double y = fitted_goal(g, clock, t);
      out += y < lo[static_cast<std::size_t>(t)] || y > hi[static_cast<std::size_t>(t)] ? 1 : 0;
    }
    if (out < outside) {
      outside = out;
      best = g;
    }
  }
  return best;
}

struct Tracker {
  double deadband_rad = 0.025, output_gain = 4;
  // the angle heard is a tick old, from before the IHU's last command: add that command's step
  // (the IHU hears its own last output in its own slot) so that it tracks its servo's target
  bool own_command = true;
  double step_rad = 0.05;
  // the tracker's slope (per rad) that puts the output's thresholds at +-deadband: the output
  // steps up when 2A u - A > ln 2, i.e. u > 1/2 + ln(2) / (2A)
  double gain_per_rad() const {
    const double u = 0.5 + std::log(2.0) / (2 * output_gain);
    return std::log(u / (1 - u)) / deadband_rad;
  }
};

// An actuator IHU's weights (its own input `self`): the clock, "on", the features and the
// tracker of `g`, reading the angle its joint's sensor IHU (input `sensor`) says; `range` is that
// sensor's (max - min), over which the IHUs' values are normalised.
std::vector<double> hand_built_actuator(const ihu::NetworkShape& shape, const Clock& clock,
                                        const GoalFit& g, int self, int sensor, double range,
                                        const Tracker& tr) {
  std::vector<double> w(static_cast<std::size_t>(shape.weight_count()), 0.0);
  clock.write(w, shape);
  const int n = shape.inputs, genes = shape.neuron_genes(), out_at = genes - 1;
  const auto unit = [&](int k) { return w.data() + static_cast<std::ptrdiff_t>(k) * genes; };
  unit(3)[n] = 30;  // on
  unit(3)[out_at] = -tr.output_gain;
  for (std::size_t k = 0; k < 3; ++k) {
    double* u = unit(4 + static_cast<int>(k));
    u[n] = g.b[k];
    for (std::size_t j = 0; j < 3; ++j) u[n + 1 + static_cast<int>(j)] = g.B[k][j];
  }
  // K (g - h) in normalised units: g = alpha . h(t-1) + c, h = angle + step (2 own - 1) / range
  const double K = tr.gain_per_rad() * range, step = tr.step_rad / range;
  double* u = unit(7);
  u[sensor] = -K;
  u[n] = K * g.c;
  for (int j = 0; j < 7; ++j) u[n + 1 + j] = K * g.alpha[static_cast<std::size_t>(j)];
  if (tr.own_command) {
    u[self] = -K * 2 * step;
    u[n] += K * step;
  }
  u[out_at] = 2 * tr.output_gain;
  return w;
}

// A sensor IHU's weights relaying its own reading (input `self`), and how many of its levels
// come out exact and the worst error in levels.
struct Relay {
  std::vector<double> weights;
  int exact = 0, levels = 0, worst = 0;
  int run_from = 0, run_to = -1;  // the longest run of levels all exact
};
Relay relay_sensor(const ihu::NetworkShape& shape, const DeviceInfo& d, int self) {
  const int steps = ihu::sensor_steps(d), h = shape.hidden, n = shape.inputs,
            genes = shape.neuron_genes();
  const auto logistic = [](double z) { return 1.0 / (1.0 + std::exp(-z)); };
  Eigen::VectorXd s(steps + 1);
  for (int l = 0; l <= steps; ++l) s(l) = static_cast<double>(l) / steps;
  Relay best;
  // the units' slope and the span of their centres, tried on a grid; for each, the output
  // weights by least squares on logit(s), then Gauss-Newton on the output's own error
  for (const double slope : {2.0, 3.0, 4.0, 6.0, 8.0}) {
    for (const double lo : {-1.0, -0.5, -0.2}) {
      for (const double hi : {1.2, 1.5, 2.0}) {
        const auto centre = [&](int k) { return lo + (hi - lo) * k / (h - 1); };
        Eigen::MatrixXd H(steps + 1, h);
        Eigen::VectorXd z(steps + 1);
        for (int l = 0; l <= steps; ++l) {
          for (int k = 0; k < h; ++k) H(l, k) = logistic(slope * (s(l) - centre(k)));
          const double clipped = std::clamp(s(l), 0.3 / steps, 1 - 0.3 / steps);
          z(l) = std::log(clipped / (1 - clipped));
        }
        Eigen::VectorXd v = H.colPivHouseholderQr().solve(z);
        for (int it = 0; it < 30; ++it) {
          const Eigen::VectorXd o = (H * v).unaryExpr(logistic);
          const Eigen::VectorXd slope_o = o.cwiseProduct(Eigen::VectorXd::Ones(steps + 1) - o);
          const Eigen::MatrixXd J = slope_o.asDiagonal() * H;
          // a little ridge keeps the weights of nearly collinear units from growing huge
          const Eigen::MatrixXd normal = J.transpose() * J + 1e-9 * Eigen::MatrixXd::Identity(h, h);
          const Eigen::VectorXd step = normal.ldlt().solve(J.transpose() * (s - o) - 1e-9 * v);
          if (!step.allFinite()) break;
          v += step;
        }
        Relay r;
        r.weights.assign(static_cast<std::size_t>(shape.weight_count()), 0.0);
        for (int k = 0; k < h; ++k) {
          double* u = r.weights.data() + static_cast<std::ptrdiff_t>(k) * genes;
          u[self] = slope;
          u[n] = -slope * centre(k);
          u[genes - 1] = v(k);
        }
        ihu::Network net(shape, r.weights);
        std::vector<double> input(static_cast<std::size_t>(n), 0.0);
        int run = 0;
        for (int l = 0; l <= steps; ++l) {
          net.reset();
          input[static_cast<std::size_t>(self)] = s(l);
          const double said = ihu::quantise_sensor_output(d, net.activate(input));
          const int off = static_cast<int>(std::lround(std::abs(said * steps - l)));
          r.exact += off == 0 ? 1 : 0;
          r.worst = std::max(r.worst, off);
          ++r.levels;
          run = off == 0 ? run + 1 : 0;
          if (run > r.run_to - r.run_from + 1) {
            r.run_from = l - run + 1;
            r.run_to = l;
          }
        }
        const int best_run = best.run_to - best.run_from, this_run = r.run_to - r.run_from;
        if (this_run > best_run || (this_run == best_run && r.exact > best.exact)) best = r;
      }
    }
  }
  return best;
}

// --search: CMA-ES (separable, evolver_node/optimizer/cmaes.hpp) over the hand-built
// society's free parameters only, every tracking actuator's goal (alpha, c, b, B: 20 numbers),
// from the construction's; the clocks, the "on" units, the trackers' gains and the relays stay as
// built, so that no trial detunes a clock or a relay. Each trial is one episode of the
// in-process society; its score, to maximise, asks for the bar in order: the share of
// the 20 s every rule was kept, then (all kept) the least-stepping paw's steps up to 5 (on the
// rules' debounced switches) plus the distance forward over 0.3 m (15 mm/s), counted beyond
// 0.3 m only once every paw steps 5 times.
struct GoalSearch {
  int generations = 0, population = 20;
  double sigma = 0.003;
  uint64_t seed = 1;
  uint32_t ticks = 625;  // the episode's
  std::filesystem::path csv;
};

double search_score(const ihu::EpisodeResult& r, uint32_t ticks) {
  const bool kept = r.measurement("broken_rule", 0) <= 0;
  double score = std::min(1.0, static_cast<double>(r.ticks) / ticks);
  if (!kept) return score;
  double least = INFINITY;
  for (const char* paw : {"steps_lf_paw", "steps_rf_paw", "steps_lh_paw", "steps_rh_paw"}) {
    least = std::min(least, r.measurement(paw, 0));
  }
  // the distance counts beyond the bar only once every paw steps 5 times
  const double forward = std::max(0.0, r.measurement("forward_m"));
  return score + std::min(least, 5.0) / 5.0 + (least >= 5 ? forward : std::min(forward, 0.3)) / 0.3;
}

std::array<double*, 20> goal_parameters(GoalFit& g) {
  std::array<double*, 20> p{};
  for (std::size_t k = 0; k < 7; ++k) p[k] = &g.alpha[k];
  p[7] = &g.c;
  for (std::size_t k = 0; k < 3; ++k) p[8 + k] = &g.b[k];
  for (std::size_t k = 0; k < 3; ++k) {
    for (std::size_t j = 0; j < 3; ++j) p[11 + 3 * k + j] = &g.B[k][j];
  }
  return p;
}

// Searches `fits` (the tracking actuators'), rebuilding an actuator's weights with `build`;
// leaves the best society's weights in `weights` and the generation that found it in
// `found_in`, and returns its episode.
ihu::EpisodeResult search_goals(
    int& found_in, const GoalSearch& search, std::vector<std::optional<GoalFit>>& fits,
    std::vector<std::vector<double>>& weights,
    const std::function<ihu::EpisodeResult(const std::vector<std::vector<double>>&)>& episode,
    const std::function<std::vector<double>(std::size_t, const GoalFit&)>& build) {
  std::vector<double> mean;
  for (auto& f : fits) {
    if (!f) continue;
    for (double* x : goal_parameters(*f)) mean.push_back(*x);
  }
  ihu::optimizer::CmaesParams params;
  params.covariance = ihu::optimizer::CmaesParams::Covariance::kSeparable;
  params.population = search.population;
  params.initial_sigma = search.sigma;
  params.initial_mean = mean;
  ihu::optimizer::Cmaes cmaes(params, ihu::optimizer::Genome::flat(static_cast<int>(mean.size())),
                              search.seed);
  std::printf("search: %s, seed %llu\n", cmaes.describe().c_str(),
              static_cast<unsigned long long>(search.seed));
  const auto society_of = [&](std::span<const double> x) {
    std::vector<std::vector<double>> w = weights;
    std::size_t at = 0;
    for (std::size_t i = 0; i < fits.size(); ++i) {
      if (!fits[i]) continue;
      GoalFit g = *fits[i];
      for (double* p : goal_parameters(g)) *p = x[at++];
      w[i] = build(i, g);
    }
    return w;
  };
  std::FILE* csv = search.csv.empty() ? nullptr : std::fopen(search.csv.c_str(), "w");
  if (csv != nullptr)
    std::fprintf(csv,
                 "generation,best_score,mean_score,kept,best_ever_score,best_ever_forward_m,best_"
                 "ever_fitness\n");
  double best_score = -1;
  ihu::EpisodeResult best;
  std::vector<std::vector<double>> best_weights = weights;
  const uint32_t ticks = search.ticks;
  for (int gen = 1; gen <= search.generations; ++gen) {
    std::vector<double> scores;
    int kept = 0;
    for (int t = 0; t < cmaes.trial_count(); ++t) {
      const auto w = society_of(cmaes.trial(t));
      const ihu::EpisodeResult r = episode(w);
      const double score = search_score(r, ticks);
      kept += r.measurement("broken_rule", 0) <= 0 ? 1 : 0;
      scores.push_back(score);
      if (score > best_score) {
        best_score = score;
        best = r;
        best_weights = w;
        found_in = gen;
      }
    }
    cmaes.tell(scores);
    double mean_score = 0;
    for (const double v : scores) mean_score += v / static_cast<double>(scores.size());
    std::printf(
        "search gen %3d: best %.4f mean %.4f, %d of %zu keep every rule; best ever %.4f (%.3f m, "
        "steps lf %g rf %g lh %g rh %g)\n",
        gen, *std::max_element(scores.begin(), scores.end()), mean_score, kept, scores.size(),
        best_score, best.measurement("forward_m"), best.measurement("steps_lf_paw"),
        best.measurement("steps_rf_paw"), best.measurement("steps_lh_paw"),
        best.measurement("steps_rh_paw"));
    std::fflush(stdout);
    if (csv != nullptr) {
      std::fprintf(csv, "%d,%.6f,%.6f,%d,%.6f,%.6f,%.17g\n", gen,
                   *std::max_element(scores.begin(), scores.end()), mean_score, kept, best_score,
                   best.measurement("forward_m"), best.fitness);
      std::fflush(csv);
    }
  }
  if (csv != nullptr) std::fclose(csv);
  weights = best_weights;
  return best;
}

// One closed-loop episode of the networks, as the society runs it (bridge_driver.cpp and
// ihu_unit.cpp: at tick t every IHU hears o(t-1), a sensor IHU its quantised reading in its
// own slot; the actuators' levels become commands), recording what was read and heard and,
// for DAgger, the script's command at every state. With perfect_relays (a diagnosis, not the
// society) every sensor IHU's output is replaced by its sensor's exact level.
struct Episode {
  std::vector<std::vector<double>> raw, heard, labels;
  std::vector<double> z_m;  // the trunk's height after every tick
  ihu::physics::BaseState base;
  int paws = 0;
};

Episode closed_loop(const ihu::RobotDescription& robot,
                    const std::shared_ptr<const ihu::physics::RobotModel>& model,
                    const ihu::physics::Placement& placement,
                    const ihu::physics::WorldSettings& settings, uint32_t ticks,
                    std::vector<ihu::Network>& networks, const Expert& expert_policy,
                    bool perfect_relays = false) {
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
      // the diagnosis's loop: every sensor IHU says its sensor's level exactly
      if (perfect_relays && d.kind == DeviceKind::kSensor) out[i] = ihu::quantise_sensor(d, raw[i]);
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

// What --hand-built needs of main's set-up.
struct HandBuiltRun {
  const ihu::schema::Experiment& experiment;
  const ihu::RobotDescription& robot;
  const ihu::NetworkShape& shape;
  const std::shared_ptr<const ihu::physics::RobotModel>& model;
  const ihu::physics::Placement& placement;
  const ihu::physics::WorldSettings& settings;
  const ihu::EpisodeStart& start;
  const Expert& expert;
  const Clock& clock;
  const std::vector<std::array<double, 3>>& clock_states;
  double period_ticks;
  // the society's verdict on a set of networks (it leaves them in `champion`), and its words
  std::function<ihu::EpisodeResult(const std::vector<std::vector<double>>&)> in_society;
  std::function<std::string(const ihu::EpisodeResult&)> describe;
  ihu::evolver::LoadedChampion& champion;
  const std::filesystem::path& out_file;
  Tracker tracker;
  double margin_rad;
  int epochs;
  uint64_t seed;
  GoalSearch search;
};

// --hand-built: builds the society (relays, the tracked demonstration, each actuator's goal
// fitted to its intervals), runs it, then --search's CMA-ES over its goals; writes the champion.
int run_hand_built(const HandBuiltRun& run) {
  const auto& [experiment, robot, shape, model, placement, settings, start, expert, clock, clock_states,
               period_ticks, in_society, describe, champion, out_file, tracker, margin_rad, epochs, seed,
               search] = run;
  const std::size_t n = robot.devices.size();
  const int ticks = static_cast<int>(start.ticks);
  ihu::esp::Rng rng(seed);
  std::vector<std::vector<double>> weights(n);
  // each actuator's joint-angle sensor IHU
  const std::vector<int> sensor_of = ihu::scripted::joint_angle_sensors(robot);
  for (std::size_t i = 0; i < n; ++i) {
    const DeviceInfo& d = robot.devices[i];
    if (d.kind != DeviceKind::kSensor) continue;
    const Relay r = relay_sensor(shape, d, static_cast<int>(i));
    weights[i] = r.weights;
    const double unit = (d.max - d.min) / ihu::sensor_steps(d);
    std::printf(
        "relay %-14s %d of %d levels exact, all from %.3f to %.3f; worst %d level(s) off\n",
        d.name.c_str(), r.exact, r.levels, d.min + unit * r.run_from, d.min + unit * r.run_to,
        r.worst);
  }
  // the demonstration: the crawl's goals tracked as the society's IHUs would track them, on
  // what they hear: at tick t the angle its sensor IHU said at t-1 (relaying its reading of
  // t-1) and its own command of t-1 (at tick 0 both are 0: the angle at its range's bottom,
  // the command a step down; it holds)
  std::vector<std::vector<double>> heard(static_cast<std::size_t>(ticks),
                                         std::vector<double>(n, NAN));
  std::vector<std::vector<int>> said(static_cast<std::size_t>(ticks), std::vector<int>(n, 0));
  std::vector<double> previous;
  std::vector<int> last(n, -1);
  const ihu::scripted::Policy demonstration = [&](int t, const std::vector<double>& raw,
                                                  std::vector<int>& c) {
    std::vector<double> goal;
    expert.goals(t, goal);
    for (std::size_t i = 0; i < n; ++i) {
      if (sensor_of[i] < 0 || std::isnan(goal[i])) continue;
      const DeviceInfo& s = robot.devices[static_cast<std::size_t>(sensor_of[i])];
      const double level =
          t == 0 ? 0.0
                 : ihu::quantise_sensor(s, previous[static_cast<std::size_t>(sensor_of[i])]);
      const double h = s.min + (s.max - s.min) * level +
                       (tracker.own_command ? tracker.step_rad * last[i] : 0.0);
      // at tick 0, with nothing heard yet, it holds (the goal's "on" unit makes it so)
      c[i] = t == 0 ? 0 : ihu::scripted::tracked_command(goal[i], h, tracker.deadband_rad);
      if (t < ticks) {
        heard[static_cast<std::size_t>(t)][i] = h;
        said[static_cast<std::size_t>(t)][i] = c[i];
      }
    }
    previous = raw;
    last = c;
  };
  const auto demo = ihu::scripted::run_policy(robot, model, demonstration,
                                              experiment.task().contact_debounce_ticks(),
                                              ticks * experiment.control_period_s(), settings);
  std::printf(
      "the demonstration (%s, its goals tracked on what the IHUs hear): %.3f m in %.2f s, "
      "lifts lf %zu "
      "rf %zu lh %zu rh %zu, %s\n",
      expert.what().c_str(), demo.forward_m, demo.seconds, demo.paw_lifts[0], demo.paw_lifts[1],
      demo.paw_lifts[2], demo.paw_lifts[3],
      demo.broken ? demo.broken->reason.c_str() : "every rule kept");
  const int shown = static_cast<int>(std::lround(demo.seconds / experiment.control_period_s()));
  // each actuator's goal, fitted to the intervals that give the demonstration's commands on
  // what it heard: above h + deadband for a step up, below h - deadband for a step down,
  // within the deadband of h for a hold
  int outside_total = 0;
  std::vector<std::optional<GoalFit>> fits(n);  // each tracking actuator's goal
  for (std::size_t i = 0; i < n; ++i) {
    const DeviceInfo& d = robot.devices[i];
    if (d.kind != DeviceKind::kActuator) continue;
    if (sensor_of[i] < 0 || std::isnan(heard[0][i])) {
      weights[i].assign(static_cast<std::size_t>(shape.weight_count()), 0.0);  // holds
      continue;
    }
    const DeviceInfo& s = robot.devices[static_cast<std::size_t>(sensor_of[i])];
    const double range = s.max - s.min, band = tracker.deadband_rad;
    std::vector<double> lo(static_cast<std::size_t>(shown)),
        hi(static_cast<std::size_t>(shown));
    for (int t = 0; t < shown; ++t) {
      const double h = heard[static_cast<std::size_t>(t)][i];
      const int c = said[static_cast<std::size_t>(t)][i];
      lo[static_cast<std::size_t>(t)] =
          c < 0 ? -INFINITY : ((c > 0 ? h + band : h - band) - s.min) / range;
      hi[static_cast<std::size_t>(t)] =
          c > 0 ? INFINITY : ((c < 0 ? h - band : h + band) - s.min) / range;
    }
    int outside = 0;
    const GoalFit g =
        fit_goal(clock_states, lo, hi, margin_rad / range, rng, epochs, 8, outside);
    outside_total += outside;
    int early = 0;  // of them, in the crawl's growth from the stand
    const int growth = static_cast<int>(std::ceil(expert.grow_cycles() * period_ticks));
    for (int t = 0; t < std::min(growth, shown); ++t) {
      const double y = fitted_goal(g, clock_states, t);
      early +=
          y < lo[static_cast<std::size_t>(t)] || y > hi[static_cast<std::size_t>(t)] ? 1 : 0;
    }
    std::printf("goal  %-14s %d of %d ticks outside their interval (%d in the first %d)\n",
                d.name.c_str(), outside, shown, early, growth);
    weights[i] =
        hand_built_actuator(shape, clock, g, static_cast<int>(i), sensor_of[i], range, tracker);
    fits[i] = g;
  }
  std::vector<ihu::Network> networks;
  for (std::size_t i = 0; i < n; ++i) networks.emplace_back(shape, weights[i]);
  const Episode e =
      closed_loop(robot, model, placement, settings, start.ticks, networks, expert);
  const Episode ideal =
      closed_loop(robot, model, placement, settings, start.ticks, networks, expert, true);
  const ihu::EpisodeResult r = in_society(weights);
  if (r.ticks < 1 || r.ticks > e.z_m.size() ||
      r.measurement("final_height_m") != e.z_m[r.ticks - 1]) {
    std::cerr << "clone_society: the society's episode differs from the tool's loop"
              << std::endl;
    return 1;
  }
  double largest = 0;
  for (const auto& w : weights) {
    for (const double x : w) largest = std::max(largest, std::abs(x));
  }
  std::printf("with exact relays (diagnosis): forward %.3f m after %u ticks\n", ideal.base.x_m,
              start.ticks);
  std::printf(
      "hand-built society (%d goal ticks outside their intervals, largest |w| %.1f): fitness "
      "%.17g; %s\n",
      outside_total, largest, r.fitness, describe(r).c_str());
  if (search.generations > 0) {
    int found_in = 0;
    const ihu::EpisodeResult best = search_goals(
        found_in, search, fits, weights,
        [&](const std::vector<std::vector<double>>& w) { return in_society(w); },
        [&](std::size_t i, const GoalFit& g) {
          const DeviceInfo& s = robot.devices[static_cast<std::size_t>(sensor_of[i])];
          return hand_built_actuator(shape, clock, g, static_cast<int>(i), sensor_of[i],
                                     s.max - s.min, tracker);
        });
    in_society(weights);  // the champion below: the search's best
    std::printf("searched society: fitness %.17g; %s\n", best.fitness, describe(best).c_str());
    champion.champion.set_fitness(best.fitness);
    champion.champion.set_generation(found_in);
  } else {
    champion.champion.set_fitness(r.fitness);
  }
  if (!out_file.empty()) {
    ihu::write_text_proto(out_file, champion.champion);
    std::printf("champion: %s\n", out_file.string().c_str());
  }
  return 0;
}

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
  bool reflex = false, with_clock = false, balance = false, heard_relays = false,
       hand_built = false;
  int lead = 1;
  Tracker tracker;
  cli.add_flag(
      "--hand-built", hand_built,
      "walk: build the society instead of fitting it: a clock, phase features and a "
      "tracker of the crawl's goal angle in every actuator IHU, a relay in every sensor IHU");
  cli.add_option("--lead", lead,
                 "--hand-built: the goal tracked is the crawl's this many ticks ahead")
      ->check(CLI::Range(0, 10));
  cli.add_option("--deadband", tracker.deadband_rad,
                 "--hand-built: the tracker holds within this (rad)")
      ->check(CLI::Range(0.0, 0.5));

  bool no_own_command = false;
  double margin_rad = 0.003;
  cli.add_option("--margin", margin_rad,
                 "--hand-built: fit each goal this far inside its interval (rad)")
      ->check(CLI::Range(0.0, 0.05));
  std::string crawl_text;
  GoalSearch search;
  cli.add_option("--search", search.generations,
                 "--hand-built: then this many generations of CMA-ES over the goals' parameters")
      ->check(CLI::Range(0, 100000));
  cli.add_option("--search-sigma", search.sigma, "--search: CMA-ES's initial step size")
      ->check(CLI::Range(1e-9, 10.0));
  cli.add_option("--search-population", search.population, "--search: trials per generation")
      ->check(CLI::Range(2, 10000));
  cli.add_option("--search-csv", search.csv, "--search: one line per generation here");
  int harmonics = 0;
  cli.add_option(
         "--harmonics", harmonics,
         "walk: the crawl's goals cut to this many Fourier terms per joint (0: the script's)")
      ->check(CLI::Range(0, 100));
  cli.add_option("--crawl", crawl_text,
                 "walk: the clocked crawl to clone or build (crawl_bench's): cycle_s,front J1 back,"
                 "front J1 front,rear J1 front,rear J1 back,lift,sway,surge (rad)");
  cli.add_flag("--no-own-command", no_own_command,
               "--hand-built: the tracker compares the goal with the heard angle alone, not "
               "corrected by the IHU's own last command");
  cli.add_flag(
      "--heard-relays", heard_relays,
      "fit the actuators on what the fitted sensor IHUs say, not on the sensors' own levels");
  cli.add_flag("--balance", balance,
               "weight each actuator's commands by the inverse of their share in the fit");
  cli.add_flag("--reflex", reflex,
               "walk: clone the reflex crawl (no clock) instead of the clocked one");
  cli.add_flag("--clock", with_clock,
               "walk: every actuator IHU carries a clock in three of its recurrent hidden units, "
               "and the crawl runs at its period");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& bad) {
    return ihu::command_line_exit(cli, bad);
  }
  tracker.own_command = !no_own_command;
  search.seed = seed;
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
      throw ihu::InputError(experiment_file.string(), "task.name",
                            "--reflex clones a crawl: needs the walk", experiment.task().name());
    }
    if (with_clock && (reflex || experiment.task().name() != "walk")) {
      throw ihu::InputError(experiment_file.string(), "task.name",
                            "--clock clones the clocked crawl: needs the walk, without --reflex",
                            experiment.task().name());
    }
    if (hand_built && (reflex || with_clock || experiment.task().name() != "walk" ||
                       experiment.network().kind() != ihu::schema::NetworkConfig::RECURRENT ||
                       shape.hidden != 8)) {
      throw ihu::InputError(experiment_file.string(), "network",
                            "--hand-built builds the clocked crawl: needs the walk, recurrent "
                            "networks of 8 hidden units, and neither --reflex nor --clock",
                            ihu::schema::NetworkConfig::Kind_Name(experiment.network().kind()) +
                                " of " + std::to_string(shape.hidden));
    }
    if (with_clock && (experiment.network().kind() != ihu::schema::NetworkConfig::RECURRENT ||
                       shape.hidden <= Clock::kUnits)) {
      throw ihu::InputError(experiment_file.string(), "network.kind",
                            "--clock needs recurrent networks of more than 3 hidden units",
                            ihu::schema::NetworkConfig::Kind_Name(experiment.network().kind()));
    }
    std::optional<ihu::scripted::Crawl> crawl;
    if (!crawl_text.empty()) {
      ihu::scripted::Crawl c = ihu::scripted::interpolated_crawl();
      char tail = 0;
      if (std::sscanf(crawl_text.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf%c", &c.cycle_s,
                      &c.front_back, &c.front_front, &c.rear_front, &c.rear_back, &c.lift, &c.sway,
                      &c.surge, &tail) != 8 ||
          !(c.cycle_s > 0) || !(c.front_back < c.front_front) || !(c.rear_front < c.rear_back)) {
        throw ihu::InputError("command line", "--crawl",
                              "eight numbers: cycle_s, front J1 back < front, rear J1 front < "
                              "back, lift, sway, surge",
                              crawl_text);
      }
      if (reflex || experiment.task().name() != "walk") {
        throw ihu::InputError("command line", "--crawl",
                              "a clocked crawl of the walk, without --reflex", crawl_text);
      }
      crawl = c;
    }
    if (harmonics > 0 && (reflex || experiment.task().name() != "walk")) {
      throw ihu::InputError("command line", "--harmonics",
                            "smooths a clocked crawl of the walk, without --reflex",
                            std::to_string(harmonics));
    }
    const Expert expert(robot, experiment, reflex, crawl, harmonics);
    const double period_ticks = expert.cycle_s() / experiment.control_period_s();
    const Clock clock(period_ticks, expert.grow_cycles() * period_ticks);
    const std::vector<std::array<double, 3>> clock_states =
        clock.states(static_cast<int>(start.ticks));
    if (with_clock || hand_built) {
      std::printf(
          "clock: period %.4f ticks (the crawl's %.4f), theta %.6f; the timer crosses 1/2 at tick "
          "%d\n",
          clock.period_ticks(), period_ticks, clock.theta, clock.crossing(clock.timer_b));
    }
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

    if (hand_built) {
      HandBuiltRun run{experiment, robot,   shape,      model,      placement,    settings, start,
                       expert,     clock,   clock_states, period_ticks, in_society, describe, champion,
                       out_file,   tracker, margin_rad, epochs,     seed,         search};
      run.search.ticks = start.ticks;
      return run_hand_built(run);
    }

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
      // the sensors first: with --heard-relays an actuator is fitted on what the fitted sensor
      // IHUs say (in the society it hears their relays, not the sensors)
      std::vector<std::size_t> order;
      for (const bool sensors : {true, false}) {
        for (std::size_t i = 0; i < n; ++i) {
          if ((robot.devices[i].kind == DeviceKind::kSensor) == sensors) order.push_back(i);
        }
      }
      std::vector<Eigen::VectorXd> relayed(n);  // a fitted sensor IHU's output at every sample row
      for (const std::size_t i : order) {
        const DeviceInfo& d = robot.devices[i];
        Eigen::MatrixXd x = samples.inputs[i];
        if (heard_relays && d.kind == DeviceKind::kActuator) {
          for (std::size_t j = 0; j < n; ++j) {
            if (robot.devices[j].kind != DeviceKind::kSensor) continue;
            for (Eigen::Index r = 0; r < x.rows(); ++r) {
              x(r, static_cast<Eigen::Index>(j)) =
                  samples.ticks[static_cast<std::size_t>(r)] == 0 ? 0.0 : relayed[j](r - 1);
            }
          }
        }
        const Eigen::VectorXd weight = sample_weights(d, samples.targets[i], balance);
        if (with_clock && d.kind == DeviceKind::kActuator) {
          fit_clocked(weights[i], shape, clock, clock_states, x, samples.targets[i], weight,
                      samples.ticks, epochs);
        } else {
          fit(weights[i], shape, x, samples.targets[i], weight, epochs);
        }
        ihu::Network net(shape, weights[i]);
        Eigen::VectorXd said(x.rows());
        for (Eigen::Index t = 0; t < x.rows(); ++t) {
          if (samples.ticks[static_cast<std::size_t>(t)] == 0)
            net.reset();  // an episode's first tick
          const Eigen::VectorXd row = x.row(t).transpose();
          said(t) = ihu::quantise_output(
              d, net.activate(std::vector<double>(row.data(), row.data() + row.size())));
          const double want = samples.targets[i](t);
          const bool ok = d.kind == DeviceKind::kActuator
                              ? ihu::actuator_command(said(t)) == ihu::actuator_command(want)
                              : std::abs(said(t) - want) <= 0.5 / ihu::sensor_steps(d) + 1e-12;
          right += ok ? 1 : 0;
          ++total;
          if (d.kind == DeviceKind::kActuator) {
            actuator_right += ok ? 1 : 0;
            ++actuator_total;
          }
        }
        if (d.kind == DeviceKind::kSensor) relayed[i] = said;
      }
      for (std::size_t i = 0; i < n; ++i) networks.emplace_back(shape, weights[i]);
      last = closed_loop(robot, model, placement, settings, start.ticks, networks, expert);
      // where the cloned society first commands what the demonstration would not, in the state
      // it is in: the tick, the actuator, what it said and what the demonstration says there
      std::string first_off = "none";
      for (std::size_t t = 0; t < last.heard.size() && first_off == "none"; ++t) {
        for (std::size_t i = 0; i < n; ++i) {
          if (robot.devices[i].kind != DeviceKind::kActuator) continue;
          const auto said = ihu::command_of_level(last.heard[t][i]),
                     want = ihu::command_of_level(last.labels[t][i]);
          if (said == want) continue;
          const auto name = [](ihu::Command c) {
            return c == ihu::Command::kStepUp     ? "up"
                   : c == ihu::Command::kStepDown ? "down"
                                                  : "hold";
          };
          first_off = "tick " + std::to_string(t) + ", " + robot.devices[i].name + " " +
                      name(said) + " for " + name(want);
          break;
        }
      }
      int off = 0, actuator_ticks = 0;
      for (std::size_t t = 0; t < last.heard.size(); ++t) {
        for (std::size_t i = 0; i < n; ++i) {
          if (robot.devices[i].kind != DeviceKind::kActuator) continue;
          ++actuator_ticks;
          off += ihu::command_of_level(last.heard[t][i]) != ihu::command_of_level(last.labels[t][i])
                     ? 1
                     : 0;
        }
      }
      verdict = in_society(weights);
      // the diagnosis: the same actuator networks, the sensor IHUs relaying exactly
      const Episode ideal =
          closed_loop(robot, model, placement, settings, start.ticks, networks, expert, true);
      std::size_t ideal_ticks = 0;
      {
        std::vector<std::string> names;
        for (const auto& d : robot.devices) names.push_back(d.name);
        auto spec = ihu::tasks::walk_rule_spec(robot.devices);
        spec.paw_debounce_ticks = experiment.task().contact_debounce_ticks();
        if (experiment.task().name() == "walk") {
          ihu::tasks::WalkRules rules(spec, names, ihu::tasks::kAllWalkRules);
          // the readings after tick t are those read at the start of tick t + 1
          while (ideal_ticks + 1 < ideal.raw.size() && !rules.broken()) {
            rules.observe(static_cast<uint32_t>(ideal_ticks), ideal.raw[ideal_ticks + 1]);
            ++ideal_ticks;
          }
        }
      }
      std::printf(
          "round %d: %ld samples per IHU; fit: %.1f %% of the actuators' commands, %.1f %% of the "
          "sensors' "
          "levels; closed loop: %s; commands off the demonstration's: %d of %d, the first at %s; "
          "with exact "
          "relays (diagnosis): forward %.3f m, rules kept for %zu ticks\n",
          round, static_cast<long>(samples.inputs[0].rows()),
          100.0 * actuator_right / actuator_total,
          100.0 * (right - actuator_right) / (total - actuator_total), describe(verdict).c_str(),
          off, actuator_ticks, first_off.c_str(), ideal.base.x_m, ideal_ticks);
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
