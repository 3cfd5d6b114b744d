#include "bench/scripted_motion.hpp"

#include <LinearMath/btMatrix3x3.h>
#include <LinearMath/btTransform.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include "physics_node/robot_model.hpp"
#include "society/quantisation.hpp"
#include "tasks/walk.hpp"

namespace ihu::scripted {
namespace {

// Sony's stand
constexpr double kStandJ1 = -0.08726646259971647, kStandJ2 = 0.05235987755982989,
                 kStandJ3 = 0.5235987755982988;
constexpr double kPi = 3.14159265358979323846;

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

}  // namespace

physics::World stand_world(const RobotDescription& robot, const std::shared_ptr<const physics::RobotModel>& model,
                           const physics::WorldSettings& settings) {
  physics::Placement placement;
  placement.pose = &robot.pose("stand");
  return physics::World(model, placement, settings);
}

StandUpOutcome scripted_stand_up(const RobotDescription& robot, const std::shared_ptr<const physics::RobotModel>& model,
                                 const physics::WorldSettings& settings) {
  physics::Placement placement;
  placement.pose = &robot.pose("lying");
  physics::World world(model, placement, settings);
  return stand_up_in(world, robot);
}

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

struct CrawlScript::Impl {
  Impl(const RobotDescription& r, const Crawl& crawl, double period) : robot(r), c(crawl), period_s(period) {}
  const RobotDescription& robot;
  Crawl c;
  double period_s;
  // the lateral sequence: each leg's phase offset in the cycle
  const std::vector<std::pair<std::string, double>> legs = {{"lf", 0.0}, {"rh", 0.25}, {"rf", 0.5}, {"lh", 0.75}};
  std::vector<Leg> kinematics;
  std::vector<std::array<std::size_t, 3>> joints;  // device index of each leg's J1, J2, J3
};

CrawlScript::CrawlScript(const RobotDescription& robot, const Crawl& c, double control_period_s)
    : impl_(std::make_unique<Impl>(robot, c, control_period_s)) {
  Impl& s = *impl_;
  if (c.cartesian) {
    const auto urdf = urdf::parseURDF(robot.urdf_xml);
    for (const auto& [leg, offset] : s.legs) s.kinematics.emplace_back(*urdf, leg);
  }
  for (const auto& [leg, offset] : s.legs) {
    std::array<std::size_t, 3> j{};
    for (int k = 0; k < 3; ++k) {
      const int i = robot.device_index(leg + "_j" + std::to_string(k + 1));
      if (i < 0) throw std::runtime_error("scripted crawl: robot " + robot.name + " has no device " + leg + "_j" + std::to_string(k + 1));
      j[static_cast<std::size_t>(k)] = static_cast<std::size_t>(i);
    }
    s.joints.push_back(j);
  }
}

CrawlScript::~CrawlScript() = default;

void CrawlScript::goals(int t, std::vector<double>& out) const {
  const Impl& s = *impl_;
  const Crawl& c = s.c;
  out.assign(s.robot.devices.size(), std::nan(""));
  const double time = t * s.period_s + c.start_phase * c.cycle_s;
  const double grow = c.grow_cycles > 0 ? std::min(1.0, t * s.period_s / (c.grow_cycles * c.cycle_s)) : 1.0;
  for (std::size_t l = 0; l < s.legs.size(); ++l) {
    const auto& [leg, offset] = s.legs[l];
    const double phase = std::fmod(time / c.cycle_s + 1.0 - offset, 1.0);
    const bool front = leg[1] == 'f';
    if (c.cartesian) {
      const btVector3 q =
          cartesian_goals(c, s.kinematics[l], phase, std::fmod(time / c.cycle_s, 1.0), t * s.period_s / c.cycle_s);
      for (int j = 0; j < 3; ++j) out[s.joints[l][static_cast<std::size_t>(j)]] = q[j];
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
    out[s.joints[l][0]] = kStandJ1 + grow * (j1 - kStandJ1);
    out[s.joints[l][1]] = kStandJ2 + grow * (j2 - kStandJ2);
    out[s.joints[l][2]] = kStandJ3 + grow * (j3 - kStandJ3);
  }
}

struct SmoothedGoals::Impl {
  CrawlScript script;
  int harmonics = 0, cycle = 0, grown = 0;
  double grow_cycles = 0;
  std::vector<double> stand, mean;
  std::vector<std::vector<double>> cosine, sine;
  Impl(const RobotDescription& robot, const Crawl& c, double period_s, int h)
      : script(robot, c, period_s), harmonics(h) {}
};

SmoothedGoals::SmoothedGoals(const RobotDescription& robot, const Crawl& c, double control_period_s,
                             int harmonics)
    : impl_(std::make_unique<Impl>(robot, c, control_period_s, harmonics)) {
  Impl& s = *impl_;
  const std::size_t n = robot.devices.size();
  s.cycle = static_cast<int>(std::lround(c.cycle_s / control_period_s));
  s.grown = static_cast<int>(std::ceil(c.grow_cycles * s.cycle));
  s.grow_cycles = c.grow_cycles;
  s.stand.assign(n, NAN);
  s.mean.assign(n, 0.0);
  s.cosine.assign(n, std::vector<double>(static_cast<std::size_t>(harmonics) + 1, 0.0));
  s.sine = s.cosine;
  s.script.goals(0, s.stand);  // at tick 0 the growth is 0: Sony's stand
  std::vector<double> goal;
  for (int k = 0; k < s.cycle && harmonics > 0; ++k) {
    s.script.goals(s.grown + k, goal);
    const double phase = 2 * kPi * k / s.cycle;
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isnan(goal[i])) continue;
      s.mean[i] += goal[i] / s.cycle;
      for (int h = 1; h <= harmonics; ++h) {
        s.cosine[i][static_cast<std::size_t>(h)] += 2 * goal[i] * std::cos(h * phase) / s.cycle;
        s.sine[i][static_cast<std::size_t>(h)] += 2 * goal[i] * std::sin(h * phase) / s.cycle;
      }
    }
  }
}

