#pragma once
// A second physics engine behind the same robot folder (issue 17): MuJoCo (Debian's libmujoco
// 2.2.2). The robot is the one physics::RobotModel the Bullet world is built from (URDF links
// in centre-of-mass frames, joints, collision primitives, devices), written out as an MJCF
// model once per robot: a free base, hinge and slide joints with the URDF's limits, the
// floor and the world's boxes, one velocity servo per actuator with the device's effort
// limit, and the same servo law, sensors and contact rules as physics::World. Same
// interface as physics::World, so a bridge or a bench tool uses either; deterministic: the
// same model, placement and commands give bit-identical states.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "physics_node/world.hpp"

struct mjModel_;
struct mjData_;

namespace ihu::mujoco {

// The robot compiled for MuJoCo once; worlds share it (each copies what it changes).
class MujocoModel;

// Builds the MJCF of `model` and compiles it; throws InputError naming the robot file if
// MuJoCo refuses it. `dt_s`: the step (control period / substeps).
std::shared_ptr<const MujocoModel> build_mujoco_model(std::shared_ptr<const physics::RobotModel> model,
                                                      double dt_s);
// The MJCF text build_mujoco_model compiles (for docs and for looking at in MuJoCo's viewer).
std::string mjcf_text(const physics::RobotModel& model, double dt_s);

class MujocoWorld {
 public:
  // `settings` must step at the model's step (control period / substeps = build_mujoco_model's
  // dt_s); throws std::invalid_argument otherwise.
  MujocoWorld(std::shared_ptr<const MujocoModel> model, const physics::Placement& placement,
              const physics::WorldSettings& settings);
  ~MujocoWorld();
  MujocoWorld(const MujocoWorld&) = delete;
  MujocoWorld& operator=(const MujocoWorld&) = delete;

  // As physics::World: raw readings (an actuator reads its target), commands -1 / 0 / +1,
  // torque off, one control period, joint positions, the base pose and link centres.
  void read_devices(std::vector<double>& raw) const;
  void command(const std::vector<int>& commands);
  void torque_off();
  void step();
  double joint_position(std::size_t device) const;
  physics::BaseState base() const;
  void link_poses(std::vector<LinkPose>& out) const;
  void link_centres(std::vector<std::array<double, 3>>& out) const;
  bool touched_obstacle() const;
  double time_s() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ihu::mujoco
