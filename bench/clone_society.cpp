// Behaviour cloning of the IHU society (issue 16, docs/stand_up.md "Can the society express
// it?"): fits the 31 IHU networks by supervised learning to a scripted stand-up or crawl, then
// runs the cloned society closed-loop. It separates a search failure from a limit of the
// architecture: if networks of the experiment's shape, each hearing only what it hears in the
// society, can be fitted to get the robot up, the stand-up is expressible and the optimiser's
// failure is the search's.
//   clone_society [--experiment experiments/aibo_stand_up.pbtxt] [--out FILE.pbtxt]
//                 [--dagger 10] [--epochs 3000] [--seed 1] [--reflex | --clock] [--balance]
//                 [--heard-relays]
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
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bench/scripted_motion.hpp"
#include "evolver_node/champion.hpp"
#include "evolver_node/composer.hpp"
#include "evolver_node/esp/rng.hpp"
#include "evolver_node/experiment.hpp"
#include "evolver_node/farm.hpp"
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
  Expert(const ihu::RobotDescription& robot, const ihu::schema::Experiment& e, bool reflex)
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
      c.paw_debounce_ticks = e.task().contact_debounce_ticks();
      cycle_s_ = c.cycle_s;
      grow_cycles_ = c.grow_cycles;
      crawl_ = std::make_unique<ihu::scripted::CrawlScript>(robot, c, e.control_period_s());
      char text[80];
      std::snprintf(text, sizeof text, "the crawl of docs/walk.md (cycle %.4f s)", c.cycle_s);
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
  const std::string& what() const { return what_; }
  double cycle_s() const { return cycle_s_; }
  double grow_cycles() const { return grow_cycles_; }

 private:
  const ihu::RobotDescription& robot_;
  std::vector<double> stand_;
  std::unique_ptr<ihu::scripted::CrawlScript> crawl_;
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
  bool reflex = false, with_clock = false, balance = false, heard_relays = false;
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
    if (with_clock && (experiment.network().kind() != ihu::schema::NetworkConfig::RECURRENT ||
                       shape.hidden <= Clock::kUnits)) {
      throw ihu::InputError(experiment_file.string(), "network.kind",
                            "--clock needs recurrent networks of more than 3 hidden units",
                            ihu::schema::NetworkConfig::Kind_Name(experiment.network().kind()));
    }
    const Expert expert(robot, experiment, reflex);
    const double period_ticks = expert.cycle_s() / experiment.control_period_s();
    const Clock clock(period_ticks, expert.grow_cycles() * period_ticks);
    const std::vector<std::array<double, 3>> clock_states =
        clock.states(static_cast<int>(start.ticks));
    if (with_clock) {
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
