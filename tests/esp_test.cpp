#include "evolver_node/esp/esp.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace ihu::esp {
namespace {

// A cheap task: every weight of every network should be 1.5. Fitness in (0, 1].
double closeness(const Esp& esp, const Team& team) {
  double error = 0;
  for (int n = 0; n < esp.networks(); ++n) {
    for (double w : esp.network_weights(team, n)) error += (w - 1.5) * (w - 1.5);
  }
  return 1.0 / (1.0 + error);
}

std::vector<double> evaluate(const Esp& esp) {
  std::vector<double> f;
  for (const Team& t : esp.trials()) f.push_back(closeness(esp, t));
  return f;
}

EspParams small() {
  EspParams p;
  p.hidden_units = 3;
  p.subpopulation_size = 12;
  p.stagnation = 5;
  return p;
}

TEST(EspTest, GenerationHasTenTrialsPerNeuron) {
  Esp esp(small(), 2, 4, 7);
  EXPECT_EQ(esp.trials().size(), 120u);
  for (const Team& t : esp.trials()) {
    ASSERT_EQ(t.neuron.size(), 6u);
    for (int k : t.neuron) {
      EXPECT_GE(k, 0);
      EXPECT_LT(k, 12);
    }
  }
  EXPECT_EQ(esp.network_weights(esp.trials()[0], 1).size(), 12u);
}

TEST(EspTest, ImprovesOnACheapFunction) {
  Esp esp(small(), 2, 4, 11);
  const double first = esp.tell(evaluate(esp)).best;
  double best = first;
  for (int g = 0; g < 60; ++g) best = esp.tell(evaluate(esp)).best_ever;
  EXPECT_GT(best, 0.5);
  EXPECT_GT(best, 4 * first);
}

TEST(EspTest, AFixedSeedReproducesTheExactPopulation) {
  Esp a(small(), 2, 4, 123);
  Esp b(small(), 2, 4, 123);
  Esp c(small(), 2, 4, 124);
  for (int g = 0; g < 15; ++g) {
    a.tell(evaluate(a));
    b.tell(evaluate(b));
    c.tell(evaluate(c));
  }
  bool differs_from_other_seed = false;
  for (int s = 0; s < 6; ++s) {
    for (int k = 0; k < 12; ++k) {
      ASSERT_EQ(a.neuron(s, k), b.neuron(s, k));
      differs_from_other_seed = differs_from_other_seed || a.neuron(s, k) != c.neuron(s, k);
    }
  }
  EXPECT_TRUE(differs_from_other_seed);
  EXPECT_EQ(a.best_networks(), b.best_networks());
  EXPECT_EQ(a.rng().state(), b.rng().state());
}

TEST(EspTest, StagnationTriggersABurstAroundTheBest) {
  EspParams p = small();
  p.adapt_size = false;
  Esp esp(p, 1, 3, 5);
  // a constant fitness never improves after the first generation
  const std::vector<double> flat(esp.trials().size(), 1.0);
  int bursts = 0;
  int first_burst = -1;
  for (int g = 0; g < 12; ++g) {
    if (esp.tell(flat).burst) {
      ++bursts;
      if (first_burst < 0) first_burst = g;
    }
  }
  EXPECT_EQ(first_burst, 5);  // generation 0 set the best; 5 stagnant generations later
  EXPECT_EQ(bursts, 2);       // and again 5 generations after that
  // after a burst every neuron sits near the best team's neuron (Cauchy 0.3, bounded by 10)
  const auto& best = esp.best_networks()[0];
  for (int s = 0; s < 3; ++s) {
    for (int k = 0; k < 12; ++k) {
      for (int g = 0; g < 3; ++g) {
        EXPECT_LE(std::fabs(esp.neuron(s, k)[static_cast<std::size_t>(g)] -
                            best[static_cast<std::size_t>(s * 3 + g)]),
                  10.0 * 3);
      }
    }
  }
}

// A partial burst (burst_fraction, burst_scale): each neuron is the best team's with a few of
// its weights moved, the rest exactly the centre's; the default burst moves every weight.
TEST(EspTest, APartialBurstMovesAboutItsFractionOfTheWeights) {
  auto moved_fraction = [](double fraction, double scale) {
    EspParams p = small();
    p.adapt_size = false;
    p.subpopulation_size = 40;
    p.burst_fraction = fraction;
    p.burst_scale = scale;
    Esp esp(p, 2, 10, 7);
    const std::vector<double> flat(esp.trials().size(), 1.0);
    bool burst = false;
    for (int g = 0; g < 6 && !burst; ++g) burst = esp.tell(flat).burst;
    EXPECT_TRUE(burst);
    int moved = 0, weights = 0;
    double largest = 0;
    for (int n = 0; n < 2; ++n) {
      const auto& best = esp.best_networks()[static_cast<std::size_t>(n)];
      for (int u = 0; u < 3; ++u) {
        const int s = n * 3 + u;
        for (int k = 0; k < 40; ++k) {
          const auto& neuron = esp.neuron(s, k);
          for (std::size_t g = 0; g < neuron.size(); ++g) {
            const double d =
                std::fabs(neuron[g] - best[static_cast<std::size_t>(u) * neuron.size() + g]);
            moved += d > 0 ? 1 : 0;
            largest = std::max(largest, d);
            ++weights;
          }
        }
      }
    }
    return std::pair{static_cast<double>(moved) / weights, largest};
  };
  EXPECT_EQ(moved_fraction(1, 0).first, 1.0);  // ESP: every weight
  const auto [part, largest] = moved_fraction(0.1, 0.01);
  EXPECT_GT(part, 0.07);
  EXPECT_LT(part, 0.13);
  EXPECT_LE(largest, 10.0);  // still bounded by cauchy_bound
  EXPECT_THROW(Esp(EspParams{.burst_fraction = 0}, 1, 3, 5), std::invalid_argument);
}

// ESP 2.9's test: a generation whose best is no better than the best-ever of stagnation - 1
// generations before stagnates; the queue then refills.
TEST(EspTest, QueueStagnationComparesTheGenerationBestWithTheBestEverOfFourGenerationsBefore) {
  EspParams p = small();
  p.adapt_size = false;
  p.queue_stagnation = true;
  const auto bursts_for = [&](const std::vector<double>& per_generation) {
    Esp esp(p, 1, 3, 5);
    std::vector<int> at;
    for (std::size_t g = 0; g < per_generation.size(); ++g) {
      if (esp.tell(std::vector<double>(esp.trials().size(), per_generation[g])).burst)
        at.push_back(static_cast<int>(g));
    }
    return at;
  };
  // flat: the queue is full after 5 generations, and 1 <= 1
  EXPECT_EQ(bursts_for({1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1}), (std::vector<int>{4, 9}));
  // rising every generation: never
  EXPECT_TRUE(bursts_for({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}).empty());
  // a new best at generation 5, then a generation below the best-ever of generation 2: a
  // stagnation at 6 (no new best-ever for 5 generations would wait until 10)
  EXPECT_EQ(bursts_for({1, 2, 3, 4, 5, 6, 2.5, 2.5}), (std::vector<int>{6}));
  // and the queue travels with the state
  Esp a(p, 1, 3, 5);
  for (double f : {1.0, 2.0, 3.0}) a.tell(std::vector<double>(a.trials().size(), f));
  EXPECT_EQ(a.state().performance_queue, (std::vector<double>{3, 2, 1}));
  Esp b(p, 1, 3, 99);
  b.restore(a.state());
  for (double f : {1.0, 1.0}) {
    EXPECT_EQ(a.tell(std::vector<double>(a.trials().size(), f)).burst,
              b.tell(std::vector<double>(b.trials().size(), f)).burst);
  }
  EXPECT_EQ(b.state().performance_queue, a.state().performance_queue);
}

// Fitness that never improves after the first generation; in a lesion generation, `lesioned`
// for every trial.
std::vector<double> flat_or(const Esp& esp, double lesioned) {
  return std::vector<double>(esp.trials().size(), esp.lesion_generation() ? lesioned : 1.0);
}

TEST(EspTest, SecondStagnationWithoutGainLesionsAndShrinksEveryNetwork) {
  // recurrent layout: 2 inputs + bias, one weight per hidden unit, one output weight
  const NeuronLayout layout{3, true, 1};
  Esp esp(small(), 2, layout, 5);
  ASSERT_EQ(esp.network_weights(esp.trials()[0], 0).size(), 3u * (3 + 3 + 1));
  int lesion_at = -1;
  for (int g = 0; g < 12 && lesion_at < 0; ++g) {
    if (esp.lesion_generation()) {
      lesion_at = g;
      // one trial per unit: the best team with exactly that unit left out
      ASSERT_EQ(esp.trials().size(), 6u);
      for (std::size_t t = 0; t < 6; ++t) {
        const Team& team = esp.trials()[t];
        for (std::size_t s = 0; s < 6; ++s)
          EXPECT_EQ(team.neuron[s], s == t ? Team::kLesioned : Team::kBest);
      }
      // a lesioned recurrent unit takes its incoming and outgoing weights with it
      const Team& first = esp.trials()[0];
      EXPECT_EQ(esp.team_hidden(first, 0), 2);
      EXPECT_EQ(esp.network_weights(first, 0).size(), 2u * (3 + 2 + 1));
      const GenerationStats& st = esp.tell(flat_or(esp, 1.0));  // losing any unit costs nothing
      EXPECT_TRUE(st.lesion);
      EXPECT_TRUE(st.burst);
      EXPECT_EQ(st.hidden_change, -2);
    } else {
      esp.tell(flat_or(esp, 1.0));
    }
  }
  EXPECT_EQ(lesion_at, 11);  // burst told at 5; stagnant again when 10 is told: 11 lesions
  EXPECT_EQ(esp.hidden(0), 2);
  EXPECT_EQ(esp.hidden(1), 2);
  EXPECT_EQ(esp.subpopulations(), 4);
  for (int s = 0; s < 4; ++s) EXPECT_EQ(esp.neuron(s, 0).size(), 3u + 2u + 1u);
  EXPECT_EQ(esp.trials().size(), 120u);  // back to a normal generation
  EXPECT_EQ(esp.network_weights(esp.trials()[0], 1).size(), 2u * 6u);
}

TEST(EspTest, ANetworkOfOneUnitKeepsItInItsLesionTrialAndGrows) {
  // one network of a single unit: leaving it out would send a network of no units
  EspParams p = small();
  p.hidden_units = 1;
  const NeuronLayout layout{3, true, 1};
  Esp esp(p, 1, layout, 8);
  while (!esp.lesion_generation()) esp.tell(flat_or(esp, 1.0));
  ASSERT_EQ(esp.trials().size(), 1u);
  EXPECT_EQ(esp.trials()[0].neuron[0], Team::kBest);
  EXPECT_EQ(esp.team_hidden(esp.trials()[0], 0), 1);
  // even when "leaving it out" costs nothing, its only unit is one it needs: a unit is added
  const GenerationStats& st = esp.tell(flat_or(esp, 1.0));
  EXPECT_TRUE(st.lesion);
  EXPECT_EQ(st.hidden_change, 1);
  EXPECT_EQ(esp.hidden(0), 2);
}

TEST(EspTest, ARescoreUnderANewFunctionCancelsALesionScheduledUnderTheOld) {
  const NeuronLayout layout{3, true, 1};
  Esp esp(small(), 1, layout, 8);
  while (!esp.lesion_generation()) esp.tell(flat_or(esp, 1.0));
  esp.rescore_best(0.5);  // e.g. a rule switched on after the generation that scheduled it
  EXPECT_FALSE(esp.lesion_generation());
  EXPECT_EQ(esp.trials().size(), 120u);  // a normal generation: 10 trials per neuron x 12
  // and the same after a checkpoint: the state carries the redrawn generation
  Esp copy(small(), 1, layout, 99);
  copy.restore(esp.state());
  EXPECT_FALSE(copy.lesion_generation());
  ASSERT_EQ(copy.trials().size(), esp.trials().size());
  for (std::size_t t = 0; t < esp.trials().size(); ++t)
    EXPECT_EQ(copy.trials()[t].neuron, esp.trials()[t].neuron);
}

TEST(EspTest, LesionThatHurtsAddsAUnit) {
  const NeuronLayout layout{3, true, 1};
  Esp esp(small(), 1, layout, 8);
  while (!esp.lesion_generation()) esp.tell(flat_or(esp, 0.0));
  const auto before = esp.best_networks();
  const GenerationStats& st = esp.tell(flat_or(esp, 0.5));  // every lesion below 0.9 x 1.0
  EXPECT_EQ(st.hidden_change, 1);
  EXPECT_EQ(esp.hidden(0), 4);
  for (int s = 0; s < 4; ++s) EXPECT_EQ(esp.neuron(s, 0).size(), 3u + 4u + 1u);
  // the champion is the team as it was evaluated, untouched by the change
  EXPECT_EQ(esp.best_networks(), before);
  EXPECT_EQ(esp.best_hidden(), std::vector<int>{3});
}

// Flat fitness, and lesions that say "the unit added last is worthless, every other one is
// needed": without phases ESP adds a unit, bursts around the damaged best-ever team, removes
// the unit again, and repeats that cycle around one unchanged team; with ESP 2.9's phases the
// addition does not burst, the next phase's best (with the new unit) becomes the burst centre,
// and the next lesion tests that new team.
std::string size_events(bool phases) {
  EspParams p = small();
  p.phases = phases;
  Esp esp(p, 1, NeuronLayout{3, true, 1}, 21);
  std::string events;
  for (int g = 0; g < 40; ++g) {
    std::vector<double> f(esp.trials().size(), 1.0);
    if (esp.lesion_generation()) {
      for (std::size_t t = 0; t < f.size(); ++t) {
        f[t] = esp.hidden(0) > 3 && static_cast<int>(t) == esp.hidden(0) - 1 ? 1.0 : 0.5;
      }
    }
    const GenerationStats& st = esp.tell(f);
    if (st.lesion) events += st.hidden_change > 0 ? "+" : "-";
    if (st.burst) events += "B";
    if (st.lesion || st.burst) events += " ";
  }
  return events;
}

TEST(EspTest, PhasesMoveTheBurstCentreSoNoAddRemoveCycleRepeats) {
  // stagnation 5: a burst, then a lesion and a burst at every stagnation: add / remove around
  // the same team, forever
  EXPECT_EQ(size_events(false), "B +B -B +B -B +B ");
  // phases: burst, add (no burst), a burst around the new phase's best (it gained: a new
  // phase), then that team lesioned (its new unit removed, burst), a plain burst again, ...:
  // every lesion tests a team found since the last size change
  EXPECT_EQ(size_events(true), "B + B -B B + ");
  EspParams p = small();
  p.phases = true;
  Esp a(p, 1, NeuronLayout{3, true, 1}, 21);
  for (int g = 0; g < 17; ++g)
    a.tell(std::vector<double>(a.trials().size(), a.lesion_generation() ? 0.5 : 1.0));
  // the phase state travels with the state
  Esp b(p, 1, NeuronLayout{3, true, 1}, 99);
  b.restore(a.state());
  for (int g = 0; g < 10; ++g) {
    const std::vector<double> f(a.trials().size(), a.lesion_generation() ? 0.5 : 1.0);
    const GenerationStats& sa = a.tell(f);
    const GenerationStats& sb = b.tell(f);
    EXPECT_EQ(sa.burst, sb.burst);
    EXPECT_EQ(sa.lesion, sb.lesion);
    EXPECT_EQ(sa.hidden_change, sb.hidden_change);
  }
  EXPECT_EQ(a.state().centre_neurons, b.state().centre_neurons);
  EXPECT_EQ(a.state().population, b.state().population);
}

TEST(EspTest, StateRoundTripContinuesIdenticallyAcrossSizeChanges) {
  const NeuronLayout layout{3, true, 1};
  Esp a(small(), 2, layout, 21);
  for (int g = 0; g < 11; ++g) a.tell(flat_or(a, 1.0));  // the next one is the lesion generation
  ASSERT_TRUE(a.lesion_generation());
  Esp b(small(), 2, layout, 999);
  b.restore(a.state());
  ASSERT_TRUE(b.lesion_generation());
  for (int g = 0; g < 6; ++g) {
    a.tell(flat_or(a, 1.0));
    b.tell(flat_or(b, 1.0));
  }
  EXPECT_EQ(a.state().population, b.state().population);
  EXPECT_EQ(a.state().hidden, b.state().hidden);
  EXPECT_EQ(a.rng().state(), b.rng().state());
  EspState bad = a.state();
  bad.hidden[0] += 1;
  EXPECT_THROW(b.restore(bad), std::invalid_argument);
}

// Neuron A: one trial at 10, the rest at 0 (mean <= 5, best 10); neuron B: every trial at 6.
// Returns the genes of the neuron ranked first after the generation is told.
std::vector<double> first_ranked(bool best_credit, std::vector<double>& a_genes,
                                 std::vector<double>& b_genes) {
  EspParams p = small();
  p.hidden_units = 1;
  p.subpopulation_size = 4;
  p.trials_per_neuron = 3;
  p.best_credit = best_credit;
  Esp esp(p, 1, 2, 17);
  std::vector<int> uses(4, 0);
  for (const Team& t : esp.trials()) ++uses[static_cast<std::size_t>(t.neuron[0])];
  int a = -1, b = -1;
  for (int k = 0; k < 4; ++k) {
    if (a < 0 && uses[static_cast<std::size_t>(k)] >= 2) a = k;
  }
  for (int k = 0; k < 4; ++k) {
    if (k != a && b < 0 && uses[static_cast<std::size_t>(k)] >= 1) b = k;
  }
  EXPECT_GE(a, 0);
  EXPECT_GE(b, 0);
  a_genes = esp.neuron(0, a);
  b_genes = esp.neuron(0, b);
  std::vector<double> f;
  bool a_seen = false;
  for (const Team& t : esp.trials()) {
    const int k = t.neuron[0];
    f.push_back(k == a ? (a_seen ? 0.0 : 10.0) : k == b ? 6.0 : 1.0);
    if (k == a) a_seen = true;
  }
  esp.tell(f);
  return esp.neuron(0, 0);
}

TEST(EspTest, RescoringTheBestRestartsStagnationAndKeepsTheTeam) {
  EspParams p = small();
  p.adapt_size = false;
  Esp esp(p, 1, 3, 5);
  esp.rescore_best(7);  // before any best: nothing to rescore
  EXPECT_FALSE(esp.has_best());
  const auto tell = [&](double f) { return esp.tell(std::vector<double>(esp.trials().size(), f)); };
  tell(5);
  for (int g = 0; g < 3; ++g) EXPECT_FALSE(tell(1).burst);
  const auto team = esp.best_networks();
  // the task got harder: the best team scores 2 now; 2 is a new best under it, stagnation
  // counts from the generation just told (without the rescore, the second 1.5 would burst)
  esp.rescore_best(2);
  EXPECT_EQ(esp.best_fitness(), 2);
  EXPECT_EQ(esp.best_networks(), team);
  EXPECT_EQ(esp.state().last_improvement, esp.generation() - 1);
  for (int g = 0; g < 4; ++g) EXPECT_FALSE(tell(1.5).burst) << g;
  EXPECT_TRUE(tell(1.5).burst);
  EXPECT_EQ(esp.best_fitness(), 2);
  // a better team under the new function replaces the old one
  tell(3);
  EXPECT_EQ(esp.best_fitness(), 3);
  EXPECT_NE(esp.best_networks(), team);
}

TEST(EspTest, BestCreditRanksANeuronByItsBestTrial) {
  std::vector<double> a, b;
  EXPECT_EQ(first_ranked(false, a, b), b);  // mean: B's 6 beats A's <= 5
  EXPECT_EQ(first_ranked(true, a, b), a);   // best: A's 10 beats B's 6
}

TEST(EspTest, CauchySamplesRespectTheBound) {
  Rng rng(3);
  int beyond_scale = 0;
  for (int i = 0; i < 20000; ++i) {
    const double v = rng.cauchy(0.3, 10);
    ASSERT_LE(std::fabs(v), 10.0);
    beyond_scale += std::fabs(v) > 0.3 ? 1 : 0;
  }
  // half of a Cauchy's mass lies beyond one scale
  EXPECT_NEAR(beyond_scale / 20000.0, 0.5, 0.03);
}

// Sparse connectivity: a new neuron has exactly init_connections non-zero input genes (its bias
// and output drawn as ever); generations of mutation and pruning keep every neuron sparse; a
// burst never revives an absent connection; and its bounds are checked.
TEST(EspTest, SparseNeuronsStartWithTheirConnectionsAndBurstsKeepAbsentOnesAbsent) {
  EspParams p = small();
  p.adapt_size = false;
  p.subpopulation_size = 20;
  p.init_connections = 2;
  p.prune_rate = 0.4;
  const NeuronLayout layout{11, false, 1, 10};  // 10 inputs, a bias, an output
  Esp esp(p, 2, layout, 3);
  const auto connections = [](const std::vector<double>& n) {
    return std::count_if(n.begin(), n.begin() + 10, [](double w) { return w != 0; });
  };
  for (int s = 0; s < esp.subpopulations(); ++s) {
    for (int k = 0; k < 20; ++k) {
      const auto& n = esp.neuron(s, k);
      EXPECT_EQ(connections(n), 2);
      EXPECT_NE(n[10], 0);  // the bias
      EXPECT_NE(n[11], 0);  // the output weight
    }
  }
  // a flat fitness: generations of mutation (adding connections) and pruning, then a burst
  const std::vector<double> flat(esp.trials().size(), 1.0);
  int generations = 0;
  while (!esp.tell(flat).burst) ++generations;
  EXPECT_EQ(generations, 5);
  for (int s = 0; s < esp.subpopulations(); ++s) {
    const auto& best = esp.best_networks()[static_cast<std::size_t>(s / 3)];
    const std::vector<double> centre(best.begin() + (s % 3) * 12, best.begin() + (s % 3 + 1) * 12);
    for (int k = 0; k < 20; ++k) {
      const auto& n = esp.neuron(s, k);
      EXPECT_EQ(connections(n), connections(centre)) << "subpopulation " << s << " neuron " << k;
      for (std::size_t g = 0; g < 10; ++g) {
        if (centre[g] == 0) {
          EXPECT_EQ(n[g], 0) << "a burst revived connection " << g;
        }
      }
    }
  }
  EXPECT_THROW(Esp(EspParams{.init_connections = 11}, 1, layout, 5), std::invalid_argument);
  EXPECT_THROW(Esp(EspParams{.prune_rate = 1.5}, 1, layout, 5), std::invalid_argument);
}

TEST(EspTest, RejectsUnusableSizes) {
  EspParams p = small();
  p.subpopulation_size = 7;
  EXPECT_THROW(Esp(p, 1, 3, 1), std::invalid_argument);
  Esp esp(small(), 1, 3, 1);
  EXPECT_THROW(esp.tell(std::vector<double>(3)), std::invalid_argument);
}

// Per-network credit (issue 16's per-IHU credit): with every trial's fitness the same, only the
// credit can select, and it selects only in the network it is given to; the best team and the
// statistics follow the fitness alone.
TEST(EspTest, NetworkCreditSelectsOnlyTheNeuronsOfItsNetwork) {
  EspParams p = small();
  p.adapt_size = false;
  p.stagnation = 1000;  // no burst: recombination alone
  Esp esp(p, 2, 4, 5);
  const auto error = [&](int network) {  // mean squared distance of its neurons' genes to 1.5
    double sum = 0;
    int genes = 0;
    const int first = esp.first_subpopulation(network);
    for (int s = first; s < first + esp.hidden(network); ++s) {
      for (int k = 0; k < p.subpopulation_size; ++k) {
        for (double w : esp.neuron(s, k)) {
          sum += (w - 1.5) * (w - 1.5);
          ++genes;
        }
      }
    }
    return sum / genes;
  };
  const double before0 = error(0), before1 = error(1);
  for (int g = 0; g < 40; ++g) {
    const std::vector<double> flat(esp.trials().size(), 1.0);
    std::vector<double> credit;
    for (const Team& t : esp.trials()) {
      double e = 0;
      for (double w : esp.network_weights(t, 0)) e += (w - 1.5) * (w - 1.5);
      credit.push_back(1.0 / (1.0 + e));  // network 0
      credit.push_back(0.0);              // network 1
    }
    const GenerationStats& st = esp.tell(flat, credit);
    EXPECT_EQ(st.best, 1.0);
    EXPECT_EQ(st.mean, 1.0);
  }
  EXPECT_EQ(esp.best_fitness(), 1.0);
  EXPECT_LT(error(0), 0.1 * before0);
  EXPECT_GT(error(1), 0.5 * before1);
  EXPECT_THROW(esp.tell(std::vector<double>(esp.trials().size(), 1.0), std::vector<double>(3, 0.0)),
               std::invalid_argument);
}

}  // namespace
}  // namespace ihu::esp
