#pragma once
// The physics node's Bridge: a Bullet World per episode, built from a robot folder.

#include <memory>

#include "physics_node/world.hpp"
#include "society/bridge.hpp"

namespace ihu::physics {

// Where an episode starts: its pose (the robot's default pose if it names none), placement and
// blend, as the physics bridge builds its world (bench tools build theirs the same way).
Placement placement_for(const RobotDescription& robot, const EpisodeStart& start);

// The settings an episode asks for; throws std::invalid_argument for a period, substep count
// or length no world can run.
WorldSettings settings_for(const EpisodeStart& start);

// One control period of `world` (this Bullet World or mujoco::MujocoWorld: the same calls),
// described in `record` as Bridge::advance does.
template <class World>
void advance_world(World& world, const std::vector<int>& commands, TickRecord& record) {
  world.command(commands);
  world.step();
  const BaseState b = world.base();
  record.time_s = world.time_s();
  record.x_m = b.x_m;
  record.y_m = b.y_m;
  record.z_m = b.z_m;
  record.roll_rad = b.roll_rad;
  record.pitch_rad = b.pitch_rad;
  record.yaw_rad = b.yaw_rad;
  world.read_devices(record.devices);
  record.commands = commands;
  record.touched_obstacle = world.touched_obstacle();
}

// Bridge::link_poses of a simulating bridge whose world may not exist yet (before its first
// episode): `world`'s link poses and true, or none and false.
template <class World>
bool world_link_poses(const World* world, std::vector<LinkPose>& out) {
  if (world == nullptr) {
    out.clear();
    return false;
  }
  world->link_poses(out);
  return true;
}

class PhysicsBridge : public Bridge {
 public:
  // Builds the immutable model once; throws InputError for what Bullet cannot represent.
  explicit PhysicsBridge(RobotDescription robot);

  const std::string& robot_name() const override { return robot_.name; }
  const std::vector<DeviceInfo>& devices() const override { return robot_.devices; }
  void begin_episode(const EpisodeStart& start) override;
  void read_devices(std::vector<double>& raw) override;
  void advance(const std::vector<int>& commands, TickRecord& record) override;
  void torque_off() override;
  bool link_poses(std::vector<LinkPose>& out) const override;

  const RobotDescription& robot() const { return robot_; }

 private:
  RobotDescription robot_;
  std::shared_ptr<const RobotModel> model_;
  std::unique_ptr<World> world_;
};

}  // namespace ihu::physics
