#include "physics_node/physics_bridge.hpp"

#include <cmath>
#include <stdexcept>

namespace ihu::physics {

Placement placement_for(const RobotDescription& robot, const EpisodeStart& start) {
  Placement placement;
  placement.pose = &robot.pose(start.pose.empty() ? robot.default_pose_name() : start.pose);
  placement.place = start.place;
  placement.x_m = start.x_m;
  placement.y_m = start.y_m;
  placement.yaw_rad = start.yaw_rad;
  if (!start.blend_pose.empty()) {
    placement.blend_toward = &robot.pose(start.blend_pose);
    placement.blend = start.blend;
  }
  return placement;
}

PhysicsBridge::PhysicsBridge(RobotDescription robot)
    : robot_(std::move(robot)), model_(build_robot_model(robot_)) {}

WorldSettings settings_for(const EpisodeStart& start) {
  if (!(start.control_period_s > 0) || start.substeps < 1 || start.ticks < 1) {
    throw std::invalid_argument("episode needs a positive control period, substeps and ticks");
  }
  return WorldSettings{start.control_period_s, start.substeps, start.physics};
}

void PhysicsBridge::begin_episode(const EpisodeStart& start) {
  const WorldSettings settings = settings_for(start);
  // a fresh world per episode: a reset is bit-identical by construction
  world_.reset();
  world_ = std::make_unique<World>(model_, placement_for(robot_, start), settings);
}

void PhysicsBridge::read_devices(std::vector<double>& raw) { world_->read_devices(raw); }

void PhysicsBridge::advance(const std::vector<int>& commands, TickRecord& record) {
  advance_world(*world_, commands, record);
}

bool PhysicsBridge::link_poses(std::vector<LinkPose>& out) const { return world_link_poses(world_.get(), out); }

void PhysicsBridge::torque_off() {
  if (world_) world_->torque_off();
}

}  // namespace ihu::physics
