#pragma once
// Cooperative coevolution of networks with one CMA-ES each (issue 16, docs/stand_up.md
// "Per-IHU CMA-ES"): the society's N networks are searched by N independent CMA-ES instances
// (cmaes.hpp, each on one network's weights), and trial t of a generation is candidate t of
// every instance, so every candidate is tried once, in one team. Each instance ranks its
// candidates by the team's fitness plus what tell_credited gives its network (an IHU's own
// part of the shaping: its joint's closeness, its relay error): the credit ESP gives a
// network's neurons, at the level of whole networks, so a network's ranking is not blurred by
// seven random partner neurons inside it. The best team is judged on the fitness alone.
// Potter & De Jong's cooperative coevolution (1994) is the pattern; the per-network credit is
// the shaping's.
//
// Every instance has the same population (lambda) and its own seed, drawn from the run's; no
// IPOP restarts (they would change one instance's lambda).

#include <cstdint>
#include <memory>
#include <vector>

#include "evolver_node/optimizer/cmaes.hpp"

namespace ihu::optimizer {

struct CmaesPerNetworkState {
  int generation = 0;
  std::vector<CmaesState> parts;  // per network
  bool has_best = false;
  double best_fitness = 0;
  std::vector<std::vector<double>> best_networks;
};

class CmaesPerNetwork : public Optimizer {
 public:
  // `genome`: the society's (networks x hidden units x layout); every instance searches one
  // network of it. Throws std::invalid_argument for what CMA-ES refuses, or restarts.
  CmaesPerNetwork(const CmaesParams& params, const Genome& genome, uint64_t seed);

  std::string name() const override { return "cmaes_per_network"; }
  std::string describe() const override;
  int networks() const override { return static_cast<int>(parts_.size()); }
  int generation() const override { return generation_; }
  int trial_count() const override { return parts_.front()->trial_count(); }
  int trial_hidden(int, int) const override { return hidden_; }
  std::vector<double> trial_weights(int trial, int network) const override;
  const GenerationStats& tell(std::span<const double> fitness) override { return tell_credited(fitness, {}); }
  bool credits_networks() const override { return true; }
  const GenerationStats& tell_credited(std::span<const double> fitness,
                                       std::span<const double> network_credit) override;
  bool has_best() const override { return has_best_; }
  double best_fitness() const override { return best_fitness_; }
  const std::vector<std::vector<double>>& best_networks() const override { return best_networks_; }
  const std::vector<int>& best_hidden() const override { return best_hidden_; }
  void rescore_best(double fitness) override {
    if (has_best_) best_fitness_ = fitness;
  }

  const Cmaes& part(int network) const { return *parts_.at(static_cast<std::size_t>(network)); }
  CmaesPerNetworkState state() const;
  // Continues from `state`; throws std::invalid_argument if its shape is not this run's.
  void restore(const CmaesPerNetworkState& state);

 private:
  std::vector<std::unique_ptr<Cmaes>> parts_;
  int hidden_ = 0;
  int generation_ = 0;
  bool has_best_ = false;
  double best_fitness_ = 0;
  std::vector<std::vector<double>> best_networks_;
  std::vector<int> best_hidden_;
  GenerationStats stats_;
};

}  // namespace ihu::optimizer