SmoothedGoals::~SmoothedGoals() = default;

void SmoothedGoals::goals(int t, std::vector<double>& out) const {
  const Impl& s = *impl_;
  if (s.harmonics == 0) {
    s.script.goals(t, out);
    return;
  }
  out.assign(s.stand.size(), NAN);
  const double grow = s.grow_cycles > 0 ? std::min(1.0, static_cast<double>(t) / s.grown) : 1.0;
  const double phase = 2 * kPi * (t - s.grown) / s.cycle;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (std::isnan(s.stand[i])) continue;
    double v = s.mean[i];
    for (int h = 1; h <= s.harmonics; ++h) {
      v += s.cosine[i][static_cast<std::size_t>(h)] * std::cos(h * phase) +
           s.sine[i][static_cast<std::size_t>(h)] * std::sin(h * phase);
    }
    out[i] = s.stand[i] + grow * (v - s.stand[i]);
  }
}

std::vector<int> joint_angle_sensors(const RobotDescription& robot) {
  const std::size_t n = robot.devices.size();
  std::vector<int> sensor(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n && robot.devices[i].kind == DeviceKind::kActuator; ++j) {
      if (robot.devices[j].type == schema::Device::JOINT_ANGLE &&
          robot.spec.device(static_cast<int>(j)).joint() == robot.spec.device(static_cast<int>(i)).joint()) {
        sensor[i] = static_cast<int>(j);
      }
    }
  }
  return sensor;
}

Crawl raw_switch_crawl() {
  Crawl c;
  c.cycle_s = 3.2;
  c.front_back = -0.35;
  c.front_front = -0.05;
  c.rear_front = -0.45;
  c.rear_back = -0.15;
  c.lift = 0.2;
  c.surge = 0.1;
  return c;
}

Crawl debounced_crawl() {
  Crawl c;
  c.cycle_s = 1.6;
  c.front_back = -0.2;
  c.front_front = 0.1;
  c.rear_front = -0.6;
  c.rear_back = -0.3;
  c.lift = 0.2;
  c.sway = 0.2;
  c.surge = 0.1;
  c.paw_debounce_ticks = 2;
  return c;
}

Crawl interpolated_crawl() {
  Crawl c;
  c.cycle_s = 1.6;
  c.front_back = -0.35;
  c.front_front = -0.05;
  c.rear_front = -0.6;
  c.rear_back = -0.3;
  c.lift = 0.2;
  c.sway = 0.2;
  c.surge = 0.1;
  c.paw_debounce_ticks = 2;
  return c;
}

void crawl_commands(const std::vector<double>& goals, const std::vector<double>& targets, std::vector<int>& commands) {
  commands.assign(goals.size(), 0);
  for (std::size_t i = 0; i < goals.size(); ++i) {
    if (std::isnan(goals[i])) continue;
    commands[i] = goals[i] > targets[i] + 0.025 ? 1 : goals[i] < targets[i] - 0.025 ? -1 : 0;
  }
}

CrawlOutcome run_crawl(const RobotDescription& robot,
                       const std::shared_ptr<const physics::RobotModel>& model, const Crawl& c,
                       double seconds, const physics::WorldSettings& settings, bool trace) {
  const auto& devices = robot.devices;
  std::vector<double> target(devices.size(), 0.0);
  for (std::size_t i = 0; i < devices.size(); ++i) {
    for (const auto& j : robot.pose("stand").joint()) {
      if (devices[i].kind == DeviceKind::kActuator &&
          j.joint() == robot.spec.device(static_cast<int>(i)).joint()) {
        target[i] = j.position_rad();
      }
    }
  }
  const CrawlScript script(robot, c, settings.control_period_s);
  std::vector<double> goal;
  const Policy clock = [&](int t, const std::vector<double>&, std::vector<int>& commands) {
    script.goals(t, goal);
    crawl_commands(goal, target, commands);
    for (std::size_t i = 0; i < commands.size(); ++i) target[i] += 0.05 * commands[i];
  };
  return run_policy(robot, model, clock, c.paw_debounce_ticks, seconds, settings, trace);
}

