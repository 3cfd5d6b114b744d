#pragma once
// Scripted motions of the Aibo ERS-7 in its Bullet world, no networks, no society: the physics
// checks of the model (bench/crawl_bench, bench/physics_study, tests/aibo_model_test). A
// script steps every servo target 0.05 rad per 32 ms tick, the paper's actuation.

#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "physics_node/world.hpp"
#include "society/robot_description.hpp"
#include "tasks/walk_rules.hpp"

namespace ihu::scripted {

// The Aibo's paw switches, in StandUpOutcome::paws order.
inline constexpr const char* kPaws[] = {"lf_paw", "rf_paw", "lh_paw", "rh_paw"};

// A world with the robot placed in Sony's stand.
physics::World stand_world(const RobotDescription& robot, const std::shared_ptr<const physics::RobotModel>& model,
                           const physics::WorldSettings& settings);

// Steps every servo toward `pose` at one command step per tick (+1 / -1 / hold on each
// actuator's target, whichever brings its target nearest the pose's angle), from the world's
// current state, for `ticks` ticks.
// Any world with physics::World's read_devices / command / step (the Bullet and the MuJoCo one).
template <class World>
void step_toward(World& world, const RobotDescription& robot, const schema::Pose& pose, int ticks) {
  const auto& devices = robot.devices;
  std::vector<double> goal(devices.size(), NAN);  // each actuator's angle in `pose`
  for (std::size_t i = 0; i < devices.size(); ++i) {
    for (const auto& j : pose.joint()) {
      if (devices[i].kind == DeviceKind::kActuator && j.joint() == robot.spec.device(static_cast<int>(i)).joint()) {
        goal[i] = j.position_rad();
      }
    }
  }
  std::vector<double> raw;
  std::vector<int> commands(devices.size(), 0);
  for (int t = 0; t < ticks; ++t) {
    world.read_devices(raw);
    for (std::size_t i = 0; i < devices.size(); ++i) {
      const double half_step = 0.5 * devices[i].command_step;
      // NaN (sensors, joints the pose leaves out) compares false both ways: hold
      commands[i] = raw[i] < goal[i] - half_step ? 1 : (raw[i] > goal[i] + half_step ? -1 : 0);
    }
    world.command(commands);
    world.step();
  }
}

// The scripted stand-up: from the lying pose, 30 ticks holding it to settle, then every servo
// stepping straight toward Sony's stand angles for 283 ticks (10 s in all).
struct StandUpOutcome {
  physics::BaseState base;       // at the end
  std::array<int, 4> paws{};     // lf, rf, lh, rh paw switches at the end
  double seconds = 0;
};
StandUpOutcome scripted_stand_up(const RobotDescription& robot, const std::shared_ptr<const physics::RobotModel>& model,
                                 const physics::WorldSettings& settings);
// The same script in `world` (Bullet's or MuJoCo's), which the caller placed in the lying pose.
template <class World>
StandUpOutcome stand_up_in(World& world, const RobotDescription& robot) {
  step_toward(world, robot, robot.pose("lying"), 30);  // settle
  step_toward(world, robot, robot.pose("stand"), 283);
  StandUpOutcome out;
  out.base = world.base();
  out.seconds = world.time_s();
  std::vector<double> raw;
  world.read_devices(raw);
  for (std::size_t p = 0; p < 4; ++p) {
    const int i = robot.device_index(kPaws[p]);
    out.paws[p] = i >= 0 && raw[static_cast<std::size_t>(i)] > 0.5 ? 1 : 0;
  }
  return out;
}

// The walk's scripted crawls (bench/crawl_bench.cpp's comment: the lateral sequence LF, RH, RF,
// LH with J1 ramps and a half-sine knee bend, or paw paths in the trunk frame).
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
double support_margin(std::vector<Point> support, const Point& p);

struct CrawlOutcome {
  double forward_m = 0, seconds = 0, mean_height_m = 0;
  std::optional<tasks::RuleBreak> broken;
  std::size_t lifts = 0;
  std::array<std::size_t, 4> paw_lifts{};  // each paw's (kPaws order), on the rules' switches
  std::size_t steps = 0;  // servo steps commanded (0.05 rad each)
};

// A crawl's joint goals tick by tick: the script run_crawl follows (and what a cloned society
// is taught, bench/clone_society.cpp).
class CrawlScript {
 public:
  CrawlScript(const RobotDescription& robot, const Crawl& c, double control_period_s);
  ~CrawlScript();
  // every actuator's goal angle (rad) at tick t; NaN for the devices it leaves alone
  void goals(int t, std::vector<double>& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
// A crawl's goals with every joint's replaced by the first `harmonics` terms of its Fourier
// series over one full cycle after the growth from the stand, scaled by the growth as the script
// does (harmonics 0: the script's own goals): how smooth a goal may be and still keep the rules,
// the smoothness a clock of a few hidden units gives (docs/walk.md).
class SmoothedGoals {
 public:
  SmoothedGoals(const RobotDescription& robot, const Crawl& c, double control_period_s,
                int harmonics);
  ~SmoothedGoals();
  // every actuator's goal angle (rad) at tick t; NaN for the devices the crawl leaves alone
  void goals(int t, std::vector<double>& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The two rule-keeping crawls of docs/walk.md on the compliant paws: the one that keeps every
// rule on raw paw switches (12.5 mm/s), and the fastest on switches debounced over 2 ticks
// (26.8 mm/s; paw_debounce_ticks 2).
Crawl raw_switch_crawl();
Crawl debounced_crawl();
// On the compliant, interpolated Aibo (robots/aibo_ers7_soft_paws_interpolated) with switches
// debounced over 2 ticks, the fastest of crawl_bench --scan's crawls that lift every paw at least
// 5 times: 16.1 mm/s, every rule kept for 20 s, lifts lf 11 rf 11 lh 12 rh 13 (docs/walk.md).
Crawl interpolated_crawl();

// Each actuator's joint-angle sensor (its index in robot.devices), -1 for the other devices.
std::vector<int> joint_angle_sensors(const RobotDescription& robot);

// A tracker's command: +1 / -1 where the goal is more than `deadband_rad` above / below the
// angle it hears, else 0 (what bench/clone_society.cpp --hand-built builds into an IHU).
inline int tracked_command(double goal_rad, double heard_rad, double deadband_rad) {
  return goal_rad - heard_rad > deadband_rad ? 1 : goal_rad - heard_rad < -deadband_rad ? -1 : 0;
}

// One command step toward each goal: +1 / -1 where the target is more than 0.025 rad (half
// the Aibo's step) below / above it, else 0; 0 where the goal is NaN.
void crawl_commands(const std::vector<double>& goals, const std::vector<double>& targets, std::vector<int>& commands);

// A reflex crawl: a crawl whose every command is a function of what the society hears at that
// tick (the joint-angle sensors and paw switches), with no clock, so that a cloned society can
// be taught it in every state it visits (bench/clone_society.cpp --reflex). Each leg's progress
// u is its J1 between the back of its stride (0) and the front (1). The legs take turns:
// - a leg whose knee (J3) is bent more than 0.06 rad past the stand's swings: the knee
//   bends to `lift`, then J1 steps forward to u = min(1, the most forward other leg's u +
//   1/4) and the knee straightens; the other legs hold;
// - a paw still up after its swing reaches down: its knee straightens up to 0.12 rad past the
//   stand's, then its J1 steps toward the stand's (the leg toward the vertical); the others hold;
// - else, once every paw is down and the J2s have swayed the trunk away
//   from the side of the next leg (the one after the most forward leg in the order LF, RH, RF,
//   LH; of legs within `tie` of the most forward u, the last in that order): if the next leg is
//   at u <= 0 (a front leg at u <= `surge`) its knee starts to bend (its swing), otherwise every J1
//   steps back one step (the trunk advances on four paws).
// So a front lift is always followed by a hind one (rule 4), from the stand on: there the legs
// swing up to u = 1/4, 1/2, 3/4, 1 in turn, and from then on each swing follows a quarter
// stride of the trunk.
struct Reflex {
  // the fastest of crawl_bench --reflex --scan's on the compliant, interpolated Aibo (17.3 mm/s,
  // every rule kept for 20 s on switches debounced over 2 ticks; docs/walk.md): strides about
  // Sony's stand (J1 -0.087 rad), where a paw is lowest
  double front_back = -0.3, front_front = 0.0;  // front J1 at u = 0, u = 1
  double rear_back = 0.03, rear_front = -0.2;   // rear J1 at u = 0, u = 1
  double lift = 0.2;                            // knee bend in swing (rad)
  double sway = 0;                              // J2 (rad) away from the next swing's side
  double tie = 0.1;  // legs within this much u of the most forward count as tied
  // a front leg's swing starts at u = surge instead of 0: the trunk is that much of a stride
  // further back while a front paw is up, and makes it up in the next hind leg's turn
  double surge = 0;
};

class ReflexCrawl {
 public:
  ReflexCrawl(const RobotDescription& robot, const Reflex& r);
  // every actuator's command (-1, 0, +1) from the devices' readings (only the sensors' are used,
  // each quantised to its resolution as the society hears it)
  void commands(const std::vector<double>& raw, std::vector<int>& out) const;

 private:
  struct Leg {
    std::array<int, 3> actuator{}, sensor{};  // J1, J2, J3
    int paw = -1;
    bool front = false, left = false;
  };
  double progress(const Leg& leg, const std::vector<double>& raw) const;
  Reflex r_;
  std::vector<Leg> legs_;  // LF, RH, RF, LH
  std::vector<DeviceInfo> devices_;
};

// Runs `policy` (tick, every device's reading at its start, commands out) from Sony's stand for
// `seconds`, judged by the walk's four rules on switches debounced over `paw_debounce_ticks`.
using Policy = std::function<void(int, const std::vector<double>&, std::vector<int>&)>;
CrawlOutcome run_policy(const RobotDescription& robot,
                        const std::shared_ptr<const physics::RobotModel>& model,
                        const Policy& policy, int paw_debounce_ticks, double seconds,
                        const physics::WorldSettings& settings, bool trace = false);

// One crawl from Sony's stand for `seconds`, judged by the walk's four rules (it stops at the
// first broken one); `trace` prints every tick's paws, height, tilt and support margin.
CrawlOutcome run_crawl(const RobotDescription& robot, const std::shared_ptr<const physics::RobotModel>& model,
                       const Crawl& c, double seconds, const physics::WorldSettings& settings, bool trace = false);

// crawl_bench --scan's grids about `c` (its other fields kept): 1,728 joint-ramp crawls (cycles
// 1.6-4.8 s, strides 0.3-0.7 rad, front and rear J1 offsets, knee bends 0.2 and 0.4 rad, sway 0,
// 0.1, 0.2 rad, surge 0 and 0.1 rad), and 1,296 Cartesian ones (docs/walk.md)
std::vector<Crawl> joint_ramp_scan(const Crawl& c);
std::vector<Crawl> cartesian_scan(const Crawl& c);

}  // namespace ihu::scripted
