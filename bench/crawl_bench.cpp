// A scripted crawl of the Aibo ERS-7 in its Bullet world, judged by the walk's four gait
// rules: what a rule-keeping gait can do in this model under the paper's actuation (every
// servo target steps 0.05 rad per 32 ms tick toward the script). No networks, no society.
//   crawl_bench [--cycle-s 3] [--swing 0.2] [--front-j1 -0.3,0.1] [--rear-j1 -0.5,0.05]
//               [--lift 0.3] [--sway 0] [--surge 0] [--seconds 20]
//   crawl_bench [--robot aibo_ers7_soft_paws] [--paw-stiffness K --paw-damping D] ...
//   crawl_bench ... [--interpolate-targets] [--paw-force-threshold N] [--substeps S]
//                           the model-fidelity options (robot.proto ServoModel, ContactSwitch)
//                           and the physics step; --scripted-stand-up: the stand-up instead
//   crawl_bench --probe N   from the stand, each servo alone steps N x 0.05 rad: lost contacts
//   crawl_bench --scan      a grid over cycle, stride, the legs' J1 offsets, knee bend, sway
//                           and surge; prints every
//                           variant and the fastest that kept every rule for the episode
//   crawl_bench --cartesian [--stride-m 0.04] [--lift-m 0.02] [--shift-x-m 0.01]
//               [--shift-y-m 0.01] [--height-m 0.131] [--front-x-m 0.026] [--rear-x-m -0.019]
//                           paw paths in the trunk frame through the legs' kinematics
//                           (scripted_motion.hpp Cartesian); with --scan a grid over those
//   crawl_bench ... --climb N [--climb-seed 1] [--climb-scale 1]
//                           a hill climb of N steps from the given joint-ramp crawl
// The legs swing one at a time in the lateral sequence LF, RH, RF, LH, each for `swing` of the
// cycle (three paws stay down); in swing J1 goes from its stance end to its swing end while the
// knee (J3) bends by `lift` in a half sine; in stance J1 returns at an even pace. A front leg's
// J1 range is (back, front), positive forward; a rear leg's is (forward, back), positive back.
// The first --grow-cycles cycles (2) grow from Sony's stand into the full stride.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/scripted_motion.hpp"
#include "physics_node/robot_model.hpp"
#include "physics_node/world.hpp"
#include "society/command_line.hpp"
#include "society/quantisation.hpp"

