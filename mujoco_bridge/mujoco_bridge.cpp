#include "mujoco_bridge/mujoco_bridge.hpp"

#include <stdexcept>

#include "physics_node/physics_bridge.hpp"

namespace ihu::mujoco {

MujocoBridge::MujocoBridge(RobotDescription robot)
    : robot_(std::move(robot)), robot_model_(physics::build_robot_model(robot_)) {
  model_dt_s_ = 0.032 / 8;
  model_ = build_mujoco_model(robot_model_, model_dt_s_);  // refuses what MuJoCo cannot compile now
}

void MujocoBridge::begin_episode(const EpisodeStart& start) {
  if (!(start.control_period_s > 0) || start.substeps < 1 || start.ticks < 1) {
    throw std::invalid_argument("episode needs a positive control period, substeps and ticks");
  }
  world_.reset();
  // the world copies the model with its own time step; the compiled model is kept as it is
  world_ = std::make_unique<MujocoWorld>(
      model_, physics::placement_for(robot_, start),
      physics::WorldSettings{start.control_period_s, start.substeps, start.physics});
}

void MujocoBridge::read_devices(std::vector<double>& raw) { world_->read_devices(raw); }

void MujocoBridge::advance(const std::vector<int>& commands, TickRecord& record) {
  world_->command(commands);
  world_->step();
  const physics::BaseState b = world_->base();
  record.time_s = world_->time_s();
  record.x_m = b.x_m;
  record.y_m = b.y_m;
  record.z_m = b.z_m;
  record.roll_rad = b.roll_rad;
  record.pitch_rad = b.pitch_rad;
  record.yaw_rad = b.yaw_rad;
  world_->read_devices(record.devices);
  record.commands = commands;
  record.touched_obstacle = world_->touched_obstacle();
}

void MujocoBridge::torque_off() {
  if (world_) world_->torque_off();
}

}  // namespace ihu::mujoco
