#include "evolver_node/esp/esp.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

namespace ihu::esp {

Esp::Esp(const EspParams& params, int networks, const NeuronLayout& layout, uint64_t seed)
    : params_(params), networks_(networks), layout_(layout), rng_(seed) {
  if (networks < 1 || params.hidden_units < 1 || layout.genes(params.hidden_units) < 1 ||
      layout.head < 0 || layout.tail < 0) {
    throw std::invalid_argument("ESP needs at least one network, hidden unit and gene");
  }
  if (params.subpopulation_size < 4 || params.subpopulation_size % 2 != 0) {
    throw std::invalid_argument("ESP subpopulation size must be even and >= 4, got " +
                                std::to_string(params.subpopulation_size));
  }
  if (params.trials_per_neuron < 1 || params.stagnation < 1) {
    throw std::invalid_argument("ESP trials per neuron and stagnation must be >= 1");
  }
  if (params.min_hidden < 1 || params.max_hidden < params.min_hidden) {
    throw std::invalid_argument("ESP hidden-unit bounds must satisfy 1 <= min <= max");
  }
  if (params.init_connections < 0 || params.init_connections > layout.connection_genes() ||
      layout.connection_genes() > layout.head) {
    throw std::invalid_argument("ESP initial connections must be in [0, " +
                                std::to_string(layout.connection_genes()) + "], got " +
                                std::to_string(params.init_connections));
  }
  if (!(params.prune_rate >= 0 && params.prune_rate <= 1)) {
    throw std::invalid_argument("ESP prune rate must be in [0, 1], got " +
                                std::to_string(params.prune_rate));
  }
  if (!(params.burst_fraction > 0 && params.burst_fraction <= 1)) {
    throw std::invalid_argument("ESP burst fraction must be in (0, 1], got " +
                                std::to_string(params.burst_fraction));
  }
  hidden_.assign(static_cast<std::size_t>(networks), params.hidden_units);
  // initial weights uniform in [-r, r]
  population_.resize(static_cast<std::size_t>(networks) *
                     static_cast<std::size_t>(params.hidden_units));
  for (auto& sub : population_) {
    sub.resize(static_cast<std::size_t>(params.subpopulation_size));
    for (auto& n : sub) n = random_neuron(layout_.genes(params.hidden_units));
  }
  draw_trials();
}

std::vector<double> Esp::random_neuron(int genes) {
  std::vector<double> n(static_cast<std::size_t>(genes));
  const int connections = params_.init_connections > 0 ? layout_.connection_genes() : 0;
  for (std::size_t g = static_cast<std::size_t>(connections); g < n.size(); ++g) {
    n[g] = rng_.uniform(-params_.init_weight_range, params_.init_weight_range);
  }
  // sparse: init_connections distinct connection genes drawn, the rest 0 (a partial
  // Fisher-Yates shuffle of the connection indices picks them)
  if (connections > 0) {
    std::vector<int> index(static_cast<std::size_t>(connections));
    std::iota(index.begin(), index.end(), 0);
    for (int k = 0; k < params_.init_connections; ++k) {
      std::swap(index[static_cast<std::size_t>(k)],
                index[static_cast<std::size_t>(k + rng_.below(connections - k))]);
      n[static_cast<std::size_t>(index[static_cast<std::size_t>(k)])] =
          rng_.uniform(-params_.init_weight_range, params_.init_weight_range);
    }
  }
  return n;
}

void Esp::prune(std::vector<double>& neuron) {
  std::vector<std::size_t> connected;
  for (std::size_t g = 0; g < static_cast<std::size_t>(layout_.connection_genes()); ++g) {
    if (neuron[g] != 0) connected.push_back(g);
  }
  if (!connected.empty())
    neuron[connected[static_cast<std::size_t>(rng_.below(static_cast<int>(connected.size())))]] = 0;
}

const std::vector<double>& Esp::neuron(int s, int k) const {
  return population_.at(static_cast<std::size_t>(s)).at(static_cast<std::size_t>(k));
}

int Esp::first_subpopulation(int network) const {
  int s = 0;
  for (int n = 0; n < network; ++n) s += hidden(n);
  return s;
}

const std::vector<double>& Esp::source(int s, int k) const {
  if (k != Team::kBest) return neuron(s, k);
  return (params_.phases ? phase_neurons_ : best_neurons_).at(static_cast<std::size_t>(s));
}

void Esp::draw_trials() {
  rng_before_draw_ = rng_.state();
  trials_.clear();
  const std::size_t subpops = population_.size();
  if (lesion_next_) {
    // the best team with one unit left out, for every unit of every network; a network of
    // one unit cannot lose it (a network of no units is no network), so its trial is the
    // best team whole, and adapt_size counts that unit as one the network needs
    for (int net = 0; net < networks_; ++net) {
      for (int h = 0; h < hidden(net); ++h) {
        Team t;
        t.neuron.assign(subpops, Team::kBest);
        if (hidden(net) > 1)
          t.neuron[static_cast<std::size_t>(first_subpopulation(net) + h)] = Team::kLesioned;
        trials_.push_back(std::move(t));
      }
    }
    return;
  }
  const int count = params_.trials_per_neuron * params_.subpopulation_size;
  trials_.assign(static_cast<std::size_t>(count), Team{});
  for (Team& t : trials_) {
    t.neuron.resize(subpops);
    for (int& k : t.neuron) k = rng_.below(params_.subpopulation_size);
  }
}

int Esp::team_hidden(const Team& team, int network) const {
  const int first = first_subpopulation(network);
  int present = 0;
  for (int h = 0; h < hidden(network); ++h)
    present += team.neuron[static_cast<std::size_t>(first + h)] != Team::kLesioned;
  return present;
}

std::vector<double> Esp::network_weights(const Team& team, int network) const {
  const int first = first_subpopulation(network);
  const int units = hidden(network);
  std::vector<double> w;
  w.reserve(static_cast<std::size_t>(units) * static_cast<std::size_t>(genes(network)));
  for (int h = 0; h < units; ++h) {
    const int k = team.neuron[static_cast<std::size_t>(first + h)];
    if (k == Team::kLesioned) continue;
    const auto& n = source(first + h, k);
    for (int g = 0; g < static_cast<int>(n.size()); ++g) {
      // a recurrent neuron drops the weight from a lesioned unit
      if (layout_.recurrent && g >= layout_.head && g < layout_.head + units &&
          team.neuron[static_cast<std::size_t>(first + g - layout_.head)] == Team::kLesioned) {
        continue;
      }
      w.push_back(n[static_cast<std::size_t>(g)]);
    }
  }
  return w;
}

const GenerationStats& Esp::tell(std::span<const double> fitness,
                                 std::span<const double> network_credit) {
  if (fitness.size() != trials_.size()) {
    throw std::invalid_argument("ESP tell: " + std::to_string(trials_.size()) +
                                " fitness values expected, got " + std::to_string(fitness.size()));
  }
  const std::size_t nets = static_cast<std::size_t>(networks_);
  if (!network_credit.empty() && network_credit.size() != trials_.size() * nets) {
    throw std::invalid_argument("ESP tell: " + std::to_string(trials_.size() * nets) +
                                " network credits expected, got " +
                                std::to_string(network_credit.size()));
  }
  stats_ = GenerationStats{};
  stats_.generation = generation_;
  std::size_t best_trial = 0;
  for (std::size_t t = 0; t < trials_.size(); ++t) {
    stats_.mean += fitness[t];
    if (fitness[t] > fitness[best_trial]) best_trial = t;
  }
  stats_.mean /= static_cast<double>(trials_.size());
  stats_.best = fitness[best_trial];

  if (lesion_next_) {
    // a lesion generation: change the networks' sizes around the lesioned team, then burst
    stats_.lesion = true;
    stats_.best_ever = best_fitness_;
    const int removed = adapt_size(fitness);
    if (params_.phases) {
      // ESP 2.9: the resized phase best is the centre; only a removal bursts (an addition
      // leaves the population to recombine), and a new phase starts either way
      centre_neurons_ = phase_neurons_;
      has_centre_ = true;
      phase_has_best_ = false;
      phase_gain_ = false;
      performance_queue_.clear();
    } else {
      has_burst_ = true;
      burst_best_ = best_fitness_;
    }
    if (!params_.phases || removed > 0) {
      burst();  // a unit added just now keeps its fresh random subpopulation
      stats_.burst = true;
    }
    fresh_.clear();
    lesion_next_ = false;
    last_improvement_ = generation_;
    ++generation_;
    draw_trials();
    return stats_;
  }

  // credit every trial's fitness to its neurons
  const std::size_t n = static_cast<std::size_t>(params_.subpopulation_size);
  const std::size_t subpops = population_.size();
  std::vector<std::vector<double>> sum(subpops, std::vector<double>(n, 0.0));
  std::vector<std::vector<int>> count(subpops, std::vector<int>(n, 0));
  std::vector<std::size_t> network_of(subpops);
  for (int net = 0; net < networks_; ++net) {
    for (int h = 0; h < hidden(net); ++h)
      network_of[static_cast<std::size_t>(first_subpopulation(net) + h)] = static_cast<std::size_t>(net);
  }
  for (std::size_t t = 0; t < trials_.size(); ++t) {
    for (std::size_t s = 0; s < subpops; ++s) {
      const auto k = static_cast<std::size_t>(trials_[t].neuron[s]);
      const double credit =
          fitness[t] + (network_credit.empty() ? 0.0 : network_credit[t * nets + network_of[s]]);
      if (!params_.best_credit) {
        sum[s][k] += credit;
      } else if (count[s][k] == 0 || credit > sum[s][k]) {
        sum[s][k] = credit;
      }
      ++count[s][k];
    }
  }
  if (!has_best_ || stats_.best > best_fitness_) {
    has_best_ = true;
    best_fitness_ = stats_.best;
    last_improvement_ = generation_;
    const Team& team = trials_[best_trial];
    best_neurons_.resize(subpops);
    for (std::size_t s = 0; s < subpops; ++s)
      best_neurons_[s] = population_[s][static_cast<std::size_t>(team.neuron[s])];
    best_networks_.resize(static_cast<std::size_t>(networks_));
    for (int net = 0; net < networks_; ++net)
      best_networks_[static_cast<std::size_t>(net)] = network_weights(team, net);
    best_hidden_ = hidden_;
  }
  stats_.best_ever = best_fitness_;
  if (params_.phases && (!phase_has_best_ || stats_.best > phase_best_fitness_)) {
    phase_has_best_ = true;
    phase_best_fitness_ = stats_.best;
    phase_gain_ = true;
    last_improvement_ = generation_;  // stagnation is counted on the phase best
    const Team& team = trials_[best_trial];
    phase_neurons_.resize(subpops);
    for (std::size_t s = 0; s < subpops; ++s)
      phase_neurons_[s] = population_[s][static_cast<std::size_t>(team.neuron[s])];
  }

  bool stagnant = false;
  if (params_.queue_stagnation) {
    performance_queue_.insert(performance_queue_.begin(),
                              params_.phases ? phase_best_fitness_ : best_fitness_);
    const auto depth = static_cast<std::size_t>(params_.stagnation);
    if (performance_queue_.size() > depth) performance_queue_.resize(depth);
    stagnant = performance_queue_.size() >= depth && !(stats_.best > performance_queue_[depth - 1]);
    if (stagnant) performance_queue_.clear();
  } else {
    stagnant = generation_ - last_improvement_ >= params_.stagnation;
  }
  if (stagnant && params_.phases) {
    last_improvement_ = generation_;
    if (params_.adapt_size && has_centre_ && !phase_gain_) {
      lesion_next_ = true;  // the phase gained nothing since its burst: resize around its best
    } else {
      centre_neurons_ = phase_neurons_;
      has_centre_ = true;
      phase_gain_ = false;
      burst();
      stats_.burst = true;
    }
  } else if (stagnant) {
    last_improvement_ = generation_;
    if (params_.adapt_size && has_burst_ && !(best_fitness_ > burst_best_)) {
      // stagnant again with no gain since the last burst: test the best team's units next
      lesion_next_ = true;
    } else {
      burst();
      stats_.burst = true;
      has_burst_ = true;
      burst_best_ = best_fitness_;
    }
  } else {
    for (std::size_t s = 0; s < subpops; ++s) {
      std::vector<double> f(n);
      for (std::size_t k = 0; k < n; ++k) {
        f[k] = count[s][k] == 0 ? 0.0 : params_.best_credit ? sum[s][k] : sum[s][k] / count[s][k];
      }
      recombine(static_cast<int>(s), f);
    }
  }
  ++generation_;
  draw_trials();
  return stats_;
}

int Esp::adapt_size(std::span<const double> lesion_fitness) {
  // trial s left out subpopulation s; decide network by network, from the last network back
  // so that removing a unit does not move the subpopulations still to be decided
  const double threshold =
      params_.lesion_threshold * (params_.phases ? phase_best_fitness_ : best_fitness_);
  int removed = 0;
  fresh_.assign(population_.size(), 0);
  for (int net = networks_ - 1; net >= 0; --net) {
    const int first = first_subpopulation(net);
    int best_unit = 0;
    for (int h = 1; h < hidden(net); ++h) {
      if (lesion_fitness[static_cast<std::size_t>(first + h)] >
          lesion_fitness[static_cast<std::size_t>(first + best_unit)]) {
        best_unit = h;
      }
    }
    const bool dispensable =
        hidden(net) > 1 && lesion_fitness[static_cast<std::size_t>(first + best_unit)] >= threshold;
    if (dispensable && hidden(net) > params_.min_hidden) {
      remove_unit(net, best_unit);
      --stats_.hidden_change;
      ++removed;
    } else if (hidden(net) < params_.max_hidden) {
      add_unit(net);
      ++stats_.hidden_change;
    }
  }
  return removed;
}

void Esp::remove_unit(int network, int unit) {
  const int first = first_subpopulation(network);
  const auto s = static_cast<std::size_t>(first + unit);
  population_.erase(population_.begin() + static_cast<std::ptrdiff_t>(s));
  fresh_.erase(fresh_.begin() + static_cast<std::ptrdiff_t>(s));
  best_neurons_.erase(best_neurons_.begin() + static_cast<std::ptrdiff_t>(s));
  const bool phase = params_.phases && phase_neurons_.size() > s;
  if (phase) phase_neurons_.erase(phase_neurons_.begin() + static_cast<std::ptrdiff_t>(s));
  if (layout_.recurrent) {
    // every remaining neuron of the network loses its weight from the removed unit
    const auto g = static_cast<std::ptrdiff_t>(layout_.head + unit);
    for (int h = 0; h < hidden(network) - 1; ++h) {
      const auto sh = static_cast<std::size_t>(first + h);
      for (auto& n : population_[sh]) n.erase(n.begin() + g);
      best_neurons_[sh].erase(best_neurons_[sh].begin() + g);
      if (phase) phase_neurons_[sh].erase(phase_neurons_[sh].begin() + g);
    }
  }
  --hidden_[static_cast<std::size_t>(network)];
}

void Esp::add_unit(int network) {
  const int first = first_subpopulation(network);
  const int units = hidden(network);
  if (layout_.recurrent) {
    // every neuron of the network gains a weight from the new unit, drawn like an initial one
    const auto g = static_cast<std::ptrdiff_t>(layout_.head + units);
    for (int h = 0; h < units; ++h) {
      const auto sh = static_cast<std::size_t>(first + h);
      for (auto& n : population_[sh]) {
        n.insert(n.begin() + g,
                 rng_.uniform(-params_.init_weight_range, params_.init_weight_range));
      }
      best_neurons_[sh].insert(best_neurons_[sh].begin() + g,
                               rng_.uniform(-params_.init_weight_range, params_.init_weight_range));
      // phases: the phase best keeps behaving as before, its new connection is 0
      if (params_.phases) phase_neurons_[sh].insert(phase_neurons_[sh].begin() + g, 0.0);
    }
  }
  ++hidden_[static_cast<std::size_t>(network)];
  std::vector<std::vector<double>> sub(static_cast<std::size_t>(params_.subpopulation_size));
  for (auto& n : sub) n = random_neuron(genes(network));
  const auto at = static_cast<std::ptrdiff_t>(first + units);
  // phases: the phase best gains a unit of zero weights (silent: it changes nothing)
  if (params_.phases)
    phase_neurons_.insert(phase_neurons_.begin() + at,
                          std::vector<double>(sub.front().size(), 0.0));
  best_neurons_.insert(best_neurons_.begin() + at, sub.front());
  population_.insert(population_.begin() + at, std::move(sub));
  fresh_.insert(fresh_.begin() + at, 1);
}

void Esp::recombine(int s, std::vector<double>& fitness) {
  auto& sub = population_[static_cast<std::size_t>(s)];
  const int n = params_.subpopulation_size;
  const int genes = static_cast<int>(sub.front().size());
  // rank by fitness, best first; ties keep the earlier neuron first
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&fitness](int a, int b) {
    return fitness[static_cast<std::size_t>(a)] > fitness[static_cast<std::size_t>(b)];
  });
  std::vector<std::vector<double>> ranked(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r)
    ranked[static_cast<std::size_t>(r)] =
        std::move(sub[static_cast<std::size_t>(order[static_cast<std::size_t>(r)])]);
  sub = std::move(ranked);

  // top quarter: one-point crossover with a better-ranked mate; children replace the bottom
  const int quarter = n / 4;
  for (int i = 0; i < quarter; ++i) {
    const int mate = i == 0 ? rng_.below(quarter) : rng_.below(i);
    const int locus = genes > 1 ? 1 + rng_.below(genes - 1) : 0;  // both parents contribute
    const auto& a = sub[static_cast<std::size_t>(i)];
    const auto& b = sub[static_cast<std::size_t>(mate)];
    std::vector<double> c1(a.begin(), a.begin() + locus);
    c1.insert(c1.end(), b.begin() + locus, b.end());
    std::vector<double> c2(b.begin(), b.begin() + locus);
    c2.insert(c2.end(), a.begin() + locus, a.end());
    sub[static_cast<std::size_t>(n - 1 - 2 * i)] = std::move(c1);
    sub[static_cast<std::size_t>(n - 2 - 2 * i)] = std::move(c2);
  }
  // bottom half: Cauchy noise on one weight, with probability mutation_rate (on a sparse
  // neuron's zero connection: a new connection); then, with probability prune_rate, one
  // connection pruned
  for (int k = n / 2; k < n; ++k) {
    auto& g = sub[static_cast<std::size_t>(k)];
    if (rng_.uniform() < params_.mutation_rate) {
      g[static_cast<std::size_t>(rng_.below(genes))] +=
          rng_.cauchy(params_.cauchy_scale, params_.cauchy_bound);
    }
    if (params_.prune_rate > 0 && rng_.uniform() < params_.prune_rate) prune(g);
  }
}

