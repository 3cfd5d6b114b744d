#pragma once
// The seed paper's walk (section 3, "Third test: walking"), robot-agnostic: the gait rules
// find their devices by role (robot.proto Device.Role: SWING_ANGLE and KNEE_ANGLE sensors,
// FRONT_FOOT and HIND_FOOT contact switches).
//   fitness = height x distance, 0 if a rule that is on was broken
// height: the base link's mean height over the episode's ticks (m); distance: the base's
// displacement along the heading it had after the first tick (m), counted forward only
// (walking backwards scores as standing still: the paper's fitness is never negative).
// The rules are tasks/walk_rules.hpp's, switched on by EpisodeStart.rules. The episode ends at
// the first broken rule: whatever follows, its fitness is 0, and the ticks saved are most
// of an early generation's physics. docs/walk.md says why each choice.
// Judged over the whole episode (EpisodeStart.run_to_end, for task.shaping.soft_rules_weight)
// it runs on past a break, with the same fitness, and also measures the rules as shares of
// the episode (docs/walk.md "Soft rules"):
//   walk_soft_fitness = height x distance x the product over the rules that are on of
//                       (1 - the share of the episode the rule was broken in)
//   fault_share_<device>: each J1 and J3 sensor's and each paw's part in the breaks
//   swings_<sensor>: each joint-angle sensor's reversals, a turn back after the joint moved at
//                    least kSwingRad one way and then kSwingRad the other (2 per oscillation)

#include <cstdint>

#include "tasks/task.hpp"
#include "tasks/walk_rules.hpp"

namespace ihu::tasks {

inline constexpr const char* kWalk = "walk";
// How far a joint must move each way for a reversal to count as a swing (2 servo steps of 0.05)
inline constexpr double kSwingRad = 0.1;

// The rules' devices by role; throws std::invalid_argument naming the missing role.
WalkRuleSpec walk_rule_spec(const std::vector<DeviceInfo>& devices);

class Walk : public Task {
 public:
  // `rules`: bit i-1 switches rule i on; rules 3 and 4 read the paw switches debounced over
  // `contact_debounce_ticks` (1: none); `run_to_end`: judged over the whole episode. Throws
  // std::invalid_argument for a robot without the devices the rules read.
  Walk(const std::vector<DeviceInfo>& devices, uint32_t rules, uint32_t contact_debounce_ticks = 1,
       bool run_to_end = false);
  void on_tick(const TickRecord& record) override;
  bool done() const override { return !run_to_end_ && rules_.broken().has_value(); }
  TaskOutcome finish() override;

  const WalkRules& rules() const { return rules_; }

 private:
  WalkRules rules_;
  bool run_to_end_ = false;
  // per joint-angle sensor (run_to_end): the extreme reached in the present direction (+1, -1;
  // 0 before the joint first moved kSwingRad from its start) and the swings so far
  struct Swing {
    int device = -1;
    double extreme = 0;
    int direction = 0;
    int swings = 0;
  };
  std::vector<Swing> swings_;
  std::vector<std::string> paw_names_;  // by device index (empty for other devices)
  std::vector<std::string> device_names_;
  uint32_t ticks_ = 0;
  double height_sum_m_ = 0;
  double start_x_ = 0, start_y_ = 0, heading_ = 0;
  double forward_m_ = 0;
};

}  // namespace ihu::tasks