CrawlOutcome run_policy(const RobotDescription& robot,
                        const std::shared_ptr<const physics::RobotModel>& model,
                        const Policy& policy, int paw_debounce_ticks, double seconds,
                        const physics::WorldSettings& settings, bool trace) {
  physics::World world = stand_world(robot, model, settings);
  const auto& devices = robot.devices;
  std::vector<std::string> names;
  for (const auto& d : devices) names.push_back(d.name);
  auto spec = tasks::walk_rule_spec(devices);
  spec.paw_debounce_ticks = paw_debounce_ticks;
  tasks::WalkRules rules(spec, names, tasks::kAllWalkRules);
  std::vector<int> commands(devices.size(), 0);
  std::vector<double> raw;
  std::vector<std::array<double, 3>> centres;
  const int ticks = static_cast<int>(std::lround(seconds / settings.control_period_s));
  double x0 = 0, y0 = 0, yaw0 = 0, height = 0;
  CrawlOutcome out;
  for (int t = 0; t < ticks && !rules.broken(); ++t) {
    world.read_devices(raw);
    commands.assign(devices.size(), 0);
    policy(t, raw, commands);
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
      std::printf("  z %.4f roll %+.4f pitch %+.4f  com %+.1f %+.1f mm, margin %+.1f mm  cmd",
                  b.z_m, b.roll_rad, b.pitch_rad,
                  1e3 * (dx * std::cos(b.yaw_rad) + dy * std::sin(b.yaw_rad)),
                  1e3 * (-dx * std::sin(b.yaw_rad) + dy * std::cos(b.yaw_rad)),
                  1e3 * support_margin(support, com));
      for (std::size_t i = 0; i < devices.size(); ++i) {
        if (devices[i].kind == DeviceKind::kActuator) std::printf(" %+d", commands[i]);
      }
      std::printf("\n");
    }
    height += b.z_m;
    out.forward_m = (b.x_m - x0) * std::cos(yaw0) + (b.y_m - y0) * std::sin(yaw0);
    out.seconds = (t + 1) * settings.control_period_s;
    out.mean_height_m = height / (t + 1);
  }
  out.broken = rules.broken();
  out.lifts = rules.lifts().size();
  for (const int paw : rules.lifts()) {
    for (std::size_t p = 0; p < 4; ++p) {
      if (robot.device_index(kPaws[p]) == paw) ++out.paw_lifts[p];
    }
  }
  return out;
}

ReflexCrawl::ReflexCrawl(const RobotDescription& robot, const Reflex& r)
    : r_(r), devices_(robot.devices) {
  for (const std::string leg : {"lf", "rh", "rf", "lh"}) {
    Leg l;
    for (int k = 0; k < 3; ++k) {
      const std::string joint = leg + "_j" + std::to_string(k + 1);
      l.actuator[static_cast<std::size_t>(k)] = robot.device_index(joint);
      l.sensor[static_cast<std::size_t>(k)] = robot.device_index(joint + "_angle");
      if (l.actuator[static_cast<std::size_t>(k)] < 0 ||
          l.sensor[static_cast<std::size_t>(k)] < 0) {
        throw std::runtime_error("reflex crawl: robot " + robot.name + " has no device " + joint +
                                 " or " + joint + "_angle");
      }
    }
    l.paw = robot.device_index(leg + "_paw");
    if (l.paw < 0)
      throw std::runtime_error("reflex crawl: robot " + robot.name + " has no device " + leg +
                               "_paw");
    l.front = leg[1] == 'f';
    l.left = leg[0] == 'l';
    legs_.push_back(l);
  }
}

double ReflexCrawl::progress(const Leg& leg, const std::vector<double>& raw) const {
  const double j1 = raw[static_cast<std::size_t>(leg.sensor[0])];
  return leg.front ? (j1 - r_.front_back) / (r_.front_front - r_.front_back)
                   : (j1 - r_.rear_back) / (r_.rear_front - r_.rear_back);
}

