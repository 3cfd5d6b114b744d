#include "tasks/obstacle_avoidance.hpp"

#include <cmath>
#include <stdexcept>

#include "robot.pb.h"

namespace ihu::tasks {

ObstacleAvoidance::ObstacleAvoidance(const std::vector<DeviceInfo>& devices) : devices_(devices) {
  std::vector<int> wheels;
  for (std::size_t i = 0; i < devices.size(); ++i) {
    if (devices[i].type == schema::Device::JOINT_VELOCITY) wheels.push_back(static_cast<int>(i));
    if (devices[i].type == schema::Device::PROXIMITY) proximity_.push_back(static_cast<int>(i));
  }
  if (wheels.size() != 2 || proximity_.empty()) {
    throw std::invalid_argument(
        "obstacle_avoidance needs exactly two JOINT_VELOCITY actuators and a PROXIMITY sensor");
  }
  left_ = wheels[0];
  right_ = wheels[1];
  const auto& l = devices[static_cast<std::size_t>(left_)];
  const auto& r = devices[static_cast<std::size_t>(right_)];
  // V and dV are normalised by one top speed, half the wheels' span
  if (l.min != r.min || l.max != r.max || l.min != -l.max) {
    throw std::invalid_argument(
        "obstacle_avoidance needs two wheels with the same speed range, symmetric about 0 (" +
        l.name + " and " + r.name + " are not)");
  }
  top_speed_ = l.max;
}

double ObstacleAvoidance::phi(double left, double right, double top_speed, double proximity) {
  const double v = std::fmax(0.0, (left + right) / (2 * top_speed));
  const double dv = std::fmin(std::fabs(left - right) / (2 * top_speed), 1.0);
  return v * (1 - std::sqrt(dv)) * (1 - proximity);
}

void ObstacleAvoidance::on_tick(const TickRecord& r) {
  double highest = r.touched_obstacle ? 1.0 : 0.0;
  for (int p : proximity_) {
    const auto& d = devices_[static_cast<std::size_t>(p)];
    highest = std::fmax(highest, (r.devices[static_cast<std::size_t>(p)] - d.min) / (d.max - d.min));
  }
  phi_sum_ += phi(r.devices[static_cast<std::size_t>(left_)],
                  r.devices[static_cast<std::size_t>(right_)], top_speed_, highest);
  ++ticks_;
}

TaskOutcome ObstacleAvoidance::finish() {
  TaskOutcome out;
  out.fitness = ticks_ == 0 ? 0 : phi_sum_ / ticks_;
  return out;
}

}  // namespace ihu::tasks
