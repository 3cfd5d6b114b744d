#include "evolver_node/esp/esp.hpp"

#include <gtest/gtest.h>

#include <cmath>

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
  Esp esp(small(), 1, 3, 5);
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
        EXPECT_LE(std::fabs(esp.neuron(s, k)[static_cast<std::size_t>(g)] - best[static_cast<std::size_t>(s * 3 + g)]), 10.0 * 3);
      }
    }
  }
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

TEST(EspTest, RejectsUnusableSizes) {
  EspParams p = small();
  p.subpopulation_size = 7;
  EXPECT_THROW(Esp(p, 1, 3, 1), std::invalid_argument);
  Esp esp(small(), 1, 3, 1);
  EXPECT_THROW(esp.tell(std::vector<double>(3)), std::invalid_argument);
}

}  // namespace
}  // namespace ihu::esp