void ReflexCrawl::commands(const std::vector<double>& readings, std::vector<int>& out) const {
  out.assign(devices_.size(), 0);
  // every sensor as the society hears it: quantised to its resolution, in its own units
  std::vector<double> raw(readings.size());
  for (std::size_t i = 0; i < readings.size() && i < devices_.size(); ++i) {
    const DeviceInfo& d = devices_[i];
    raw[i] = d.kind == DeviceKind::kSensor
                 ? d.min + quantise_sensor(d, readings[i]) * (d.max - d.min)
                 : readings[i];
  }
  const auto angle = [&](const Leg& l, int k) {
    return raw[static_cast<std::size_t>(l.sensor[static_cast<std::size_t>(k)])];
  };
  const auto set = [&](const Leg& l, int k, int c) {
    out[static_cast<std::size_t>(l.actuator[static_cast<std::size_t>(k)])] = c;
  };
  // one step toward `goal` unless within 0.04 rad: a band wider than a step, so that a servo
  // whose angle sags under load behind its target settles instead of dithering
  const auto toward = [&](const Leg& l, int k, double goal) {
    const double a = angle(l, k);
    set(l, k, a < goal - 0.04 ? 1 : a > goal + 0.04 ? -1 : 0);
  };
  const double tolerance = 0.5 * 0.05 / (r_.front_front - r_.front_back);  // half a step of u
  const auto forward = [](const Leg& l) { return l.front ? 1 : -1; };      // J1's sign toward u = 1
  // the swinging leg: the most bent knee past the stance's band (a knee within it is straight)
  // kReach: how far past the stand a knee may straighten to reach the floor (0.12 rad keeps it
  // 0.05 rad inside rule 2's J3 range, which starts at 0.349)
  constexpr double kBand = 0.06, kReach = 0.12;
  int swinging = -1;
  double most = kStandJ3 + kBand;
  for (std::size_t k = 0; k < legs_.size(); ++k) {
    if (angle(legs_[k], 2) > most) {
      most = angle(legs_[k], 2);
      swinging = static_cast<int>(k);
    }
  }
  if (swinging >= 0) {
    const Leg& s = legs_[static_cast<std::size_t>(swinging)];
    double ahead = 0;
    for (std::size_t k = 0; k < legs_.size(); ++k) {
      if (static_cast<int>(k) != swinging) ahead = std::max(ahead, progress(legs_[k], raw));
    }
    const double end = std::min(1.0, ahead + 0.25);
    if (progress(s, raw) < end - tolerance) {
      toward(s, 2, kStandJ3 + r_.lift);
      if (angle(s, 2) > kStandJ3 + 0.75 * r_.lift) set(s, 0, forward(s));
    } else {
      set(s, 2, -1);
    }
    return;
  }
  // the next leg to swing: the one after the most forward leg in the sequence (of legs within
  // `tie` of the most forward u, the last in the sequence's order)
  double most_u = -1e9;
  for (const Leg& l : legs_) most_u = std::max(most_u, progress(l, raw));
  std::size_t ahead = legs_.size() - 1;
  while (progress(legs_[ahead], raw) < most_u - r_.tie) --ahead;
  const std::size_t next = (ahead + 1) % legs_.size();
  const bool left_next = legs_[next].left;
  // the surge: a front leg's swing starts `surge` of its stride early, so the trunk stands
  // further back (off the heavy head) while a front paw is up
  const bool next_at_back =
      progress(legs_[next], raw) <= (legs_[next].front ? r_.surge : 0.0) + tolerance;
  // a paw still up after its swing reaches down: the knee straightens past the stand until the
  // paw touches (the next leg, at the back of its stride, is lifting instead)
  bool down = true;
  for (std::size_t k = 0; k < legs_.size(); ++k) {
    const Leg& l = legs_[k];
    if (raw[static_cast<std::size_t>(l.paw)] >= 0.5 || (k == next && next_at_back)) continue;
    down = false;
    if (angle(l, 2) > kStandJ3 - kReach) {
      set(l, 2, -1);
    } else {  // the knee at its limit: J1 swings the leg toward the vertical of the stand
      toward(l, 0, kStandJ1);
    }
  }
  if (!down) return;
  bool swayed = true;
  for (const Leg& l : legs_) {
    const double j2 = kStandJ2 + (l.left == left_next ? r_.sway : -r_.sway);
    toward(l, 1, j2);
    if (std::fabs(angle(l, 1) - j2) > kBand) swayed = false;
  }
  if (!swayed) return;
  if (next_at_back) {
    set(legs_[next], 2, 1);
    return;
  }
  for (const Leg& l : legs_) set(l, 0, -forward(l));
}

std::vector<Crawl> joint_ramp_scan(const Crawl& c) {
  std::vector<Crawl> grid;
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
                grid.push_back(v);
              }
            }
          }
        }
      }
    }
  }
  return grid;
}

std::vector<Crawl> cartesian_scan(const Crawl& c) {
  std::vector<Crawl> grid;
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
                  grid.push_back(v);
                }
              }
            }
          }
        }
      }
    }
  }
  return grid;
}

}  // namespace ihu::scripted
