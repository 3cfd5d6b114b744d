#pragma once
// What a bridge is: the robot's side of the society. The physics node implements it over
// Bullet; a real device bridge (radio link, serial bus) implements the same few calls and
// reuses BridgeDriver (the tick protocol) and the tasks unchanged.

#include <stdexcept>
#include <string>
#include <vector>

#include "society/messages.hpp"

namespace ihu {

// What the bridge observed over one control period, for the tasks.
struct TickRecord {
  uint32_t tick = 0;
  double time_s = 0;                 // at the end of the period
  double x_m = 0, y_m = 0, z_m = 0;  // base link in the world frame
  double roll_rad = 0, pitch_rad = 0, yaw_rad = 0;
  std::vector<double> devices;       // raw device readings after the period, device units
  std::vector<int> commands;         // -1 / 0 / +1 applied this period (sensors: 0)
  bool touched_obstacle = false;     // any robot part touched an obstacle during the period
};

// A link's frame in the world frame: origin in m, orientation as a unit quaternion (x, y, z, w).
struct LinkPose {
  double x_m = 0, y_m = 0, z_m = 0;
  double qx = 0, qy = 0, qz = 0, qw = 1;
};

// Thrown by a bridge whose robot failed, not the request (a servo bus that does not answer, a
// robot that cannot reach the start): the driver answers the episode lost, so the evolver
// counts it and sends it to another society. Anything else thrown fails the episode.
class BridgeFault : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Bridge {
 public:
  virtual ~Bridge() = default;
  virtual const std::string& robot_name() const = 0;
  virtual const std::vector<DeviceInfo>& devices() const = 0;
  // Puts the robot where the episode starts; throws std::exception with a one-line reason
  // for a start it cannot make (unknown pose, ...), BridgeFault if the robot failed.
  virtual void begin_episode(const EpisodeStart& start) = 0;
  // Raw readings of every device now, device units.
  virtual void read_devices(std::vector<double>& raw) = 0;
  // Applies one command per device, advances one control period, and describes it.
  virtual void advance(const std::vector<int>& commands, TickRecord& record) = 0;
  // Safety (the watchdog, an emergency stop): every actuator's torque off until the next
  // begin_episode, which turns it on again.
  virtual void torque_off() = 0;
  // A simulated robot (recordings): every link's URDF frame in the world after the last
  // advance (or begin_episode), in the physics model's link order (physics::RobotModel::links(),
  // the base first), and true; a real robot's bridge cannot see its links and says false.
  virtual bool link_poses(std::vector<LinkPose>& out) const {
    out.clear();
    return false;
  }
};

}  // namespace ihu
