#include "society/network.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace ihu {
namespace {

TEST(NetworkTest, WeightCountFollowsTheLayout) {
  EXPECT_EQ((NetworkShape{NetworkKind::kFeedForward, 31, 8}.weight_count()), 8 * (31 + 1 + 1));
  EXPECT_EQ((NetworkShape{NetworkKind::kRecurrent, 31, 8}.weight_count()), 8 * (31 + 1 + 8 + 1));
  EXPECT_THROW(Network(NetworkShape{NetworkKind::kFeedForward, 4, 2}, std::vector<double>(11)),
               std::invalid_argument);
}

TEST(NetworkTest, FeedForwardMatchesAHandComputation) {
  // two inputs, two hidden units: [w_in0, w_in1, w_bias, w_out] per unit
  const std::vector<double> w = {0.5, -1.0, 0.25, 2.0, /* unit 1 */ -0.5, 1.5, -1.0, -1.0};
  Network net(NetworkShape{NetworkKind::kFeedForward, 2, 2}, w);
  const double x[2] = {0.2, 0.8};
  const double h0 = 1 / (1 + std::exp(-(0.5 * 0.2 - 1.0 * 0.8 + 0.25)));
  const double h1 = 1 / (1 + std::exp(-(-0.5 * 0.2 + 1.5 * 0.8 - 1.0)));
  const double expected = 1 / (1 + std::exp(-(2.0 * h0 - 1.0 * h1)));
  EXPECT_DOUBLE_EQ(net.activate(x), expected);
  // no state: the same input gives the same output
  EXPECT_DOUBLE_EQ(net.activate(x), expected);
}

TEST(NetworkTest, RecurrentStateCarriesAcrossTicksAndResets) {
  // one input, one hidden unit: [w_in, w_bias, w_rec, w_out]
  Network net(NetworkShape{NetworkKind::kRecurrent, 1, 1}, {1.0, 0.0, 3.0, 1.0});
  const double x[1] = {0.0};
  const double first = net.activate(x);   // hidden = sigmoid(0) = 0.5
  const double second = net.activate(x);  // hidden = sigmoid(3 * 0.5)
  EXPECT_DOUBLE_EQ(first, logistic(0.5));
  EXPECT_DOUBLE_EQ(second, logistic(logistic(1.5)));
  net.reset();
  EXPECT_DOUBLE_EQ(net.activate(x), first);
}

}  // namespace
}  // namespace ihu
