// A scripted crawl of the Aibo ERS-7 in its Bullet world, judged by the walk's four gait
// rules: what a rule-keeping gait can do in this model under the paper's actuation (every
// servo target steps 0.05 rad per 32 ms tick toward the script). No networks, no society.
//   crawl_bench [--cycle-s 3] [--swing 0.2] [--front-j1 -0.3,0.1] [--rear-j1 -0.5,0.05]
//               [--lift 0.3] [--sway 0] [--surge 0] [--seconds 20]
//   crawl_bench [--robot aibo_ers7_soft_paws] [--paw-stiffness K --paw-damping D] ...
//   crawl_bench --probe N   from the stand, each servo alone steps N x 0.05 rad: lost contacts
//   crawl_bench --scan      a grid over cycle, stride, the legs' J1 offsets, knee bend, sway
//                           and surge; prints every
//                           variant and the fastest that kept every rule for the episode
//   crawl_bench --cartesian [--stride-m 0.04] [--lift-m 0.02] [--shift-x-m 0.01]
//               [--shift-y-m 0.01] [--height-m 0.131] [--front-x-m 0.026] [--rear-x-m -0.019]
//                           paw paths in the trunk frame through the legs' kinematics
//                           (Cartesian below); with --scan a grid over those
//   crawl_bench ... --climb N [--climb-seed 1] [--climb-scale 1]
//                           a hill climb of N steps from the given joint-ramp crawl
// The legs swing one at a time in the lateral sequence LF, RH, RF, LH, each for `swing` of the
// cycle (three paws stay down); in swing J1 goes from its stance end to its swing end while the
// knee (J3) bends by `lift` in a half sine; in stance J1 returns at an even pace. A front leg's
// J1 range is (back, front), positive forward; a rear leg's is (forward, back), positive back.
// The first --grow-cycles cycles (2) grow from Sony's stand into the full stride.
#include <LinearMath/btMatrix3x3.h>
#include <LinearMath/btTransform.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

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

#include "physics_node/robot_model.hpp"
#include "physics_node/world.hpp"
#include "tasks/walk.hpp"

namespace {

using ihu::physics::World;

// Sony's stand
constexpr double kStandJ1 = -0.08726646259971647, kStandJ2 = 0.05235987755982989,
                 kStandJ3 = 0.5235987755982988;
constexpr double kPi = 3.14159265358979323846;
// the experiments' timing: 32 ms ticks of 16 substeps
const ihu::physics::WorldSettings kSettings{0.032, 16};
constexpr const char* kPaws[] = {"lf_paw", "rf_paw", "lh_paw", "rh_paw"};

// a world with the robot placed in Sony's stand
World stand_world(const ihu::RobotDescription& robot,
                  const std::shared_ptr<const ihu::physics::RobotModel>& model) {
  ihu::physics::Placement placement;
  placement.pose = &robot.pose("stand");
  return World(model, placement, kSettings);
}

// One leg's kinematics from the URDF: trunk -> J1 -> J2 -> J3 -> paw link origin.
class Leg {
 public:
  Leg(const urdf::ModelInterface& urdf, const std::string& leg) {
    const std::string joints[] = {leg + "_j1", leg + "_j2", leg + "_j3", leg + "_paw_fixed"};
    for (int j = 0; j < 4; ++j) {
      const auto joint = urdf.getJoint(joints[j]);
      if (!joint) throw std::runtime_error("crawl_bench: the URDF has no joint " + joints[j]);
      const auto& o = joint->parent_to_joint_origin_transform;
      double x, y, z, w;
      o.rotation.getQuaternion(x, y, z, w);
      origin_[j] = btTransform(btQuaternion(x, y, z, w),
                               btVector3(o.position.x, o.position.y, o.position.z));
      if (j < 3) axis_[j] = btVector3(joint->axis.x, joint->axis.y, joint->axis.z).normalized();
    }
  }
  // J1's pivot in the trunk frame
  btVector3 shoulder() const { return origin_[0].getOrigin(); }
  // the paw's position in the trunk frame at joint angles q (J1, J2, J3)
  btVector3 paw(const btVector3& q) const {
    btTransform t = btTransform::getIdentity();
    for (int j = 0; j < 3; ++j) t = t * origin_[j] * btTransform(btQuaternion(axis_[j], q[j]));
    return (t * origin_[3]).getOrigin();
  }
  // joint angles that put the paw at `goal` (trunk frame): Newton's method from `q`
  btVector3 solve(const btVector3& goal, btVector3 q) const {
    for (int iteration = 0; iteration < 30; ++iteration) {
      const btVector3 here = paw(q), error = goal - here;
      if (error.length() < 1e-7) break;
      btMatrix3x3 jacobian;
      for (int j = 0; j < 3; ++j) {
        btVector3 dq(0, 0, 0);
        dq[j] = 1e-6;
        const btVector3 column = (paw(q + dq) - here) / 1e-6;
        for (int r = 0; r < 3; ++r) jacobian[r][j] = column[r];
      }
      q += jacobian.inverse() * error;
    }
    return q;
  }

