// One CMA-ES per network (cooperative coevolution, issue 16): trial t is candidate t of every
// network's instance; the team's fitness and each network's credit rank its instance; the
// best team follows the fitness alone; the run is a function of its seed and resumes bit for
// bit from its state.
#include "evolver_node/optimizer/cmaes_per_network.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace ihu::optimizer {
namespace {

const Genome kGenome{3, 2, NeuronLayout{3, false, 1, 2}};  // 3 networks of 2 units of 4 genes

double distance_to(const std::vector<double>& w, double target) {
  double d = 0;
  for (double x : w) d += (x - target) * (x - target);
  return d;
}

TEST(CmaesPerNetworkTest, EachNetworkFollowsItsOwnCreditAndTheBestTeamTheFitness) {
  CmaesParams p;
  p.population = 12;
  p.initial_sigma = 0.5;
  CmaesPerNetwork cc(p, kGenome, 7);
  ASSERT_EQ(cc.networks(), 3);
  ASSERT_EQ(cc.trial_weights(0, 0).size(), 8u);
  // the fitness is flat; network n is credited for weights near n + 1: each instance can only
  // learn from its own credit
  for (int g = 0; g < 150; ++g) {
    const std::size_t trials = static_cast<std::size_t>(cc.trial_count());
    std::vector<double> fitness(trials, 1.0), credit;
    for (std::size_t t = 0; t < trials; ++t) {
      for (int n = 0; n < 3; ++n) credit.push_back(-distance_to(cc.trial_weights(static_cast<int>(t), n), n + 1));
    }
    const GenerationStats& st = cc.tell_credited(fitness, credit);
    EXPECT_EQ(st.best, 1.0);
  }
  for (int n = 0; n < 3; ++n) {
    const Eigen::VectorXd& mean = cc.part(n).mean();
    EXPECT_LT(distance_to(std::vector<double>(mean.data(), mean.data() + mean.size()), n + 1), 1e-3) << "network " << n;
  }
  EXPECT_EQ(cc.best_fitness(), 1.0);
  EXPECT_THROW(cc.tell_credited(std::vector<double>(12, 0.0), std::vector<double>(5, 0.0)), std::invalid_argument);
  CmaesParams restarting = p;
  restarting.restarts = true;
  EXPECT_THROW(CmaesPerNetwork(restarting, kGenome, 1), std::invalid_argument);
}

TEST(CmaesPerNetworkTest, ARunIsItsSeedsAndResumesBitForBit) {
  CmaesParams p;
  p.population = 8;
  const auto fitness_of = [](const CmaesPerNetwork& cc) {
    std::vector<double> f;
    for (int t = 0; t < cc.trial_count(); ++t) {
      double s = 0;
      for (int n = 0; n < cc.networks(); ++n) s -= distance_to(cc.trial_weights(t, n), 0.5);
      f.push_back(s);
    }
    return f;
  };
  CmaesPerNetwork a(p, kGenome, 3), b(p, kGenome, 3), other(p, kGenome, 4);
  EXPECT_NE(a.trial_weights(0, 0), other.trial_weights(0, 0));
  EXPECT_NE(a.trial_weights(0, 0), a.trial_weights(0, 1));  // the instances differ
  for (int g = 0; g < 10; ++g) {
    a.tell(fitness_of(a));
    b.tell(fitness_of(b));
  }
  CmaesPerNetwork resumed(p, kGenome, 99);
  resumed.restore(a.state());
  for (int g = 0; g < 10; ++g) {
    a.tell(fitness_of(a));
    resumed.tell(fitness_of(resumed));
  }
  for (int n = 0; n < 3; ++n) {
    EXPECT_EQ(a.trial_weights(0, n), resumed.trial_weights(0, n));
    EXPECT_EQ(a.best_networks()[static_cast<std::size_t>(n)], resumed.best_networks()[static_cast<std::size_t>(n)]);
  }
  EXPECT_EQ(a.best_fitness(), resumed.best_fitness());
  CmaesPerNetworkState wrong = a.state();
  wrong.parts.pop_back();
  EXPECT_THROW(resumed.restore(wrong), std::invalid_argument);
}

}  // namespace
}  // namespace ihu::optimizer