namespace {

using ihu::physics::World;
using ihu::scripted::Crawl;
using ihu::scripted::CrawlOutcome;

constexpr const char* kPaws[] = {"lf_paw", "rf_paw", "lh_paw", "rh_paw"};
// the physics settings of every world here: the shipped experiments' (32 ms ticks), or what
// --substeps and --solver-iterations say
ihu::physics::WorldSettings settings{0.032, 16, {}};

World stand_world(const ihu::RobotDescription& robot, const std::shared_ptr<const ihu::physics::RobotModel>& model) {
  return ihu::scripted::stand_world(robot, model, settings);
}

CrawlOutcome run(const ihu::RobotDescription& robot, const std::shared_ptr<const ihu::physics::RobotModel>& model,
                 const Crawl& c, double seconds, bool trace = false) {
  return ihu::scripted::run_crawl(robot, model, c, seconds, settings, trace);
}

// How touchy the four-paw stance is under the paper's actuation: from Sony's stand, settled
// for 1 s, one servo's target steps `steps` x 0.05 rad (one step per tick) and is held for 1 s;
// prints, per servo and direction, the paws that lost contact and the fewest paws down.
void probe(const ihu::RobotDescription& robot,
           const std::shared_ptr<const ihu::physics::RobotModel>& model, int steps) {
  int touchy = 0, probes = 0;
  for (std::size_t a = 0; a < robot.devices.size(); ++a) {
    if (robot.devices[a].kind != ihu::DeviceKind::kActuator) continue;
    for (int sign : {1, -1}) {
      World world = stand_world(robot, model);
      std::vector<int> commands(robot.devices.size(), 0);
      std::vector<double> raw;
      std::string lost;
      int fewest = 4;
      for (int t = 0; t < 31 + steps + 31; ++t) {
        commands[a] = t >= 31 && t < 31 + steps ? sign : 0;
        world.command(commands);
        world.step();
        world.read_devices(raw);
        if (t < 31) continue;
        int down = 0;
        for (const char* paw : kPaws) {
          if (raw[static_cast<std::size_t>(robot.device_index(paw))] > 0.5) {
            ++down;
          } else if (lost.find(paw) == std::string::npos) {
            lost += std::string(lost.empty() ? "" : ",") + paw;
          }
        }
        fewest = std::min(fewest, down);
      }
      ++probes;
      touchy += fewest < 4 ? 1 : 0;
      std::printf("%s %+.2f rad: fewest paws down %d%s%s\n", robot.devices[a].name.c_str(),
                  sign * 0.05 * steps, fewest, lost.empty() ? "" : ", lost: ", lost.c_str());
    }
  }
  std::printf("probe: %d of %d single-servo moves of %.2f rad lifted a paw\n", touchy, probes,
              0.05 * steps);
}

void print(const Crawl& c, const CrawlOutcome& o) {
  if (c.cartesian) {
    const ihu::scripted::Cartesian& p = c.paths;
    std::printf(
        "cartesian cycle %.2f s swing %.2f stride %.0f mm lift %.0f mm shift %.0f,%.0f mm "
        "height %.0f mm paws %+.0f,%+.0f mm: %.3f m in %.2f s = %.1f mm/s, height %.1f mm, %zu "
        "lifts, %zu servo steps; %s\n",
        c.cycle_s, c.swing, 1e3 * p.stride_m, 1e3 * p.lift_m, 1e3 * p.shift_x_m, 1e3 * p.shift_y_m,
        1e3 * p.height_m, 1e3 * p.front_x_m, 1e3 * p.rear_x_m, o.forward_m, o.seconds,
        1e3 * o.forward_m / o.seconds, 1e3 * o.mean_height_m, o.lifts, o.steps,
        o.broken ? o.broken->reason.c_str() : "every rule kept");
    return;
  }
  std::printf(
      "cycle %.2f s swing %.2f front J1 %.2f..%.2f rear J1 %.2f..%.2f lift %.2f sway %.2f surge "
      "%.2f: %.3f m "
      "in %.2f s = %.1f mm/s, height %.1f mm, %zu lifts (lf %zu rf %zu lh %zu rh %zu), %zu servo "
      "steps; %s\n",
      c.cycle_s, c.swing, c.front_back, c.front_front, c.rear_front, c.rear_back, c.lift, c.sway,
      c.surge, o.forward_m, o.seconds, 1e3 * o.forward_m / o.seconds, 1e3 * o.mean_height_m,
      o.lifts, o.paw_lifts[0], o.paw_lifts[1], o.paw_lifts[2], o.paw_lifts[3], o.steps,
      o.broken ? o.broken->reason.c_str() : "every rule kept");
}

// A (1+1) hill climb over the joint-ramp crawl's parameters from `start`: each step moves every
// parameter by a normal step of its own scale (times `scale`), and the variant replaces the
// incumbent when it keeps every rule and travels further. Prints each improvement and the result.
void hill_climb(const ihu::RobotDescription& robot,
                const std::shared_ptr<const ihu::physics::RobotModel>& model, const Crawl& start,
                double seconds, int steps, unsigned seed, double scale) {
  std::mt19937 random(seed);
  std::normal_distribution<double> normal(0.0, scale);
  Crawl best = start;
  CrawlOutcome best_outcome = run(robot, model, best, seconds);
  std::printf("climb: seed %u, start: ", seed);
  print(best, best_outcome);
  int kept = 0;
  std::array<int, 5> broke{};   // by rule
  std::vector<double> broke_s;  // when
  for (int step = 1; step <= steps; ++step) {
    Crawl v = best;
    v.cycle_s = std::max(0.64, v.cycle_s + 0.2 * normal(random));
    v.swing = std::clamp(v.swing + 0.02 * normal(random), 0.08, 0.25);
    v.front_back += 0.03 * normal(random);
    v.front_front += 0.03 * normal(random);
    v.rear_front += 0.03 * normal(random);
    v.rear_back += 0.03 * normal(random);
    v.lift = std::max(0.05, v.lift + 0.03 * normal(random));
    v.sway = std::max(0.0, v.sway + 0.02 * normal(random));
    v.surge = std::max(0.0, v.surge + 0.02 * normal(random));
    if (v.front_back >= v.front_front || v.rear_front >= v.rear_back) continue;
    const CrawlOutcome o = run(robot, model, v, seconds);
    if (o.broken) {
      ++broke[static_cast<std::size_t>(o.broken->rule)];
      broke_s.push_back(o.seconds);
      continue;
    }
    ++kept;
    if (o.forward_m > best_outcome.forward_m) {
      best = v;
      best_outcome = o;
      std::printf("climb: step %d: ", step);
      print(best, best_outcome);
    }
  }
  std::sort(broke_s.begin(), broke_s.end());
  std::printf("climb: broken: rule 1 %d, rule 2 %d, rule 3 %d, rule 4 %d; median at %.2f s\n",
              broke[1], broke[2], broke[3], broke[4],
              broke_s.empty() ? 0.0 : broke_s[broke_s.size() / 2]);
  std::printf("climb: %d of %d steps kept every rule; fastest: ", kept, steps);
  print(best, best_outcome);
}

// How a crawl's goals become commands: as the script does, one step of the servo target toward
// the goal (the script knows its targets), or, --tracked, as an IHU of the society could: the goal
// compared with the joint's angle as its sensor IHU says it, quantised and a tick old, plus the
// step of the IHU's own last command (which it hears in its own slot), stepping beyond a
// deadband (bench/clone_society.cpp --hand-built builds such trackers). At tick 0, with nothing
// heard yet, it holds.
struct Stepping {
  bool tracked = false;
  double deadband_rad = 0.025;
};

// The crawl's goals (or, harmonics > 0, every joint's goal replaced by the first `harmonics`
// terms of its Fourier series over one full cycle after the growth from the stand, scaled by the
// growth as the script does: how smooth a goal may be and still keep the rules, the smoothness a
// clock of a few hidden units gives; docs/walk.md), stepped as `stepping` says.
CrawlOutcome run_goals(const ihu::RobotDescription& robot,
                       const std::shared_ptr<const ihu::physics::RobotModel>& model, const Crawl& c,
                       int harmonics, const Stepping& stepping, double seconds, bool trace) {
  const ihu::scripted::SmoothedGoals smoothed(robot, c, settings.control_period_s, harmonics);
  const std::size_t n = robot.devices.size();
  std::vector<double> stand;
  smoothed.goals(0, stand);        // Sony's stand
  const std::vector<int> sensor = ihu::scripted::joint_angle_sensors(robot);
  std::vector<double> target(n, 0.0), previous;
  std::vector<int> last(n, 0);
  for (std::size_t i = 0; i < n; ++i) target[i] = std::isnan(stand[i]) ? 0.0 : stand[i];
  const ihu::scripted::Policy policy = [&](int t, const std::vector<double>& raw,
                                           std::vector<int>& commands) {
    std::vector<double> g;
    smoothed.goals(t, g);
    if (!stepping.tracked) {
      ihu::scripted::crawl_commands(g, target, commands);
      for (std::size_t i = 0; i < commands.size(); ++i) target[i] += 0.05 * commands[i];
      return;
    }
    commands.assign(n, 0);
    for (std::size_t i = 0; i < n && t > 0; ++i) {
      if (std::isnan(g[i]) || sensor[i] < 0) continue;
      const ihu::DeviceInfo& s = robot.devices[static_cast<std::size_t>(sensor[i])];
      const double heard =
          s.min +
          (s.max - s.min) * ihu::quantise_sensor(s, previous[static_cast<std::size_t>(sensor[i])]) +
          robot.devices[i].command_step * last[i];
      commands[i] = ihu::scripted::tracked_command(g[i], heard, stepping.deadband_rad);
    }
    previous = raw;
    last = commands;
  };
  return ihu::scripted::run_policy(robot, model, policy, c.paw_debounce_ticks, seconds, settings,
                                   trace);
}

bool parse_pair(const std::string& text, double& a, double& b) {
  char tail = 0;
  return std::sscanf(text.c_str(), "%lf,%lf%c", &a, &b, &tail) == 2 && a < b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"Scripted crawl of the Aibo ERS-7 under the walk's gait rules"};
  ihu::add_version_flag(cli);
  Crawl c;
  std::string front = "-0.3,0.1", rear = "-0.5,0.05";
  double seconds = 20;
  bool scan = false, trace = false;
  int probe_steps = 0;
  int harmonics = 0;
  int climb = 0;
  unsigned climb_seed = 1;
  double climb_scale = 1;
  double paw_stiffness = 0, paw_damping = 0, paw_force_n = 0;
  bool interpolate_targets = false, stand_up = false;
  std::string robot_name = "aibo_ers7";
  cli.add_option("--cycle-s", c.cycle_s, "gait cycle (s)");
  cli.add_option("--swing", c.swing,
                 "fraction of the cycle a leg swings (<= 0.25 keeps three paws down)");
  cli.add_option("--front-j1", front, "front J1 range: end of stance, end of swing (rad)");
  cli.add_option("--rear-j1", rear, "rear J1 range: end of swing, end of stance (rad)");
  cli.add_option("--lift", c.lift, "knee bend in swing (rad)");
  cli.add_option("--grow-cycles", c.grow_cycles,
                 "cycles over which the stride grows from the stand (0: at once)");
  cli.add_option("--sway", c.sway,
                 "J2 amplitude shifting the trunk away from the swinging side (rad)");
  cli.add_option("--surge", c.surge,
                 "J1 amplitude shifting the trunk back during front swings (rad)");
  cli.add_option("--start-phase", c.start_phase,
                 "where in the cycle the gait starts (0..1; LF swings at 0)");
  cli.add_flag("--cartesian", c.cartesian,
               "paw paths in the trunk frame solved through the legs' kinematics (the options "
               "below) instead of joint ramps");
  cli.add_option("--stride-m", c.paths.stride_m, "--cartesian: stride, paw travel (m)");
  cli.add_option("--lift-m", c.paths.lift_m, "--cartesian: paw lift in swing (m)");
  cli.add_option("--shift-x-m", c.paths.shift_x_m,
                 "--cartesian: trunk back while a front leg swings, forward for a hind (m)");
  cli.add_option("--shift-y-m", c.paths.shift_y_m,
                 "--cartesian: trunk away from the swinging side (m)");
  cli.add_option("--height-m", c.paths.height_m,
                 "--cartesian: the paws' paths this far below the shoulders (m)");
  cli.add_option("--front-x-m", c.paths.front_x_m,
                 "--cartesian: the front paws' paths centred this far ahead of the shoulders (m)");
  cli.add_option("--rear-x-m", c.paths.rear_x_m,
                 "--cartesian: the hind paws' paths centred this far ahead of the hips (m)");
  cli.add_option("--seconds", seconds, "episode length (s)");
  cli.add_option("--debounce", c.paw_debounce_ticks,
                 "judge rules 3 and 4 on paw switches debounced over this many ticks (1: none)")
      ->check(CLI::Range(1, 100));
  cli.add_flag("--scan", scan, "grid over cycle, stride, J1 offsets, knee bend, sway and surge");
  cli.add_option("--climb", climb,
                 "from the given joint-ramp crawl, N random steps of a hill climb that keeps "
                 "a variant only if it keeps every rule and goes further");
  cli.add_option("--climb-seed", climb_seed, "the hill climb's random seed");
  cli.add_option("--climb-scale", climb_scale,
                 "the hill climb's step sizes times this (1: 0.2 s of cycle, 0.03 rad of J1)");
  cli.add_option("--robot", robot_name,
                 "an Aibo ERS-7 robot folder (aibo_ers7_soft_paws: compliant paws)");
  cli.add_flag("--interpolate-targets", interpolate_targets,
               "servo targets move over the period (robot.proto ServoModel.interpolate_targets)");
  cli.add_option("--paw-force-threshold", paw_force_n,
                 "paw switches close at this normal force, N (robot.proto ContactSwitch)")
      ->check(CLI::Range(0.0, 1e6));
  cli.add_flag("--scripted-stand-up", stand_up, "print the scripted stand-up from lying instead of a crawl");
  cli.add_option("--substeps", settings.substeps, "physics substeps per 32 ms tick (default 16)")
      ->check(CLI::Range(1, 10000));
  cli.add_option("--paw-stiffness", paw_stiffness,
                 "compliant paw pads: contact stiffness (N/m), with --paw-damping (default: the "
                 "robot file's)");
  cli.add_option("--paw-damping", paw_damping, "compliant paw pads: contact damping (N s/m)");
  cli.add_option("--probe", probe_steps,
                 "from the stand, step each servo alone N x 0.05 rad and report lost paw contacts");
  cli.add_option("--harmonics", harmonics,
                 "the crawl with every joint's goal smoothed to the first N terms of its Fourier series")
      ->check(CLI::Range(1, 25));
  Stepping stepping;
  cli.add_flag("--tracked", stepping.tracked,
               "each goal tracked on the joint's angle as the society hears it (quantised, a tick "
               "old, plus the IHU's own last command's step), not stepped on the servo target");
  cli.add_option("--deadband", stepping.deadband_rad,
                 "--tracked: hold within this of the goal (rad)")
      ->check(CLI::Range(0.0, 0.5));
  ihu::scripted::Reflex reflex;
  bool use_reflex = false;
  std::string reflex_front = "-0.3,0", reflex_rear = "-0.2,0.03";
  cli.add_flag(
      "--reflex", use_reflex,
      "the reflex crawl (scripted_motion.hpp Reflex: no clock, every command from the sensors)");
  cli.add_option("--reflex-front-j1", reflex_front, "--reflex: front J1 at u = 0 and u = 1 (rad)");
  cli.add_option("--reflex-rear-j1", reflex_rear, "--reflex: rear J1 at u = 1 and u = 0 (rad)");
  cli.add_option("--reflex-lift", reflex.lift, "--reflex: knee bend in swing (rad)");
  cli.add_option("--reflex-sway", reflex.sway,
                 "--reflex: J2 away from the next swing's side (rad)");
  cli.add_option("--reflex-tie", reflex.tie,
                 "--reflex: legs within this much u of the most forward are tied");
  cli.add_option("--reflex-surge", reflex.surge,
                 "--reflex: a front leg's swing starts at this u (the trunk further back)");
  cli.add_flag("--trace", trace, "print every tick's paw contacts, height, roll and pitch");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& bad) {
    return ihu::command_line_exit(cli, bad);
  }
  if (!parse_pair(front, c.front_back, c.front_front)) {
    std::cerr << "crawl_bench: --front-j1: must be two increasing angles a,b (value '" << front
              << "')\n";
    return 2;
  }
  if (!parse_pair(rear, c.rear_front, c.rear_back)) {
    std::cerr << "crawl_bench: --rear-j1: must be two increasing angles a,b (value '" << rear
              << "')\n";
    return 2;
  }
  if (!(c.cycle_s > 0) || !(c.swing > 0 && c.swing < 1) || !(seconds > 0)) {
    std::cerr << "crawl_bench: --cycle-s and --seconds must be positive, --swing in (0, 1)\n";
    return 2;
  }
  if ((paw_stiffness > 0) != (paw_damping > 0) || paw_stiffness < 0 || paw_damping < 0) {
    std::cerr << "crawl_bench: --paw-stiffness and --paw-damping go together, both positive "
                 "(values '"
              << paw_stiffness << "', '" << paw_damping << "')\n";
    return 2;
  }
  auto robot = ihu::load_robot(ihu::default_robots_root(), robot_name);
  if (paw_stiffness > 0) {  // appended entries come last, so they rule
    for (const char* paw : kPaws) {
      auto* contact = robot.spec.add_link_contact();
      contact->set_link(paw);
      contact->set_stiffness_n_m(paw_stiffness);
      contact->set_damping_n_s_m(paw_damping);
    }
  }
  if (interpolate_targets) robot.spec.mutable_servo_model()->set_interpolate_targets(true);
  if (paw_force_n > 0) robot.spec.mutable_contact_switch()->set_normal_force_threshold_n(paw_force_n);
  const auto model = ihu::physics::build_robot_model(robot);
  if (stand_up) {
    const ihu::scripted::StandUpOutcome up = ihu::scripted::scripted_stand_up(robot, model, settings);
    std::printf("scripted stand-up after %.3f s: trunk z %.4f m, roll %.4f pitch %.4f rad; paws lf %d rf %d lh %d rh %d\n",
                up.seconds, up.base.z_m, up.base.roll_rad, up.base.pitch_rad, up.paws[0], up.paws[1], up.paws[2],
                up.paws[3]);
    return 0;
  }
  if (probe_steps > 0) {
    probe(robot, model, probe_steps);
    return 0;
  }
  if (climb > 0) {
    hill_climb(robot, model, c, seconds, climb, climb_seed, climb_scale);
    return 0;
  }
  if (use_reflex) {
    if (!parse_pair(reflex_front, reflex.front_back, reflex.front_front) ||
        !parse_pair(reflex_rear, reflex.rear_front, reflex.rear_back)) {
      std::cerr << "crawl_bench: --reflex-front-j1 / --reflex-rear-j1: must be two increasing "
                   "angles a,b (values '"
                << reflex_front << "', '" << reflex_rear << "')\n";
      return 2;
    }
    const auto run_reflex = [&](const ihu::scripted::Reflex& r, bool trace_it) {
      const ihu::scripted::ReflexCrawl crawl(robot, r);
      const ihu::scripted::Policy policy = [&](int, const std::vector<double>& raw,
                                               std::vector<int>& commands) {
        crawl.commands(raw, commands);
      };
      return ihu::scripted::run_policy(robot, model, policy, c.paw_debounce_ticks, seconds,
                                       settings, trace_it);
    };
    if (scan) {  // a grid over the J1 ranges, the knee bend and the sway
      int kept = 0, tried = 0, gaits = 0;
      double fastest = -1;
      for (const auto& [fb, ff] : std::vector<std::pair<double, double>>{
               {-0.35, -0.05}, {-0.3, 0.0}, {-0.35, 0.0}, {-0.25, 0.05}}) {
        for (const auto& [rf, rb] : std::vector<std::pair<double, double>>{
                 {-0.6, -0.3}, {-0.45, -0.15}, {-0.2, 0.03}, {-0.35, 0.0}}) {
          for (const double lift : {0.2, 0.3}) {
            for (const double sway : {0.0, 0.1, 0.2}) {
              for (const double surge : {0.0, 0.15, 0.3, 0.45}) {
                ihu::scripted::Reflex v = reflex;
                v.front_back = fb;
                v.front_front = ff;
                v.rear_front = rf;
                v.rear_back = rb;
                v.lift = lift;
                v.sway = sway;
                v.surge = surge;
                const CrawlOutcome o = run_reflex(v, false);
                ++tried;
                const std::size_t fewest =
                    *std::min_element(o.paw_lifts.begin(), o.paw_lifts.end());
                if (!o.broken) {
                  ++kept;
                  fastest = std::max(fastest, o.forward_m / o.seconds);
                  if (fewest >= 5) ++gaits;
                }
                std::printf(
                    "reflex front J1 %.2f,%.2f rear J1 %.2f,%.2f lift %.2f sway %+.2f surge %.2f: "
                    "%.3f m in %.2f s = "
                    "%.1f mm/s, lifts lf %zu rf %zu lh %zu rh %zu; %s\n",
                    fb, ff, rf, rb, lift, sway, surge, o.forward_m, o.seconds,
                    1e3 * o.forward_m / o.seconds, o.paw_lifts[0], o.paw_lifts[1], o.paw_lifts[2],
                    o.paw_lifts[3], o.broken ? o.broken->reason.c_str() : "every rule kept");
              }
            }
          }
        }
      }
      std::printf(
          "reflex scan: %d of %d variants kept every rule for %.0f s (%d of them lifting every paw "
          "at least 5 "
          "times); fastest %.1f mm/s\n",
          kept, tried, seconds, gaits, 1e3 * fastest);
      return 0;
    }
    const CrawlOutcome o = run_reflex(reflex, trace);
    std::printf(
        "reflex crawl: front J1 %s, rear J1 %s, lift %.2f, sway %.2f: %.3f m in %.2f s = %.1f "
        "mm/s, "
        "height %.1f mm, lifts lf %zu rf %zu lh %zu rh %zu, %zu servo steps; %s\n",
        reflex_front.c_str(), reflex_rear.c_str(), reflex.lift, reflex.sway, o.forward_m, o.seconds,
        1e3 * o.forward_m / o.seconds, 1e3 * o.mean_height_m, o.paw_lifts[0], o.paw_lifts[1],
        o.paw_lifts[2], o.paw_lifts[3], o.steps,
        o.broken ? o.broken->reason.c_str() : "every rule kept");
    return 0;
  }
  if ((harmonics > 0 || stepping.tracked) && !scan) {
    std::printf("%d harmonics%s: ", harmonics, stepping.tracked ? ", tracked" : "");
    print(c, run_goals(robot, model, c, harmonics, stepping, seconds, trace));
    return 0;
  }
  if (!scan) {
    print(c, run(robot, model, c, seconds, trace));
    return 0;
  }
  std::optional<std::pair<Crawl, CrawlOutcome>> best;
  int kept = 0, tried = 0;
  int gaits = 0;  // kept every rule and lifted every paw at least 5 times
  auto judge = [&](const Crawl& v) {
    const CrawlOutcome o = harmonics > 0 || stepping.tracked
                               ? run_goals(robot, model, v, harmonics, stepping, seconds, false)
                               : run(robot, model, v, seconds);
    if (!o.broken && *std::min_element(o.paw_lifts.begin(), o.paw_lifts.end()) >= 5) ++gaits;
    ++tried;
    print(v, o);
    if (!o.broken) {
      ++kept;
      if (!best || o.forward_m > best->second.forward_m) best = {v, o};
    }
  };
  for (const Crawl& v : c.cartesian ? ihu::scripted::cartesian_scan(c) : ihu::scripted::joint_ramp_scan(c)) {
    judge(v);
  }
  std::printf("scan: %d of %d variants kept every rule for %.0f s, %d of them lifting every paw at least 5 times\n",
              kept, tried, seconds, gaits);
  if (best) {
    std::printf("fastest: ");
    print(best->first, best->second);
  }
  return 0;
}