 private:
  std::array<btTransform, 4> origin_;  // each joint's frame in its parent link's
  std::array<btVector3, 3> axis_;
};

// The Cartesian crawl: every paw follows a path in the trunk frame about a place `height_m`
// below its shoulder (J1's pivot) and `front_x_m` / `rear_x_m` ahead of it, as wide as in the
// stand (moved there from the stand over the first --grow-cycles); in stance straight back by
// `stride_m` at an even pace and a fixed height, in swing forward along a half sine `lift_m` high.
// The trunk shifts over the three supporting paws by moving every paw the other way: back by
// `shift_x_m` while a front leg swings and forward while a hind leg does, sideways by `shift_y_m`
// away from the swinging side. The joint goals are those paths solved through the legs' kinematics.
struct Cartesian {
  double stride_m = 0.04;
  double lift_m = 0.02;
  double shift_x_m = 0.01, shift_y_m = 0.01;
  // about the stand's: its paws are 131 mm (front) / 136 mm (hind) below the shoulders, 26 mm
  // ahead of the front ones and 19 mm behind the hind ones (the URDF's kinematics)
  double height_m = 0.131;
  double front_x_m = 0.026, rear_x_m = -0.019;
};

struct Crawl {
  double cycle_s = 3;
  double swing = 0.2;
  double front_back = -0.3, front_front = 0.1;  // front J1 at the end of stance / of swing
  double rear_front = -0.5, rear_back = 0.05;   // rear J1 at the end of swing / of stance
  double lift = 0.3;
  // the trunk shifted over the support triangle: `sway` (rad of J2, abduction) moves it away
  // from the side whose leg swings, `surge` (rad of J1 on every leg) moves it back while a
  // front leg swings and forward while a hind leg does
  double sway = 0;
  double surge = 0;
  double grow_cycles = 2;  // cycles over which the stride grows from the stand (0: at once)
  double start_phase = 0;  // where in the cycle the gait clock starts
  // --cartesian: paw paths in the trunk frame, solved for joint angles (Cartesian below); the
  // J1 ranges, lift, sway and surge above are then unused
  bool cartesian = false;
  Cartesian paths;
  int paw_debounce_ticks = 1;  // the rules' paw-switch debounce (tasks/walk_rules.hpp)
};

using Point = std::array<double, 2>;

// Signed distance (m) from `p` to the boundary of the convex hull of `support` (the paws down),
// positive inside: the static stability margin of a centre of mass over those paws. Fewer than
// three paws give no area: minus the distance to the nearest paw or segment.
double support_margin(std::vector<Point> support, const Point& p) {
  if (support.empty()) return -1;
  std::sort(support.begin(), support.end());
  auto cross = [](const Point& o, const Point& a, const Point& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  };
  std::vector<Point> hull;  // Andrew's monotone chain, counter-clockwise
  for (int pass = 0; pass < 2; ++pass) {
    const std::size_t start = hull.size();
    for (const Point& q : support) {
      while (hull.size() >= start + 2 && cross(hull[hull.size() - 2], hull.back(), q) <= 0) {
        hull.pop_back();
      }
      hull.push_back(q);
    }
    hull.pop_back();
    std::reverse(support.begin(), support.end());
  }
  if (hull.empty()) hull.push_back(support.front());
  double nearest = 1e9;  // distance to the boundary
  bool inside = hull.size() >= 3;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Point& a = hull[i];
    const Point& b = hull[(i + 1) % hull.size()];
    const double dx = b[0] - a[0], dy = b[1] - a[1], len2 = dx * dx + dy * dy;
    const double u =
        len2 > 0 ? std::clamp(((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2, 0.0, 1.0) : 0.0;
    nearest = std::min(nearest, std::hypot(p[0] - a[0] - u * dx, p[1] - a[1] - u * dy));
    if (cross(a, b, p) < 0) inside = false;
  }
  return inside ? nearest : -nearest;
}

// The joint goals of one leg of the Cartesian crawl at its gait phase (0: lift-off; swing up
// to c.swing), the cycle's (LF's) phase and the cycles run. The first --grow-cycles move from
// the stand into the posture and start the trunk's shifts, paws down; then the paws lift and
// the stride grows to full over one cycle.
btVector3 cartesian_goals(const Crawl& c, const Leg& kinematics, double phase, double cycle_phase,
                          double cycles) {
  const Cartesian& p = c.paths;
  const double settle = c.grow_cycles > 0 ? std::min(1.0, cycles / c.grow_cycles) : 1.0;
  const double gait = c.grow_cycles > 0 ? std::clamp(cycles - c.grow_cycles, 0.0, 1.0) : 1.0;
  const btVector3 stand(kStandJ1, kStandJ2, kStandJ3), stand_paw = kinematics.paw(stand);
  const bool front = kinematics.shoulder().x() > 0;
  const btVector3 place(kinematics.shoulder().x() + (front ? p.front_x_m : p.rear_x_m),
                        stand_paw.y(), kinematics.shoulder().z() - p.height_m);
  btVector3 goal = stand_paw + settle * (place - stand_paw);
  // u: the paw's place along its stride, -1/2 at lift-off (back), +1/2 at touch-down (forward)
  double u = 0, up = 0;
  if (phase < c.swing) {
    const double s = phase / c.swing;
    u = -0.5 * std::cos(kPi * s);
    up = std::sin(kPi * s);
  } else {
    u = 0.5 - (phase - c.swing) / (1 - c.swing);
  }
  // the trunk's shift over the support (module comment of Cartesian): back while LF (phase
  // swing/2) and RF swing, forward while RH and LH do; right (-y) while LH and LF swing
  const double centre = c.swing / 2;
  const double back = std::cos(4 * kPi * (cycle_phase - centre));
  const double right = std::cos(2 * kPi * (cycle_phase - 0.875 - centre));
  const btVector3 shift(-p.shift_x_m * back, -p.shift_y_m * right, 0);
  goal += btVector3(gait * p.stride_m * u, 0, gait > 0 ? p.lift_m * up : 0) - settle * shift;
  return kinematics.solve(goal, stand);
}

struct Outcome {
  double forward_m = 0, seconds = 0, mean_height_m = 0;
  std::optional<ihu::tasks::RuleBreak> broken;
  std::size_t lifts = 0;
  std::size_t steps = 0;  // servo steps commanded (0.05 rad each)
};

Outcome run(const ihu::RobotDescription& robot,
            const std::shared_ptr<const ihu::physics::RobotModel>& model, const Crawl& c,
            double seconds, bool trace = false) {
  const ihu::physics::WorldSettings& settings = kSettings;
  World world = stand_world(robot, model);
  const auto& devices = robot.devices;
  std::vector<std::string> names;
  for (const auto& d : devices) names.push_back(d.name);
  auto spec = ihu::tasks::walk_rule_spec(devices);
  spec.paw_debounce_ticks = c.paw_debounce_ticks;
  ihu::tasks::WalkRules rules(spec, names, ihu::tasks::kAllWalkRules);
  std::vector<double> target(devices.size(), 0.0);
  for (std::size_t i = 0; i < devices.size(); ++i) {
    for (const auto& j : robot.pose("stand").joint()) {
      if (devices[i].kind == ihu::DeviceKind::kActuator &&
          j.joint() == robot.spec.device(static_cast<int>(i)).joint()) {
        target[i] = j.position_rad();
      }
    }
  }
  const std::vector<std::pair<std::string, double>> legs = {
      {"lf", 0.0}, {"rh", 0.25}, {"rf", 0.5}, {"lh", 0.75}};
  std::vector<Leg> kinematics;
  if (c.cartesian) {
    const auto urdf = urdf::parseURDF(robot.urdf_xml);
    for (const auto& [leg, offset] : legs) {
      kinematics.emplace_back(*urdf, leg);
    }
  }
  std::vector<int> commands(devices.size(), 0);
  std::vector<double> raw;
  std::vector<std::array<double, 3>> centres;
  const int ticks = static_cast<int>(std::lround(seconds / settings.control_period_s));
  double x0 = 0, y0 = 0, yaw0 = 0, height = 0;
  Outcome out;
  for (int t = 0; t < ticks && !rules.broken(); ++t) {
    const double time = t * settings.control_period_s + c.start_phase * c.cycle_s;
    const double grow =
        c.grow_cycles > 0
            ? std::min(1.0, t * settings.control_period_s / (c.grow_cycles * c.cycle_s))
            : 1.0;
    for (std::size_t l = 0; l < legs.size(); ++l) {
      const auto& [leg, offset] = legs[l];
      const double phase = std::fmod(time / c.cycle_s + 1.0 - offset, 1.0);
      const bool front = leg[1] == 'f';
      if (c.cartesian) {
        const btVector3 q =
            cartesian_goals(c, kinematics[l], phase, std::fmod(time / c.cycle_s, 1.0),
                            t * settings.control_period_s / c.cycle_s);
        for (int j = 0; j < 3; ++j) {
          const auto i =
              static_cast<std::size_t>(robot.device_index(leg + "_j" + std::to_string(j + 1)));
          commands[i] = q[j] > target[i] + 0.025 ? 1 : q[j] < target[i] - 0.025 ? -1 : 0;
          target[i] += 0.05 * commands[i];
        }
        continue;
      }
      // u: 0 at the end of stance (foot back), 1 at the end of swing (foot forward)
      const double u = phase < c.swing ? phase / c.swing : 1 - (phase - c.swing) / (1 - c.swing);
      double j1 = front ? c.front_back + (c.front_front - c.front_back) * u
                        : c.rear_back + (c.rear_front - c.rear_back) * u;
      double j3 = kStandJ3 + (phase < c.swing ? c.lift * std::sin(kPi * phase / c.swing) : 0.0);
      // trunk shift: to the right while a left leg swings (LH, LF: phases 0.75-1.2), to the
      // left while a right leg does (RH, RF: 0.25-0.7); back while a front leg swings
      const double cycle_phase = std::fmod(time / c.cycle_s, 1.0);
      const double right = std::cos(2 * kPi * (cycle_phase - 0.975));
      const double back = std::cos(4 * kPi * (cycle_phase - 0.1));
      const bool left = leg[0] == 'l';
      double j2 = kStandJ2 + (left ? 1 : -1) * c.sway * right;
      j1 += (front ? 1 : -1) * c.surge * back;  // a foot forward moves the trunk back
      j1 = kStandJ1 + grow * (j1 - kStandJ1);
      j2 = kStandJ2 + grow * (j2 - kStandJ2);
      j3 = kStandJ3 + grow * (j3 - kStandJ3);
      for (const auto& [joint, goal] :
           {std::pair{leg + "_j1", j1}, std::pair{leg + "_j2", j2}, std::pair{leg + "_j3", j3}}) {
        const auto i = static_cast<std::size_t>(robot.device_index(joint));
        commands[i] = goal > target[i] + 0.025 ? 1 : goal < target[i] - 0.025 ? -1 : 0;
        target[i] += 0.05 * commands[i];
      }
    }
    for (int command : commands) out.steps += static_cast<std::size_t>(std::abs(command));
    world.command(commands);
    world.step();
    world.read_devices(raw);
    const auto b = world.base();
    if (t == 0) {
      x0 = b.x_m;
      y0 = b.y_m;
      yaw0 = b.yaw_rad;
    }
    rules.observe(static_cast<uint32_t>(t), raw);
    if (trace) {
      world.link_centres(centres);
      Point com{0, 0};
      double mass = 0;
      for (std::size_t l = 0; l < centres.size(); ++l) {
        const double m = model->links()[l].mass_kg;
        com = {com[0] + m * centres[l][0], com[1] + m * centres[l][1]};
        mass += m;
      }
      com = {com[0] / mass, com[1] / mass};
      std::vector<Point> support;
      std::printf("tick %3d paws", t);
      for (const char* paw : kPaws) {
        const bool down = raw[static_cast<std::size_t>(robot.device_index(paw))] > 0.5;
        std::printf(" %d", down ? 1 : 0);
        const auto& centre = centres[static_cast<std::size_t>(model->link_index(paw))];
        if (down) support.push_back({centre[0], centre[1]});
      }
      // the centre of mass in the trunk's heading frame, relative to the trunk origin
      const double dx = com[0] - b.x_m, dy = com[1] - b.y_m;
      std::printf("  z %.4f roll %+.4f pitch %+.4f  com %+.1f %+.1f mm, margin %+.1f mm\n", b.z_m,
                  b.roll_rad, b.pitch_rad,
                  1e3 * (dx * std::cos(b.yaw_rad) + dy * std::sin(b.yaw_rad)),
                  1e3 * (-dx * std::sin(b.yaw_rad) + dy * std::cos(b.yaw_rad)),
                  1e3 * support_margin(support, com));
    }
    height += b.z_m;
    out.forward_m = (b.x_m - x0) * std::cos(yaw0) + (b.y_m - y0) * std::sin(yaw0);
    out.seconds = (t + 1) * settings.control_period_s;
    out.mean_height_m = height / (t + 1);
  }
  out.broken = rules.broken();
  out.lifts = rules.lifts().size();
  return out;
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

void print(const Crawl& c, const Outcome& o) {
  if (c.cartesian) {
    const Cartesian& p = c.paths;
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
      "in %.2f s = %.1f mm/s, height %.1f mm, %zu lifts, %zu servo steps; %s\n",
      c.cycle_s, c.swing, c.front_back, c.front_front, c.rear_front, c.rear_back, c.lift, c.sway,
      c.surge, o.forward_m, o.seconds, 1e3 * o.forward_m / o.seconds, 1e3 * o.mean_height_m,
      o.lifts, o.steps, o.broken ? o.broken->reason.c_str() : "every rule kept");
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
  Outcome best_outcome = run(robot, model, best, seconds);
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
    const Outcome o = run(robot, model, v, seconds);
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

bool parse_pair(const std::string& text, double& a, double& b) {
  char tail = 0;
  return std::sscanf(text.c_str(), "%lf,%lf%c", &a, &b, &tail) == 2 && a < b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"Scripted crawl of the Aibo ERS-7 under the walk's gait rules"};
  Crawl c;
  std::string front = "-0.3,0.1", rear = "-0.5,0.05";
  double seconds = 20;
  bool scan = false, trace = false;
  int probe_steps = 0;
  int climb = 0;
  unsigned climb_seed = 1;
  double climb_scale = 1;
  double paw_stiffness = 0, paw_damping = 0;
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
  cli.add_option("--paw-stiffness", paw_stiffness,
                 "compliant paw pads: contact stiffness (N/m), with --paw-damping (default: the "
                 "robot file's)");
  cli.add_option("--paw-damping", paw_damping, "compliant paw pads: contact damping (N s/m)");
  cli.add_option("--probe", probe_steps,
                 "from the stand, step each servo alone N x 0.05 rad and report lost paw contacts");
  cli.add_flag("--trace", trace, "print every tick's paw contacts, height, roll and pitch");
  CLI11_PARSE(cli, argc, argv);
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
  const auto model = ihu::physics::build_robot_model(robot);
  if (probe_steps > 0) {
    probe(robot, model, probe_steps);
    return 0;
  }
  if (climb > 0) {
    hill_climb(robot, model, c, seconds, climb, climb_seed, climb_scale);
    return 0;
  }
  if (!scan) {
    print(c, run(robot, model, c, seconds, trace));
    return 0;
  }
  std::optional<std::pair<Crawl, Outcome>> best;
  int kept = 0, tried = 0;
  auto judge = [&](const Crawl& v) {
    const Outcome o = run(robot, model, v, seconds);
    ++tried;
    print(v, o);
    if (!o.broken) {
      ++kept;
      if (!best || o.forward_m > best->second.forward_m) best = {v, o};
    }
  };
  if (c.cartesian) {
    for (double height : {0.115, 0.12, 0.125}) {
      for (double front_x : {0.02, 0.035}) {
        for (double shift_x : {0.01, 0.02, 0.03}) {
          for (double shift_y : {0.015, 0.025, 0.035}) {
            for (double cycle : {1.6, 2.4, 3.2}) {
              for (double swing : {0.15, 0.2}) {
                for (double stride : {0.02, 0.04}) {
                  for (double lift : {0.01, 0.02}) {
                    Crawl v = c;
                    v.paths.height_m = height;
                    v.paths.front_x_m = front_x;
                    v.paths.rear_x_m = front_x - 0.065;
                    v.paths.shift_x_m = shift_x;
                    v.paths.shift_y_m = shift_y;
                    v.cycle_s = cycle;
                    v.swing = swing;
                    v.paths.stride_m = stride;
                    v.paths.lift_m = lift;
                    judge(v);
                  }
                }
              }
            }
          }
        }
      }
    }
  } else {
    for (double cycle : {1.6, 2.4, 3.2, 4.8}) {
      for (double stride : {0.3, 0.5, 0.7}) {
        for (double front_mid : {-0.2, -0.05, 0.05}) {
          for (double rear_mid : {-0.45, -0.3, -0.15, 0.0}) {
            for (double lift : {0.2, 0.4}) {
              for (double sway : {0.0, 0.1, 0.2}) {
                for (double surge : {0.0, 0.1}) {
                  Crawl v = c;
                  v.sway = sway;
                  v.surge = surge;
                  v.cycle_s = cycle;
                  v.front_back = front_mid - stride / 2;
                  v.front_front = front_mid + stride / 2;
                  v.rear_front = rear_mid - stride / 2;
                  v.rear_back = rear_mid + stride / 2;
                  v.lift = lift;
                  judge(v);
                }
              }
            }
          }
        }
      }
    }
  }
  std::printf("scan: %d of %d variants kept every rule for %.0f s\n", kept, tried, seconds);
  if (best) {
    std::printf("fastest: ");
    print(best->first, best->second);
  }
  return 0;
}
