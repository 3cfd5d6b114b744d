#pragma once
// One IHU's neural network: `inputs` inputs (the previous outputs of every IHU, own slot the
// raw quantised sensor for a sensor IHU) plus a constant bias input, `hidden` logistic units,
// one logistic output. Weights are laid out neuron by neuron, as ESP evolves them
// (docs/network.md):
//   feed-forward neuron h: [w(input 0..inputs-1), w(bias), w(output)]
//   recurrent neuron h:    [w(input 0..inputs-1), w(bias), w(hidden 0..hidden-1), w(output)]
// The recurrent weights read the hidden activations of the previous tick, reset to 0 at the
// start of every episode.

#include <cmath>
#include <span>
#include <vector>

namespace ihu {

enum class NetworkKind : int { kFeedForward = 0, kRecurrent = 1 };

struct NetworkShape {
  NetworkKind kind = NetworkKind::kFeedForward;
  int inputs = 0;
  int hidden = 8;

  // Genes per hidden neuron.
  int neuron_genes() const {
    return inputs + 1 + (kind == NetworkKind::kRecurrent ? hidden : 0) + 1;
  }
  int weight_count() const { return hidden * neuron_genes(); }
};

inline constexpr double kBiasInput = 1.0;

class Network {
 public:
  Network() = default;
  // `weights` must hold shape.weight_count() values; throws std::invalid_argument otherwise.
  Network(const NetworkShape& shape, std::vector<double> weights);

  const NetworkShape& shape() const { return shape_; }
  // Clears the recurrent state (start of an episode).
  void reset();
  // One tick; `input` has shape().inputs values. Returns the output in (0, 1).
  double activate(std::span<const double> input);

 private:
  NetworkShape shape_;
  std::vector<double> weights_;
  std::vector<double> hidden_;       // activations of this tick
  std::vector<double> previous_;     // activations of the previous tick (recurrent)
};

inline double logistic(double x) { return 1.0 / (1.0 + std::exp(-x)); }

}  // namespace ihu
