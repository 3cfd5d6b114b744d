#include "mujoco_bridge/mujoco_bridge.hpp"

#include <stdexcept>

#include "physics_node/physics_bridge.hpp"

namespace ihu::mujoco {

MujocoBridge::MujocoBridge(RobotDescription robot)
    : robot_(std::move(robot)), robot_model_(physics::build_robot_model(robot_)) {
  // compiled once here, at the experiments' step (4 ms), so that what MuJoCo refuses is refused
  // at start-up; an episode of another step compiles its own (the contacts' time constant is
  // two steps)
  model_dt_s_ = 0.032 / 8;
  model_ = build_mujoco_model(robot_model_, model_dt_s_);
}

void MujocoBridge::begin_episode(const EpisodeStart& start) {
  const physics::WorldSettings settings = physics::settings_for(start);
  const double dt_s = settings.control_period_s / settings.substeps;
  if (dt_s != model_dt_s_) {
    model_ = build_mujoco_model(robot_model_, dt_s);
    model_dt_s_ = dt_s;
  }
  world_.reset();
  world_ = std::make_unique<MujocoWorld>(model_, physics::placement_for(robot_, start), settings);
}

void MujocoBridge::read_devices(std::vector<double>& raw) { world_->read_devices(raw); }

void MujocoBridge::advance(const std::vector<int>& commands, TickRecord& record) {
  physics::advance_world(*world_, commands, record);
}

bool MujocoBridge::link_poses(std::vector<LinkPose>& out) const {
  return physics::world_link_poses(world_.get(), out);
}

void MujocoBridge::torque_off() {
  if (world_) world_->torque_off();
}

}  // namespace ihu::mujoco
