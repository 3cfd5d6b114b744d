#pragma once
// ESP, Enforced Sub-Populations (Gomez & Miikkulainen 1997, 1999), as an ask/tell optimiser
// with no DDS, no Bullet and no robot words (shared/reference/esp.md).
//
// `networks` networks are evolved together, each starting with `hidden_units` hidden units:
// one subpopulation of `subpopulation_size` neurons per hidden unit of every network. A trial
// takes one neuron from every subpopulation; its fitness (higher is better) is credited to
// each of them.
//
//   Esp esp(params, networks, layout, seed);
//   for (;;) { for (const Team& t : esp.trials()) ...evaluate...; esp.tell(fitness); }
//
// Stagnation (no new best for `stagnation` generations) first triggers a burst mutation
// (delta coding around the best team). If it happens again with no gain since that burst and
// `adapt_size` is on, the next generation is a *lesion generation*: its trials are the best
// team with one hidden unit removed, one trial per unit of every network. Told their fitness,
// ESP removes from each network the unit whose loss hurts least if the team still scores at
// least `lesion_threshold` x the best fitness, or else adds a hidden unit (a new random
// subpopulation) to that network; then it bursts around the best team.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "evolver_node/esp/rng.hpp"

namespace ihu::esp {

struct EspParams {
  int hidden_units = 8;
  int subpopulation_size = 40;
  double mutation_rate = 0.4;
  int stagnation = 20;
  int trials_per_neuron = 10;
  double init_weight_range = 6;
  double cauchy_scale = 0.3;
  double cauchy_bound = 10;
  // A burst adds Cauchy(burst_scale; <= 0: cauchy_scale) noise to each weight with
  // probability burst_fraction (1: every weight, as ESP).
  double burst_scale = 0;
  double burst_fraction = 1;
  bool adapt_size = true;
  double lesion_threshold = 0.9;
  int min_hidden = 1;
  int max_hidden = 64;
  // Neuron fitness: the mean of its trials (ESP 2.9), or the best of them (the later
  // neuroevolution framework's BEST_FITNESS credit).
  bool best_credit = false;
  // When a run stagnates: no new best-ever for `stagnation` generations (the default), or
  // ESP 2.9's performance queue: the best-ever is queued every generation, and a generation
  // whose best is no better than the queue's entry of `stagnation` - 1 generations before
  // stagnates (the queue is emptied after each stagnation, so it refills first).
  bool queue_stagnation = false;
  // ESP 2.9's phases (Esp.java handleStagnation): the burst centre is the best team of the
  // current phase, not the best ever. A stagnation bursts around the phase best, unless the
  // phase has gained nothing since the last burst: then (adapt_size) the phase best is
  // lesioned, units are removed or added, and a new phase starts (a removal bursts around the
  // smaller team; an addition does not burst, and the new unit has zero weights in the
  // centre). Stagnation is then counted on the phase best. Without phases the best-ever team
  // is both the centre and the lesioned team, which can repeat one add / remove cycle around
  // an unchanged team forever (docs/esp.md).
  bool phases = false;
  // Sparse connectivity (issue 16, docs/stand_up.md "What a standing society needs"): > 0, a new
  // neuron has this many of its connection genes (NeuronLayout::connections) drawn and the rest
  // exactly 0 (its bias, recurrent and output genes are drawn as ever); a burst perturbs only
  // the centre's non-zero connections (and every other gene), so zeros stay 0. 0: dense (ESP).
  int init_connections = 0;
  // Per offspring of the bottom half, after its mutation: with this probability one of its
  // non-zero connection genes, drawn at random, becomes 0 (a connection pruned). 0: none.
  double prune_rate = 0;
};

// The genes of one neuron: `head` fixed weights (inputs and bias), then, for recurrent
// networks, one weight per hidden unit of its network (which grows and shrinks with it), then
// `tail` fixed weights (the output).
struct NeuronLayout {
  int head = 0;
  bool recurrent = false;
  int tail = 0;
  // The first `connections` genes of the head are input connections (the rest of the head,
  // e.g. a bias, is not); -1: the whole head. Only sparse connectivity reads it.
  int connections = -1;
  int genes(int hidden) const { return head + (recurrent ? hidden : 0) + tail; }
  int connection_genes() const { return connections < 0 ? head : connections; }
};

// One trial: the chosen neuron of every subpopulation, or kBest (the best team's neuron) or
// kLesioned (the unit left out) in a lesion generation.
struct Team {
  static constexpr int kBest = -1;
  static constexpr int kLesioned = -2;
  std::vector<int> neuron;
};

enum class Event : int { kNone = 0, kBurst = 1, kLesion = 2 };

struct GenerationStats {
  int generation = 0;  // 0-based index of the generation just told
  double best = 0;     // best trial of the generation
  double mean = 0;     // mean over its trials
  double best_ever = 0;
  bool burst = false;     // a burst mutation replaced recombination
  bool lesion = false;    // a lesion generation: its trials tested the best team's units
  int hidden_change = 0;  // units added minus units removed, over all networks
};

// Everything needed to continue a run bit-identically from a generation boundary (the
// evolver's checkpoints). The current trials are not stored: they are redrawn from
// `rng_before_draw` (and `lesion_next`).
struct EspState {
  int generation = 0;
  std::array<uint64_t, 4> rng_before_draw{};
  std::vector<int> hidden;                                   // per network
  std::vector<std::vector<std::vector<double>>> population;  // [subpopulation][neuron][gene]
  bool has_best = false;
  double best_fitness = 0;
  std::vector<std::vector<double>> best_neurons;   // per subpopulation (burst centre)
  std::vector<std::vector<double>> best_networks;  // per network, as evaluated
  std::vector<int> best_hidden;                    // per network, as evaluated
  int last_improvement = 0;
  bool has_burst = false;
  double burst_best = 0;                  // best fitness when the last burst happened
  bool lesion_next = false;               // the current trials are lesion trials
  std::vector<double> performance_queue;  // queue_stagnation: newest first
  // phases
  bool phase_has_best = false;
  double phase_best_fitness = 0;
  std::vector<std::vector<double>> phase_neurons;  // per subpopulation: the phase's best team
  bool phase_gain = false;                         // the phase best improved since the last burst
  bool has_centre = false;
  std::vector<std::vector<double>> centre_neurons;  // per subpopulation: the last burst's centre
};

class Esp {
 public:
  // Throws std::invalid_argument for sizes ESP cannot work with.
  Esp(const EspParams& params, int networks, const NeuronLayout& layout, uint64_t seed);
  // Feed-forward shorthand: `genes_per_neuron` fixed genes.
  Esp(const EspParams& params, int networks, int genes_per_neuron, uint64_t seed)
      : Esp(params, networks, NeuronLayout{genes_per_neuron, false, 0}, seed) {}

