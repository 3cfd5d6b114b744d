#pragma once
// Experiment configs: loading, validation (every field's range, against the robot), and
// what the rest of the evolver derives from them.

#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "evolver_node/esp/esp.hpp"
#include "evolver_node/optimizer/optimizer.hpp"
#include "experiment.pb.h"
#include "society/messages.hpp"
#include "society/robot_description.hpp"

namespace ihu::evolver {

// Parses and validates `file` against the robot it names; throws InputError naming the
// file, the field and the value.
schema::Experiment load_experiment(const std::filesystem::path& file,
                                   const std::filesystem::path& robots_root);
// Validates an experiment already in memory (`origin` names it in messages).
void validate_experiment(const schema::Experiment& e, const RobotDescription& robot,
                         const std::string& origin);

// The experiment's optimiser: "esp" (optimizer.esp, the top-level esp block, or neither),
// "cosyne" or "cmaes".
std::string optimizer_name(const schema::Experiment& e);
// "ESP", "CoSyNE", "CMA-ES": an optimiser's name as people write it.
std::string optimizer_label(const std::string& name);
// ESP's block: optimizer.esp if set, else the top-level esp (defaults if neither).
const schema::EspConfig& esp_config(const schema::Experiment& e);
esp::EspParams esp_params(const schema::Experiment& e);
// Hidden units per network at the start, from the optimiser's block.
int hidden_units(const schema::Experiment& e);
NetworkShape network_shape(const schema::Experiment& e, const RobotDescription& robot);
// optimizer.cmaes.initial_champion's weights, every network's in device order (the flat
// genome's order); InputError naming `file` and the field unless it is a champion of the
// experiment's robot and network shape in that robot's champions/ directory.
std::vector<double> initial_champion_weights(const schema::Experiment& e,
                                             const RobotDescription& robot,
                                             const std::string& file);
// The optimiser of a validated experiment over `shape.inputs` networks of `shape`'s kind
// (seeded with the experiment's seed); `robot` (the experiment's) is needed by a warm start,
// whose champion lives in its directory.
std::unique_ptr<optimizer::Optimizer> make_optimizer(const schema::Experiment& e,
                                                     const NetworkShape& shape,
                                                     const RobotDescription* robot = nullptr);
uint32_t episode_ticks(const schema::Experiment& e);
// The experiment's physics block (its defaults where unset), as every episode carries it.
PhysicsSettings physics_settings(const schema::Experiment& e);
// InputError(file, field, ...) unless the episode is 1..kMaxEpisodeTicks control periods.
void require_episode_ticks(const schema::Experiment& e, const std::string& file,
                           const std::string& field);

// Incremental evolution (task.rule_switch). The task's rules (bit i-1: rule i) that are on
// once `fired` switches have fired: all of them except those of the switches still to come;
// 0 for a task without rules.
uint32_t rules_on(const schema::Experiment& e, int fired);
// Whether the next switch (number `fired`, from 0) fires after this generation: it has a next
// one, and `generations_since` generations have run since the previous switch (or the start),
// or the best-ever fitness under the present rules reached its at_fitness. `why` says which.
bool rule_switch_due(const schema::Experiment& e, int fired, int generations_since, bool has_best,
                     double best_ever, std::string& why);
// "1,2" for rules 1 and 2; "none".
std::string rules_text(uint32_t rules);

// The episode(s) one evaluation runs: one per configured start (the default pose if none
// and no random starts).
std::vector<EpisodeStart> episode_starts(const schema::Experiment& e,
                                         const RobotDescription& robot);

// task.start_schedule's stages (1 without one).
int schedule_stages(const schema::Experiment& e);
// The episodes of every trial of `generation` in schedule stage `stage` (1-based): the
// generation's starts (generation_starts) for the last stage (or without a schedule), else the
// task's one start reached from the schedule's from_pose by stage / stages.
std::vector<EpisodeStart> stage_starts(const schema::Experiment& e, const RobotDescription& robot,
                                       int generation, int stage);

// The first configured start, else the default pose: what `evaluate` runs unless told.
EpisodeStart default_episode(const schema::Experiment& e, const RobotDescription& robot);

// The episodes of every trial of `generation`: the configured starts, then task.random_starts
// drawn for this generation (deterministic in the seed and the generation).
std::vector<EpisodeStart> generation_starts(const schema::Experiment& e,
                                            const RobotDescription& robot, int generation);

// task.shaping, resolved against the robot: each pose joint's final-angle measurement, its
// angle in the pose and its scale (its sensor's range, or its distance from the task's start).
struct FitnessShaping {
  struct Joint {
    std::string measurement;  // final_<sensor>_rad
    double pose_rad = 0;
    double scale_rad = 1;
    // past the pose, away from the start (start_side: +1 the start is above the pose, -1
    // below, 0 either side counts as past), the term falls over overshoot_scale_rad instead
    int start_side = 0;
    double overshoot_scale_rad = 0;  // 0: as on the start's side
  };
  // What one IHU's neurons are credited with beside the trial's fitness (ihu_credit_weight):
  // its paw's lifts up to a cap (an actuator of a leg, with lift_credit_cap), its joint's term
  // (an actuator of a pose joint), 1 - its relay error (a sensor), or nothing.
  struct IhuCredit {
    int joint = -1;                 // index into `joints`
    std::string relay_measurement;  // relay_error_<sensor>
    std::string lift_measurement;   // lifts_<paw> or steps_<paw> (lift_credit_cap), up to lift_cap
    double lift_cap = 0;
    // the walk's blame: -1 when the rule that ended the episode was broken by one of these
    // devices (its joint's angle sensor, its leg's paw: the result's broken_device); under
    // soft rules minus each one's fault share over the episode (fault_share_<device>, a
    // device without one, as a J2 sensor, counting 0)
    std::vector<int> blame_devices;
    std::vector<std::string> fault_measurements;
    // swing_credit_cap: its joint's swings_<sensor>, up to swing_cap, beside the rest
    std::string swing_measurement;
    double swing_cap = 0;
  };
  double fitness_weight = 1;  // x the task's fitness
  double survival_weight = 0;  // x time_s / episode_s
  double soft_rules_weight = 0;  // x walk_soft_fitness (the episodes run to their end)
  // x min over `gait_measurements` (every paw's lifts_ or steps_) of min(count, gait_cap) / gait_cap
  double gait_weight = 0;
  double gait_cap = 1;
  std::vector<std::string> gait_measurements;
  double episode_s = 1;
  double weight = 0;
  double relay_weight = 0;  // x (1 - sensor_relay_error)
  double lowest_term = 0;   // a joint's term is at least this (0, or -1 for START_DISTANCE)
  std::vector<Joint> joints;
  double ihu_credit_weight = 0;
  std::vector<IhuCredit> ihu_credit;  // per IHU (network), in device order
  // max(lowest_term, 1 - |final angle - pose angle| / scale (overshoot_scale_rad past the pose));
  // NaN for a missing measurement
  double joint_term(const EpisodeResult& r, const Joint& j) const;
  // the mean over the joints of joint_term (a missing measurement counts 0)
  double closeness(const EpisodeResult& r) const;
  // ihu_credit_weight x each IHU's own part, added to `credit` (one value per IHU)
  void add_ihu_credit(const EpisodeResult& r, std::span<double> credit) const;
  // what the optimiser ranks: fitness_weight x the task's fitness + weight x closeness
  // + relay_weight x (1 - the result's sensor_relay_error) + survival_weight x time_s / episode_s
  // + gait_weight x the least-counted paw's share + soft_rules_weight x walk_soft_fitness
  double fitness(const EpisodeResult& r) const {
    const double relay =
        relay_weight > 0 ? relay_weight * (1 - r.measurement("sensor_relay_error", 1)) : 0.0;
    const double survival =
        survival_weight > 0 ? survival_weight * std::fmin(1.0, r.measurement("time_s", 0) / episode_s) : 0.0;
    const double soft = soft_rules_weight > 0 ? soft_rules_weight * r.measurement("walk_soft_fitness", 0) : 0.0;
    return fitness_weight * r.fitness + weight * closeness(r) + relay + survival + gait(r) + soft;
  }
  // gait_weight x min over the paws of min(count, gait_cap) / gait_cap (0 without gait_weight)
  double gait(const EpisodeResult& r) const;
};
// Empty without task.shaping.
std::optional<FitnessShaping> fitness_shaping(const schema::Experiment& e,
                                              const RobotDescription& robot);

}  // namespace ihu::evolver
