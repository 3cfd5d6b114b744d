#include "society/network.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ihu {

Network::Network(const NetworkShape& shape, std::vector<double> weights)
    : shape_(shape), weights_(std::move(weights)) {
  if (shape_.inputs < 1 || shape_.hidden < 1) {
    throw std::invalid_argument("network needs at least one input and one hidden unit");
  }
  if (static_cast<int>(weights_.size()) != shape_.weight_count()) {
    throw std::invalid_argument("network of " + std::to_string(shape_.inputs) + " inputs and " +
                                std::to_string(shape_.hidden) + " hidden units needs " +
                                std::to_string(shape_.weight_count()) + " weights, got " +
                                std::to_string(weights_.size()));
  }
  hidden_.assign(static_cast<std::size_t>(shape_.hidden), 0.0);
  previous_.assign(static_cast<std::size_t>(shape_.hidden), 0.0);
}

void Network::reset() {
  std::fill(hidden_.begin(), hidden_.end(), 0.0);
  std::fill(previous_.begin(), previous_.end(), 0.0);
}

double Network::activate(std::span<const double> input) {
  const std::size_t n_in = static_cast<std::size_t>(shape_.inputs);
  const std::size_t n_hidden = static_cast<std::size_t>(shape_.hidden);
  const std::size_t genes = static_cast<std::size_t>(shape_.neuron_genes());
  const bool recurrent = shape_.kind == NetworkKind::kRecurrent;
  if (recurrent) {
    previous_.swap(hidden_);
  }
  // hidden layer: weighted inputs, bias, and (recurrent) last tick's hidden activations
  double output_sum = 0;
  for (std::size_t h = 0; h < n_hidden; ++h) {
    const double* w = weights_.data() + h * genes;
    double sum = 0;
    for (std::size_t i = 0; i < n_in; ++i) {
      sum += w[i] * input[i];
    }
    sum += w[n_in] * kBiasInput;
    if (recurrent) {
      for (std::size_t k = 0; k < n_hidden; ++k) {
        sum += w[n_in + 1 + k] * previous_[k];
      }
    }
    hidden_[h] = logistic(sum);
    output_sum += w[genes - 1] * hidden_[h];
  }
  return logistic(output_sum);
}

}  // namespace ihu
