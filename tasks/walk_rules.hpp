#pragma once
// The four gait rules of the seed paper's walking experiment, as an evaluator over an
// episode's per-tick device readings. A broken rule zeroes the walk fitness (height x
// distance). How each rule is read (docs/walk.md says why):
//   1. J1: every tick, every J1 joint-angle reading must lie in the open range
//      (-0.698, 0.261) rad;
//   2. J3: every tick, every J3 reading in (0.349, 1.658) rad;
//   3. paws: every tick from `settle_ticks` on, at least three paws down (a contact reading
//      above 0.5, debounced over `paw_debounce_ticks`: 1 by default, no debounce);
//   4. lifts: a lift is a paw's contact going from down to up between two ticks; after a
//      front paw lifts, the next lift of any paw must be a back paw's (either one); lifts in
//      the same tick count front paws first. A front lift still waiting for its back lift
//      when the episode ends breaks nothing.
// Rules are switched on one by one (incremental evolution): a rule that is off is not
// checked. The first broken rule is kept, with its tick and a one-line reason.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ihu::tasks {

struct WalkRuleSpec {
  std::vector<int> j1;          // device indices of the J1 joint-angle sensors
  std::vector<int> j3;          // of the J3 sensors
  std::vector<int> front_paws;  // contact sensors
  std::vector<int> back_paws;
  double j1_min = -0.698, j1_max = 0.261;  // rad, open range
  double j3_min = 0.349, j3_max = 1.658;
  int min_paws_down = 3;
  uint32_t settle_ticks = 10;   // rule 3 waits this long for the robot to land
  // a paw switch's debounce: rules 3 and 4 see a paw change state (down <-> up) only once its
  // reading has held the new state this many ticks in a row (1: at once)
  int paw_debounce_ticks = 1;
};

// Bit i-1 of a mask switches rule i on.
inline constexpr unsigned kAllWalkRules = 0xF;

struct RuleBreak {
  int rule = 0;          // 1..4
  uint32_t tick = 0;
  std::string reason;    // e.g. "tick 41: lf_j1_angle at 0.2705 rad, outside (-0.698, 0.261)"
  // the device that broke it: the joint-angle sensor out of its range (rules 1, 2), the paw
  // whose lift left too few down (3) or the front paw that lifted out of turn (4)
  int device = -1;
};

class WalkRules {
 public:
  // `names`: device names, for the reasons.
  WalkRules(WalkRuleSpec spec, std::vector<std::string> names, unsigned enabled);

  // One tick's raw readings, in device order.
  void observe(uint32_t tick, const std::vector<double>& readings);
  // The first rule broken so far, if any.
  const std::optional<RuleBreak>& broken() const { return broken_; }
  unsigned enabled() const { return enabled_; }
  const WalkRuleSpec& spec() const { return spec_; }
  // Lifts seen so far, in order, as device indices (the gait's lift sequence).
  const std::vector<int>& lifts() const { return lifts_; }
  const std::vector<uint32_t>& lift_ticks() const { return lift_ticks_; }  // of each of lifts()
  // A paw's steps so far: landings (its debounced state going from up to down) that follow a
  // lift at or after settle_ticks, so a bounce on landing is no step and a paw held up all
  // along makes none. 0 for a device that is not a paw.
  int steps(int device) const;

  // How much of the episode each rule that is on was broken in, for a walk judged over its
  // whole length (docs/walk.md "Soft rules"): rules 1 and 2 the share of the ticks with a
  // joint outside its range, rule 3 of the ticks from settle_ticks on with too few paws down,
  // rule 4 of the front lifts that came out of turn (0 with none). 0 for a rule that is off.
  double broken_share(int rule) const;
  // A device's part in those breaks, as a share of the ticks observed: a J1 or J3 sensor's
  // ticks outside its range; a paw's ticks up while too few paws were down (from
  // settle_ticks on, rule 3 on). 0 for any other device.
  double fault_share(int device) const;

 private:
  bool on(int rule) const { return (enabled_ >> (rule - 1)) & 1u; }
  void fail(int rule, uint32_t tick, const std::string& reason, int device);
  bool is_front(int device) const;

  WalkRuleSpec spec_;
  std::vector<std::string> names_;
  unsigned enabled_;
  std::optional<RuleBreak> broken_;
  // per device: the debounced paw state (-1 before the first tick) and the ticks its reading
  // has disagreed with it in a row
  std::vector<int> paw_down_;
  std::vector<int> disagree_;
  std::vector<int> paws_;  // front paws, then back paws (front lifts count first)
  std::vector<int> lifts_;
  std::vector<uint32_t> lift_ticks_;
  int waiting_front_ = -1;           // a front paw that lifted, waiting for a back lift
  // per device: whether its last lift came at or after settle_ticks, and its steps
  std::vector<char> lifted_settled_;
  std::vector<int> steps_;
  // the breaks' accounting over every tick observed (broken_share, fault_share)
  uint32_t ticks_ = 0, settled_ticks_ = 0;
  uint32_t broken_ticks_[3] = {0, 0, 0};  // rules 1, 2, 3
  uint32_t front_lifts_ = 0, front_lifts_out_of_turn_ = 0;
  std::vector<uint32_t> fault_ticks_;      // per device
};

}  // namespace ihu::tasks
