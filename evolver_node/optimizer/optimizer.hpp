#pragma once
// The ask/tell face every neuroevolution optimiser of the project shows the evolver and the
// pole benchmark: ESP (evolver_node/esp), CoSyNE and CMA-ES (this folder). No DDS, no Bullet,
// no robot words; seeds are explicit and every random draw comes from one esp::Rng, so a run is
// a function of its parameters and its seed.
//
//   std::unique_ptr<Optimizer> o = ...;
//   for (;;) { for (int t = 0; t < o->trial_count(); ++t) ...evaluate o->trial_weights(t, net)...;
//              o->tell(fitness); }
//
// Fitness is maximised. A trial is one candidate society: a weight vector per network, in the
// order of docs/network.md (hidden unit after hidden unit: a unit's input and bias weights,
// its recurrent weights if the network is recurrent, its output weight).

#include <memory>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "evolver_node/esp/esp.hpp"

namespace ihu::optimizer {

using esp::GenerationStats;
using esp::NeuronLayout;

// The weights of `networks` networks of `hidden` hidden units each, every unit's genes laid
// out by `neuron`: network after network, unit after unit. The optimisers that search one
// flat vector (CoSyNE, CMA-ES) search this one; their networks do not change size.
struct Genome {
  int networks = 1;
  int hidden = 1;
  NeuronLayout neuron;
  int unit_genes() const { return neuron.genes(hidden); }
  int network_genes() const { return hidden * unit_genes(); }
  int size() const { return networks * network_genes(); }
  // n free parameters, for tests on plain functions
  static Genome flat(int n) { return Genome{1, 1, NeuronLayout{n, false, 0}}; }
};

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  virtual std::string name() const = 0;  // "esp", "cosyne", "cmaes"
  // One line for a run's log: the algorithm and the settings that shape it.
  virtual std::string describe() const = 0;
  virtual int networks() const = 0;
  virtual int generation() const = 0;  // generations told so far

  // The current generation's trials.
  virtual int trial_count() const = 0;
  virtual int trial_hidden(int trial, int network) const = 0;
  virtual std::vector<double> trial_weights(int trial, int network) const = 0;
  // A generation whose trials test the best team rather than search (ESP's lesion
  // generations); its fitness is told as any other.
  virtual bool testing_generation() const { return false; }

  // One fitness per trial, in trial order; ends the generation and draws the next trials.
  virtual const GenerationStats& tell(std::span<const double> fitness) = 0;
  // Whether the optimiser credits parts of a trial to each network (ESP's neurons), so that
  // tell_credited means something.
  virtual bool credits_networks() const { return false; }
  // tell, with `network_credit[t * networks() + n]` added to trial t's fitness where it is
  // credited to network n's parts (esp::Esp::tell). Throws std::logic_error where
  // credits_networks() is false and the credit is not empty.
  virtual const GenerationStats& tell_credited(std::span<const double> fitness,
                                               std::span<const double> network_credit);

  virtual bool has_best() const = 0;
  virtual double best_fitness() const = 0;
  // The best society ever evaluated, as weights per network, and its hidden units per network.
  virtual const std::vector<std::vector<double>>& best_networks() const = 0;
  virtual const std::vector<int>& best_hidden() const = 0;
  // The fitness function changed between generations (a rule switched on) and the best
  // society, evaluated again, scores `fitness` under it. No-op before the first best.
  virtual void rescore_best(double fitness) = 0;
};

// An optimiser that searches one flat vector of a fixed Genome: the slices it hands out and
// the best society kept as weights per network.
class FlatOptimizer : public Optimizer {
 public:
  explicit FlatOptimizer(const Genome& genome);
  const Genome& genome() const { return genome_; }
  int networks() const override { return genome_.networks; }
  int trial_hidden(int, int) const override { return genome_.hidden; }
  std::vector<double> trial_weights(int trial, int network) const override;
  // The flat vector of a trial.
  virtual std::span<const double> trial(int trial) const = 0;

  bool has_best() const override { return has_best_; }
  double best_fitness() const override { return best_fitness_; }
  const std::vector<std::vector<double>>& best_networks() const override { return best_networks_; }
  const std::vector<int>& best_hidden() const override { return best_hidden_; }
  void rescore_best(double fitness) override;
  // The best flat vector (empty before the first best).
  const std::vector<double>& best() const { return best_; }
  int last_improvement() const { return last_improvement_; }

 protected:
  // Keeps the best of a told generation (`generation`: its 0-based index); returns whether it
  // is a new best-ever. Ties keep the older best.
  bool offer_best(std::span<const double> fitness, int generation);
  // Checkpoint support for the subclasses.
  void restore_best(bool has_best, double fitness, std::vector<double> best, int last_improvement);

 private:
  void slice_best();

  Genome genome_;
  bool has_best_ = false;
  double best_fitness_ = 0;
  std::vector<double> best_;
  std::vector<std::vector<double>> best_networks_;
  std::vector<int> best_hidden_;
  int last_improvement_ = 0;
};

}  // namespace ihu::optimizer
