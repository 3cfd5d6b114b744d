#pragma once
// Obstacle avoidance with the fitness of Floreano & Mondada (1994), averaged over ticks:
//   phi = V * (1 - sqrt(dV)) * (1 - i)
// V: the mean of the two signed wheel speed targets / top speed, counted forward only
// (max(0, .)); dV: |left - right| / (max - min) of the signed targets; i: the highest
// proximity reading, normalised to [0, 1], and 1 in a tick in which the robot touched an
// obstacle. Two departures from the 1994 formula (where V is the mean absolute speed), both
// because this robot has forward sensors only (the Khepera had rear ones too): reversing is
// blind, so it earns nothing; and a touch reads as the maximum, as an infrared sensor does
// when touching. With the literal formula evolution finds controllers that reverse into
// walls (docs/results.md).
// Needs exactly two JOINT_VELOCITY actuators (left first) with the same speed range, symmetric
// about 0 (its max is the top speed), and at least one PROXIMITY sensor.

#include "tasks/task.hpp"

namespace ihu::tasks {

inline constexpr const char* kObstacleAvoidance = "obstacle_avoidance";

class ObstacleAvoidance : public Task {
 public:
  explicit ObstacleAvoidance(const std::vector<DeviceInfo>& devices);
  void on_tick(const TickRecord& record) override;
  TaskOutcome finish() override;

  // phi of one tick, from the two wheel targets and the highest normalised proximity.
  static double phi(double left, double right, double top_speed, double proximity);

 private:
  int left_ = -1, right_ = -1;
  std::vector<int> proximity_;
  double top_speed_ = 1;
  std::vector<DeviceInfo> devices_;
  double phi_sum_ = 0;
  uint32_t ticks_ = 0;
};

}  // namespace ihu::tasks
