#include "evolver_node/optimizer/optimizer.hpp"

#include <stdexcept>
#include <string>

namespace ihu::optimizer {

const GenerationStats& Optimizer::tell_credited(std::span<const double> fitness,
                                                std::span<const double> network_credit) {
  if (!network_credit.empty()) {
    throw std::logic_error(name() + " credits no part of a trial to a network");
  }
  return tell(fitness);
}

FlatOptimizer::FlatOptimizer(const Genome& genome) : genome_(genome) {
  if (genome.networks < 1 || genome.hidden < 1 || genome.neuron.head < 0 || genome.neuron.tail < 0 ||
      genome.unit_genes() < 1) {
    throw std::invalid_argument("a genome needs at least one network, hidden unit and gene");
  }
}

std::vector<double> FlatOptimizer::trial_weights(int t, int network) const {
  if (network < 0 || network >= genome_.networks) throw std::out_of_range("network index");
  const std::span<const double> all = trial(t);
  const auto size = static_cast<std::size_t>(genome_.network_genes());
  const auto first = all.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(network) * size);
  return {first, first + static_cast<std::ptrdiff_t>(size)};
}

void FlatOptimizer::rescore_best(double fitness) {
  if (has_best_) best_fitness_ = fitness;
}

bool FlatOptimizer::offer_best(std::span<const double> fitness, int generation) {
  std::size_t top = 0;
  for (std::size_t t = 1; t < fitness.size(); ++t) {
    if (fitness[t] > fitness[top]) top = t;
  }
  if (has_best_ && !(fitness[top] > best_fitness_)) return false;
  has_best_ = true;
  best_fitness_ = fitness[top];
  const std::span<const double> v = trial(static_cast<int>(top));
  best_.assign(v.begin(), v.end());
  last_improvement_ = generation;
  slice_best();
  return true;
}

void FlatOptimizer::restore_best(bool has_best, double fitness, std::vector<double> best, int last_improvement) {
  if (has_best && best.size() != static_cast<std::size_t>(genome_.size())) {
    throw std::invalid_argument("best society of " + std::to_string(best.size()) + " weights, expected " +
                                std::to_string(genome_.size()));
  }
  has_best_ = has_best;
  best_fitness_ = has_best ? fitness : 0;
  best_ = has_best ? std::move(best) : std::vector<double>{};
  last_improvement_ = last_improvement;
  slice_best();
}

void FlatOptimizer::slice_best() {
  best_networks_.clear();
  best_hidden_.clear();
  if (!has_best_) return;
  const auto size = static_cast<std::size_t>(genome_.network_genes());
  for (int net = 0; net < genome_.networks; ++net) {
    const auto first = best_.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(net) * size);
    best_networks_.emplace_back(first, first + static_cast<std::ptrdiff_t>(size));
    best_hidden_.push_back(genome_.hidden);
  }
}

}  // namespace ihu::optimizer
