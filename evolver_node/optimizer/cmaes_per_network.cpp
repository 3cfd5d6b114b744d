#include "evolver_node/optimizer/cmaes_per_network.hpp"

#include <sstream>
#include <stdexcept>

namespace ihu::optimizer {

CmaesPerNetwork::CmaesPerNetwork(const CmaesParams& params, const Genome& genome, uint64_t seed)
    : hidden_(genome.hidden) {
  if (params.restarts) {
    throw std::invalid_argument("CMA-ES per network: no IPOP restarts (every instance keeps one population)");
  }
  if (genome.networks < 1) throw std::invalid_argument("CMA-ES per network: no network");
  // each instance's seed from the run's: a splitmix64 step per network, so that instances
  // differ and the run is a function of its one seed
  uint64_t s = seed;
  const Genome one{1, genome.hidden, genome.neuron};
  for (int n = 0; n < genome.networks; ++n) {
    s += 0x9e3779b97f4a7c15ULL;
    uint64_t z = s;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    CmaesParams own = params;
    if (params.initial_mean.size() == static_cast<std::size_t>(genome.size())) {
      // a warm start over the whole society: each instance starts from its network's part
      const auto first = params.initial_mean.begin() + static_cast<std::ptrdiff_t>(n) * one.size();
      own.initial_mean.assign(first, first + one.size());
    }
    parts_.push_back(std::make_unique<Cmaes>(own, one, z ^ (z >> 31)));
  }
  best_hidden_.assign(parts_.size(), hidden_);
}

std::string CmaesPerNetwork::describe() const {
  std::ostringstream s;
  s << "CMA-ES per network: " << parts_.size() << " instances, each " << parts_.front()->describe();
  return s.str();
}

std::vector<double> CmaesPerNetwork::trial_weights(int trial, int network) const {
  return parts_.at(static_cast<std::size_t>(network))->trial_weights(trial, 0);
}

const GenerationStats& CmaesPerNetwork::tell_credited(std::span<const double> fitness,
                                                      std::span<const double> network_credit) {
  const std::size_t trials = static_cast<std::size_t>(trial_count());
  const std::size_t nets = parts_.size();
  if (fitness.size() != trials) {
    throw std::invalid_argument("CMA-ES per network: " + std::to_string(trials) + " fitness values expected, got " +
                                std::to_string(fitness.size()));
  }
  if (!network_credit.empty() && network_credit.size() != trials * nets) {
    throw std::invalid_argument("CMA-ES per network: " + std::to_string(trials * nets) +
                                " network credits expected, got " + std::to_string(network_credit.size()));
  }
  stats_ = GenerationStats{};
  stats_.generation = generation_;
  std::size_t top = 0;
  for (std::size_t t = 0; t < trials; ++t) {
    stats_.mean += fitness[t];
    if (fitness[t] > fitness[top]) top = t;
  }
  stats_.mean /= static_cast<double>(trials);
  stats_.best = fitness[top];
  // the best team, kept before the instances draw their next candidates
  if (!has_best_ || fitness[top] > best_fitness_) {
    has_best_ = true;
    best_fitness_ = fitness[top];
    best_networks_.clear();
    for (int n = 0; n < networks(); ++n) best_networks_.push_back(trial_weights(static_cast<int>(top), n));
  }
  stats_.best_ever = best_fitness_;
  std::vector<double> own(trials);
  for (std::size_t n = 0; n < nets; ++n) {
    for (std::size_t t = 0; t < trials; ++t)
      own[t] = fitness[t] + (network_credit.empty() ? 0.0 : network_credit[t * nets + n]);
    parts_[n]->tell(own);
  }
  ++generation_;
  return stats_;
}

CmaesPerNetworkState CmaesPerNetwork::state() const {
  CmaesPerNetworkState s;
  s.generation = generation_;
  for (const auto& p : parts_) s.parts.push_back(p->state());
  s.has_best = has_best_;
  s.best_fitness = best_fitness_;
  s.best_networks = best_networks_;
  return s;
}

void CmaesPerNetwork::restore(const CmaesPerNetworkState& s) {
  if (s.parts.size() != parts_.size()) {
    throw std::invalid_argument("CMA-ES per network: a state of " + std::to_string(s.parts.size()) +
                                " networks, the run has " + std::to_string(parts_.size()));
  }
  if (s.has_best && s.best_networks.size() != parts_.size()) {
    throw std::invalid_argument("CMA-ES per network: the best team has " + std::to_string(s.best_networks.size()) +
                                " networks, the run has " + std::to_string(parts_.size()));
  }
  for (std::size_t n = 0; n < parts_.size(); ++n) parts_[n]->restore(s.parts[n]);
  generation_ = s.generation;
  has_best_ = s.has_best;
  best_fitness_ = s.best_fitness;
  best_networks_ = s.best_networks;
}

}  // namespace ihu::optimizer