void Esp::burst() {
  // delta coding: every neuron becomes the centre team's neuron plus Cauchy noise on every
  // weight; the centre is the best-ever team, or with phases the last phase best
  const auto& centre = params_.phases ? centre_neurons_ : best_neurons_;
  for (std::size_t s = 0; s < population_.size(); ++s) {
    if (s < fresh_.size() && fresh_[s]) continue;
    const double scale = params_.burst_scale > 0 ? params_.burst_scale : params_.cauchy_scale;
    // sparse: the centre's absent connections stay absent
    const std::size_t connections =
        params_.init_connections > 0 ? static_cast<std::size_t>(layout_.connection_genes()) : 0;
    for (auto& neuron : population_[s]) {
      neuron = centre[s];
      for (std::size_t k = 0; k < neuron.size(); ++k) {
        double& g = neuron[k];
        if (k < connections && g == 0) continue;
        // with every weight perturbed (ESP) no uniform draw, so the sequence is ESP's
        if (params_.burst_fraction >= 1 || rng_.uniform() < params_.burst_fraction) {
          g += rng_.cauchy(scale, params_.cauchy_bound);
        }
      }
    }
  }
}

void Esp::rescore_best(double fitness) {
  if (!has_best_) return;
  best_fitness_ = fitness;
  last_improvement_ = generation_ - 1;  // as if the generation just told had found it
  has_burst_ = false;
  burst_best_ = 0;
  performance_queue_.clear();
  if (params_.phases) {  // a new phase under the new function
    phase_has_best_ = false;
    phase_gain_ = false;
    has_centre_ = false;
  }
  if (lesion_next_) {  // scheduled under the old function: a normal generation instead
    lesion_next_ = false;
    draw_trials();
  }
}

