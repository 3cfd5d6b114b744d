#pragma once
// The seed paper's posture tasks, robot-agnostic (they need only the base height, the
// actuators' commands and, for standing up, CONTACT sensors on the feet):
//   stand:    fitness = finalHeight / (numberOfMovements + 1)
//   stand_up: fitness = paws * finalHeight
// finalHeight is the base link's height at the end of the episode (m); numberOfMovements
// counts every step command sent to an actuator over the episode; paws counts the CONTACT
// sensors reading 1 at the end. The paper divides by numberOfMovements alone, which is
// undefined for a robot that never moves; "+ 1" defines it (zero movements score the full
// height) and changes the ranking of no two controllers that both move.

#include "tasks/task.hpp"

namespace ihu::tasks {

inline constexpr const char* kStand = "stand";
inline constexpr const char* kStandUp = "stand_up";

class Stand : public Task {
 public:
  explicit Stand(const std::vector<DeviceInfo>& devices);
  void on_tick(const TickRecord& record) override;
  TaskOutcome finish() override;

 private:
  double final_height_m_ = 0;
  double movements_ = 0;
};

class StandUp : public Task {
 public:
  // Throws std::invalid_argument for a robot without CONTACT sensors.
  explicit StandUp(const std::vector<DeviceInfo>& devices);
  void on_tick(const TickRecord& record) override;
  TaskOutcome finish() override;

 private:
  std::vector<int> paws_;  // device indices of the CONTACT sensors
  double final_height_m_ = 0;
  double paws_down_ = 0;
};

}  // namespace ihu::tasks
