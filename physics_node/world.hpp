#pragma once
// The Bullet side of a physics bridge: an immutable robot model built once from a robot
// folder, and a mutable world (one per episode) advanced one control period at a time.
// Everything here is deterministic: the same model, pose, settings and command sequence give
// bit-identical states, in any process.

#include <array>
#include <memory>
#include <vector>

#include "society/bridge.hpp"
#include "society/messages.hpp"
#include "society/robot_description.hpp"

namespace ihu::physics {

// How Bullet integrates a world. The defaults are the settings every experiment ran on until
// issue 20's convergence study (docs/performance.md, "Physics settings"); an experiment picks
// others in its `substeps` and `physics` block (idl/experiment.proto PhysicsConfig).
struct WorldSettings {
  double control_period_s = 0.032;  // one tick
  int substeps = 16;                // Bullet steps per tick (fixed step = period / substeps)
  PhysicsSettings engine;           // solver and contacts (society/messages.hpp)
};

// Where the robot starts: a named pose, optionally moved to (x, y, yaw) on the ground.
// With `blend_toward`, the joints start `blend` of the way from `pose`'s angles to that pose's
// (0: pose, 1: blend_toward), and the robot rests on the ground: its lowest collision shape
// kRestClearance_m above it, whatever the poses' heights (a start-pose schedule's stages).
struct Placement {
  const schema::Pose* pose = nullptr;  // required
  bool place = false;
  double x_m = 0;
  double y_m = 0;
  double yaw_rad = 0;
  const schema::Pose* blend_toward = nullptr;
  double blend = 0;
};
inline constexpr double kRestClearance_m = 0.001;

// The model every engine simulates alike (this Bullet world and mujoco_bridge's MuJoCo one):
inline constexpr double kGravity_m_s2 = 9.81;
// a contact this close or closer counts as touching (a paw switch closes)
inline constexpr double kContactDistance_m = 0.001;
// position servos close the error with this time constant (at least one substep)
inline constexpr double kServoTimeConstant_s = 0.02;
// an actuator without max_effort: strong enough for any robot here, N m or N
inline constexpr double kUnlimitedEffort = 1000;

// Pose of the base link in the world frame.
struct BaseState {
  double x_m = 0;
  double y_m = 0;
  double z_m = 0;
  double roll_rad = 0;
  double pitch_rad = 0;
  double yaw_rad = 0;
};

class RobotModel;  // URDF links, joints and shapes, flattened in Bullet order; immutable

// Builds the model; throws InputError (file, field, value) for what Bullet cannot represent
// (mesh geometry, missing inertial, ...).
std::shared_ptr<const RobotModel> build_robot_model(const RobotDescription& robot);

class World {
 public:
  World(std::shared_ptr<const RobotModel> model, const Placement& placement,
        const WorldSettings& settings);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // Raw reading of every device, in device-index order, in device units and clamped to the
  // device range; an actuator reads its current target.
  void read_devices(std::vector<double>& raw) const;

  // One command per device: -1 step the target down, 0 hold, +1 step up (by command_step,
  // clamped to [min, max]). Entries of sensor devices are ignored.
  void command(const std::vector<int>& commands);
  // Every motor's effort to 0: the robot goes limp (the safety watchdog, an emergency stop).
  void torque_off();

  // Advances one control period.
  void step();

  // The joint angle (rad) or travel (m) of a joint device, unclamped (read_devices clamps to
  // the device range); NaN for a device without a joint.
  double joint_position(std::size_t device) const;

  BaseState base() const;
  // World-frame centre of mass of every link, in RobotModel::links() order (the base first):
  // for statics (centre of mass against the support polygon) and gait analysis.
  void link_centres(std::vector<std::array<double, 3>>& out) const;
  // Every link's URDF frame in the world frame, in RobotModel::links() order (the base first).
  void link_poses(std::vector<LinkPose>& out) const;
  // True if any robot link touched a world box during the last step().
  bool touched_obstacle() const;
  double time_s() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ihu::physics