  int networks() const { return networks_; }
  // Hidden units of a network now (they change with size adaptation).
  int hidden(int network) const { return hidden_[static_cast<std::size_t>(network)]; }
  int generation() const { return generation_; }  // generations told so far
  const EspParams& params() const { return params_; }
  const NeuronLayout& layout() const { return layout_; }
  int subpopulations() const { return static_cast<int>(population_.size()); }

  // The trials of the current generation (trials_per_neuron * subpopulation_size of them, or
  // one per hidden unit in a lesion generation).
  const std::vector<Team>& trials() const { return trials_; }
  bool lesion_generation() const { return lesion_next_; }
  // Weights of `network` in a team: its present hidden neurons' genes, unit after unit (a
  // recurrent neuron without the weights from lesioned units).
  std::vector<double> network_weights(const Team& team, int network) const;
  // Hidden units of `network` in a team (fewer than hidden(network) when one is lesioned).
  int team_hidden(const Team& team, int network) const;

  // One fitness per trial, in trial order; ends the generation and draws the next trials.
  // `network_credit`, empty or one value per trial and network (trial t, network n at
  // t * networks() + n), is added to trial t's fitness where it is credited to network n's
  // neurons (issue 16's per-IHU credit, docs/stand_up.md); the best team, stagnation and the
  // statistics follow `fitness` alone. A lesion generation ignores it.
  const GenerationStats& tell(std::span<const double> fitness,
                              std::span<const double> network_credit = {});

  double best_fitness() const { return best_fitness_; }
  bool has_best() const { return has_best_; }
  // The fitness function changed between generations (incremental evolution: a rule switched
  // on) and the best team, evaluated again, scores `fitness` under it. The team stays the
  // burst centre; stagnation counts afresh from the generation just told, and the next stagnation
  // bursts (no lesion before a burst under the new function). No-op before the first best.
  void rescore_best(double fitness);
  // The best team ever evaluated, as weights per network, and its hidden units per network.
  const std::vector<std::vector<double>>& best_networks() const { return best_networks_; }
  const std::vector<int>& best_hidden() const { return best_hidden_; }

  // The population, for tests and checkpoints: subpopulation s, neuron k, genes.
  const std::vector<double>& neuron(int s, int k) const;
  // First subpopulation of a network (its units are consecutive).
  int first_subpopulation(int network) const;
  const Rng& rng() const { return rng_; }

  EspState state() const;
  // Continues from `state`; throws std::invalid_argument if its shape is not this Esp's.
  void restore(const EspState& state);

 private:
  void draw_trials();
  void recombine(int s, std::vector<double>& fitness);
  void burst();
  int adapt_size(std::span<const double> lesion_fitness);  // returns the units removed
  void remove_unit(int network, int unit);
  void add_unit(int network);
  int genes(int network) const { return layout_.genes(hidden(network)); }
  std::vector<double> random_neuron(int genes);
  void prune(std::vector<double>& neuron);  // one non-zero connection gene, drawn, to 0
  const std::vector<double>& source(int s, int k) const;

  EspParams params_;
  int networks_;
  NeuronLayout layout_;
  Rng rng_;
  std::array<uint64_t, 4> rng_before_draw_{};
  std::vector<int> hidden_;  // per network
  // population_[s][k] = genes of neuron k of subpopulation s; a network's units are
  // consecutive subpopulations
  std::vector<std::vector<std::vector<double>>> population_;
  std::vector<Team> trials_;
  int generation_ = 0;

  bool has_best_ = false;
  double best_fitness_ = 0;
  std::vector<std::vector<double>> best_neurons_;   // per subpopulation (burst centre)
  std::vector<std::vector<double>> best_networks_;  // per network, as evaluated
  std::vector<int> best_hidden_;
  int last_improvement_ = 0;
  bool has_burst_ = false;
  double burst_best_ = 0;
  std::vector<double> performance_queue_;  // newest first
  bool phase_has_best_ = false;
  double phase_best_fitness_ = 0;
  std::vector<std::vector<double>> phase_neurons_;
  bool phase_gain_ = false;
  bool has_centre_ = false;
  std::vector<std::vector<double>> centre_neurons_;
  bool lesion_next_ = false;
  std::vector<char> fresh_;  // during a size change: subpopulations added just now
  GenerationStats stats_;
};

}  // namespace ihu::esp
