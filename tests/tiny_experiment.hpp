#pragma once
// The shipped two-wheeled experiment, shrunk to run in seconds, written to a scratch file.
// `optimizer`: "esp" (the config's own block), or "cosyne" / "cmaes" with
// subpopulation_size x trials_per_neuron societies per generation (as many trials as ESP's).

#include <filesystem>
#include <string>

#include "experiment.pb.h"
#include "society/text_proto.hpp"
#include "test_support.hpp"

namespace ihu::testing {

inline std::filesystem::path write_tiny_experiment(const std::filesystem::path& file, int generations,
                                                   int subpopulation_size, int trials_per_neuron,
                                                   double episode_s, const std::string& optimizer = "esp") {
  schema::Experiment e;
  parse_text_proto(source_dir() / "experiments/two_wheeled_avoid.pbtxt", e);
  e.set_generations(generations);
  const int trials = subpopulation_size * trials_per_neuron;
  if (optimizer == "cosyne") {
    const int hidden = e.esp().hidden_units();
    e.clear_esp();
    e.mutable_optimizer()->mutable_cosyne()->set_hidden_units(hidden);
    e.mutable_optimizer()->mutable_cosyne()->set_population_size(trials);
  } else if (optimizer == "cmaes" || optimizer == "cmaes_per_network") {
    const int hidden = e.esp().hidden_units();
    e.clear_esp();
    e.mutable_optimizer()->mutable_cmaes()->set_hidden_units(hidden);
    e.mutable_optimizer()->mutable_cmaes()->set_population(trials);
    e.mutable_optimizer()->mutable_cmaes()->set_per_network(optimizer == "cmaes_per_network");
  } else {
    e.mutable_esp()->set_subpopulation_size(subpopulation_size);
    e.mutable_esp()->set_trials_per_neuron(trials_per_neuron);
  }
  e.mutable_task()->set_episode_s(episode_s);
  write_text_proto(file, e);
  return file;
}

}  // namespace ihu::testing
