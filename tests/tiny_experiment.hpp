#pragma once
// The shipped two-wheeled experiment, shrunk to run in seconds, written to a scratch file.

#include <filesystem>

#include "experiment.pb.h"
#include "society/text_proto.hpp"
#include "test_support.hpp"

namespace ihu::testing {

inline std::filesystem::path write_tiny_experiment(const std::filesystem::path& file, int generations,
                                                   int subpopulation_size, int trials_per_neuron,
                                                   double episode_s) {
  schema::Experiment e;
  parse_text_proto(source_dir() / "experiments/two_wheeled_avoid.pbtxt", e);
  e.set_generations(generations);
  e.mutable_esp()->set_subpopulation_size(subpopulation_size);
  e.mutable_esp()->set_trials_per_neuron(trials_per_neuron);
  e.mutable_task()->set_episode_s(episode_s);
  write_text_proto(file, e);
  return file;
}

}  // namespace ihu::testing
