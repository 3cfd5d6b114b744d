#pragma once
// The MuJoCo bridge (issue 17): the physics node's Bridge on a second engine, built from the
// same robot folder as the Bullet one (physics::PhysicsBridge), so the same society, tasks and
// evolver run on either. A fresh MujocoWorld per episode.

#include <memory>

#include "mujoco_bridge/mujoco_world.hpp"
#include "physics_node/robot_model.hpp"
#include "society/bridge.hpp"

namespace ihu::mujoco {

class MujocoBridge : public Bridge {
 public:
  // Builds the robot model once; throws InputError for what either model cannot represent.
  explicit MujocoBridge(RobotDescription robot);

  const std::string& robot_name() const override { return robot_.name; }
  const std::vector<DeviceInfo>& devices() const override { return robot_.devices; }
  void begin_episode(const EpisodeStart& start) override;
  void read_devices(std::vector<double>& raw) override;
  void advance(const std::vector<int>& commands, TickRecord& record) override;
  void torque_off() override;
  bool link_poses(std::vector<LinkPose>& out) const override;

  const MujocoWorld* world() const { return world_.get(); }

 private:
  RobotDescription robot_;
  std::shared_ptr<const physics::RobotModel> robot_model_;
  std::shared_ptr<const MujocoModel> model_;  // compiled for steps of model_dt_s_ (the last episode's)
  double model_dt_s_ = 0;
  std::unique_ptr<MujocoWorld> world_;
};

}  // namespace ihu::mujoco