EspState Esp::state() const {
  EspState s;
  s.generation = generation_;
  s.rng_before_draw = rng_before_draw_;
  s.hidden = hidden_;
  s.population = population_;
  s.has_best = has_best_;
  s.best_fitness = best_fitness_;
  s.best_neurons = best_neurons_;
  s.best_networks = best_networks_;
  s.best_hidden = best_hidden_;
  s.last_improvement = last_improvement_;
  s.has_burst = has_burst_;
  s.burst_best = burst_best_;
  s.lesion_next = lesion_next_;
  s.performance_queue = performance_queue_;
  s.phase_has_best = phase_has_best_;
  s.phase_best_fitness = phase_best_fitness_;
  s.phase_neurons = phase_neurons_;
  s.phase_gain = phase_gain_;
  s.has_centre = has_centre_;
  s.centre_neurons = centre_neurons_;
  return s;
}

void Esp::restore(const EspState& s) {
  const auto shape_error = [](const std::string& what) {
    throw std::invalid_argument("ESP state does not fit this run: " + what);
  };
  if (s.generation < 0 || s.last_improvement < 0 || s.last_improvement > s.generation) {
    shape_error("generation " + std::to_string(s.generation) + ", last improvement " +
                std::to_string(s.last_improvement));
  }
  if (s.hidden.size() != static_cast<std::size_t>(networks_)) {
    shape_error(std::to_string(s.hidden.size()) + " networks, expected " +
                std::to_string(networks_));
  }
  std::size_t subpops = 0;
  for (int h : s.hidden) {
    if (h < 1) shape_error("a network of " + std::to_string(h) + " hidden units");
    subpops += static_cast<std::size_t>(h);
  }
  if (s.population.size() != subpops) {
    shape_error(std::to_string(s.population.size()) + " subpopulations, expected " +
                std::to_string(subpops));
  }
  std::size_t sp = 0;
  for (std::size_t net = 0; net < s.hidden.size(); ++net) {
    const auto genes = static_cast<std::size_t>(layout_.genes(s.hidden[net]));
    for (int h = 0; h < s.hidden[net]; ++h, ++sp) {
      if (s.population[sp].size() != static_cast<std::size_t>(params_.subpopulation_size)) {
        shape_error("a subpopulation of " + std::to_string(s.population[sp].size()) +
                    " neurons, expected " + std::to_string(params_.subpopulation_size));
      }
      for (const auto& n : s.population[sp]) {
        if (n.size() != genes) {
          shape_error("a neuron of " + std::to_string(n.size()) + " genes, expected " +
                      std::to_string(genes));
        }
      }
    }
  }
  if (s.has_best && (s.best_neurons.size() != subpops ||
                     s.best_networks.size() != static_cast<std::size_t>(networks_) ||
                     s.best_hidden.size() != static_cast<std::size_t>(networks_))) {
    shape_error("best team of " + std::to_string(s.best_neurons.size()) + " neurons / " +
                std::to_string(s.best_networks.size()) + " networks");
  }
  for (int h : s.hidden) {
    if (h > params_.max_hidden) shape_error("a network of " + std::to_string(h) + " hidden units");
  }
  if (s.lesion_next && !s.has_best) shape_error("lesion trials without a best team");
  // every per-subpopulation neuron list (best team, phase best, burst centre) has the genes
  // of its network, as the population does
  const auto check_genes = [&](const std::vector<std::vector<double>>& neurons, const char* what) {
    std::size_t at = 0;
    for (std::size_t net = 0; net < s.hidden.size(); ++net) {
      const auto genes = static_cast<std::size_t>(layout_.genes(s.hidden[net]));
      for (int h = 0; h < s.hidden[net]; ++h, ++at) {
        if (neurons[at].size() != genes) {
          shape_error(std::string(what) + " neuron of " + std::to_string(neurons[at].size()) +
                      " genes, expected " + std::to_string(genes));
        }
      }
    }
  };
  if (s.has_best) {
    check_genes(s.best_neurons, "a best-team");
    for (std::size_t net = 0; net < s.best_hidden.size(); ++net) {
      const NeuronLayout& l = layout_;
      const int h = s.best_hidden[net];
      if (h < 1 || h > params_.max_hidden ||
          s.best_networks[net].size() !=
              static_cast<std::size_t>(h) * static_cast<std::size_t>(l.genes(h))) {
        shape_error("a best network of " + std::to_string(s.best_networks[net].size()) +
                    " weights and " + std::to_string(h) + " hidden units");
      }
    }
  }
  if (params_.phases && ((s.phase_has_best && s.phase_neurons.size() != subpops) ||
                         (s.has_centre && s.centre_neurons.size() != subpops))) {
    shape_error("phase best of " + std::to_string(s.phase_neurons.size()) + " / centre of " +
                std::to_string(s.centre_neurons.size()) + " neurons");
  }
  if (params_.phases && s.phase_has_best) check_genes(s.phase_neurons, "a phase-best");
  if (params_.phases && s.has_centre) check_genes(s.centre_neurons, "a burst-centre");
  generation_ = s.generation;
  hidden_ = s.hidden;
  population_ = s.population;
  has_best_ = s.has_best;
  best_fitness_ = s.best_fitness;
  best_neurons_ = s.best_neurons;
  best_networks_ = s.best_networks;
  best_hidden_ = s.best_hidden;
  last_improvement_ = s.last_improvement;
  has_burst_ = s.has_burst;
  burst_best_ = s.burst_best;
  lesion_next_ = s.lesion_next;
  performance_queue_ = s.performance_queue;
  phase_has_best_ = s.phase_has_best;
  phase_best_fitness_ = s.phase_best_fitness;
  phase_neurons_ = s.phase_neurons;
  phase_gain_ = s.phase_gain;
  has_centre_ = s.has_centre;
  centre_neurons_ = s.centre_neurons;
  rng_.set_state(s.rng_before_draw);
  draw_trials();
}

}  // namespace ihu::esp
