#pragma once
// ESP (evolver_node/esp/esp.hpp) behind the optimiser face: a trial is one ESP team, its
// networks built from the team's neurons; size adaptation changes the hidden units per trial.

#include <cstdint>

#include "evolver_node/esp/esp.hpp"
#include "evolver_node/optimizer/optimizer.hpp"

namespace ihu::optimizer {

class EspOptimizer : public Optimizer {
 public:
  EspOptimizer(const esp::EspParams& params, int networks, const NeuronLayout& layout, uint64_t seed)
      : esp_(params, networks, layout, seed) {}

  std::string name() const override { return "esp"; }
  std::string describe() const override;
  int networks() const override { return esp_.networks(); }
  int generation() const override { return esp_.generation(); }
  int trial_count() const override { return static_cast<int>(esp_.trials().size()); }
  int trial_hidden(int t, int network) const override { return esp_.team_hidden(team(t), network); }
  std::vector<double> trial_weights(int t, int network) const override {
    return esp_.network_weights(team(t), network);
  }
  bool testing_generation() const override { return esp_.lesion_generation(); }
  const GenerationStats& tell(std::span<const double> fitness) override { return esp_.tell(fitness); }
  bool credits_networks() const override { return true; }
  const GenerationStats& tell_credited(std::span<const double> fitness,
                                       std::span<const double> network_credit) override {
    return esp_.tell(fitness, network_credit);
  }
  bool has_best() const override { return esp_.has_best(); }
  double best_fitness() const override { return esp_.best_fitness(); }
  const std::vector<std::vector<double>>& best_networks() const override { return esp_.best_networks(); }
  const std::vector<int>& best_hidden() const override { return esp_.best_hidden(); }
  void rescore_best(double fitness) override { esp_.rescore_best(fitness); }

  esp::Esp& esp() { return esp_; }
  const esp::Esp& esp() const { return esp_; }

 private:
  const esp::Team& team(int t) const { return esp_.trials().at(static_cast<std::size_t>(t)); }
  esp::Esp esp_;
};

}  // namespace ihu::optimizer
