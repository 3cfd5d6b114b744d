#pragma once
// Experiment configs: loading, validation (every field's range, against the robot), and
// what the rest of the evolver derives from them.

#include <filesystem>
#include <string>
#include <vector>

#include "evolver_node/esp/esp.hpp"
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

esp::EspParams esp_params(const schema::Experiment& e);
NetworkShape network_shape(const schema::Experiment& e, const RobotDescription& robot);
uint32_t episode_ticks(const schema::Experiment& e);

// The episode(s) one evaluation runs: one per configured start (the default pose if none
// and no random starts).
std::vector<EpisodeStart> episode_starts(const schema::Experiment& e, const RobotDescription& robot);

// The first configured start, else the default pose: what `evaluate` runs unless told.
EpisodeStart default_episode(const schema::Experiment& e, const RobotDescription& robot);

// The episodes of every trial of `generation`: the configured starts, then task.random_starts
// drawn for this generation (deterministic in the seed and the generation).
std::vector<EpisodeStart> generation_starts(const schema::Experiment& e, const RobotDescription& robot,
                                            int generation);

}  // namespace ihu::evolver
