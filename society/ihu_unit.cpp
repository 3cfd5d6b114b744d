#include "society/ihu_unit.hpp"

#include <algorithm>

#include "society/quantisation.hpp"

namespace ihu {

IhuUnit::IhuUnit(uint32_t society, std::string robot, std::string device, Wiring wiring)
    : society_(society), robot_(std::move(robot)), device_name_(std::move(device)), wiring_(wiring) {}

EndpointSpec IhuUnit::endpoint_spec() const {
  EndpointSpec spec;
  spec.name = "ihu:" + device_name_;
  spec.society = society_;
  spec.robot = robot_;
  spec.device = device_name_;
  spec.hears = {Topic::kManifest, Topic::kChromosome, Topic::kFrame};
  if (wiring_ == Wiring::kMesh) {
    spec.hears.push_back(Topic::kOutput);
  }
  spec.says = {Topic::kOutput, Topic::kReady};
  return spec;
}

void IhuUnit::on_message(const Message& message) {
  if (!fatal_error_.empty()) return;
  std::visit(
      [this](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, Manifest>) {
          on_manifest(m);
        } else if constexpr (std::is_same_v<T, ChromosomePush>) {
          on_chromosome(m);
        } else if constexpr (std::is_same_v<T, SensorFrame>) {
          on_frame(m);
        } else if constexpr (std::is_same_v<T, IhuOutput>) {
          on_output(m);
        }
      },
      message);
}

bool IhuUnit::current(uint32_t society, uint64_t evaluation) {
  if (society != society_) {
    ++counters_.foreign;
    return false;
  }
  if (evaluation != evaluation_ || !has_network_) {
    ++counters_.stale;
    return false;
  }
  return true;
}

void IhuUnit::on_manifest(const Manifest& m) {
  // other societies' manifests are none of our business, nor those of another robot's society
  // with our id (a pool may hold several robots)
  if (m.society != society_ || m.robot != robot_) return;
  if (index_ >= 0) return;            // already configured (a re-announcement)
  if (m.wiring != wiring_) {
    fatal_error_ = std::string("bridge runs the ") + wiring_name(m.wiring) +
                   " wiring, this IHU was started for " + wiring_name(wiring_);
    return;
  }
  devices_ = m.devices;
  for (std::size_t i = 0; i < devices_.size(); ++i) {
    if (devices_[i].name == device_name_) index_ = static_cast<int>(i);
  }
  if (index_ < 0) {
    fatal_error_ = "device '" + device_name_ + "' is not in robot " + robot_ + "'s manifest";
    return;
  }
  const std::size_t n = devices_.size();
  previous_.assign(n, 0.0);
  input_.assign(n, 0.0);
  have_previous_.assign(n, 0);
  next_.assign(n, 0.0);
  have_next_.assign(n, 0);
  endpoint_->send(IhuReady{society_, 0, static_cast<uint16_t>(index_)});
}

void IhuUnit::on_chromosome(const ChromosomePush& c) {
  if (c.society != society_) {
    ++counters_.foreign;
    return;
  }
  if (index_ < 0 || c.device != index_) return;  // addressed to another IHU
  NetworkShape shape{c.kind, static_cast<int>(devices_.size()), c.hidden};
  // a network ESP can make (1-64 hidden units, a known kind) of exactly its weights
  const bool known_kind = c.kind == NetworkKind::kFeedForward || c.kind == NetworkKind::kRecurrent;
  if (c.hidden < 1 || c.hidden > 64 || !known_kind ||
      static_cast<int>(c.weights.size()) != shape.weight_count()) {
    ++counters_.rejected;
    return;
  }
  network_ = Network(shape, c.weights);
  has_network_ = true;
  // a new episode: o(-1) = 0, no frame, no peer output heard yet
  evaluation_ = c.evaluation;
  tick_ = 0;
  frame_.reset();
  std::fill(previous_.begin(), previous_.end(), 0.0);
  std::fill(have_previous_.begin(), have_previous_.end(), 0);
  std::fill(have_next_.begin(), have_next_.end(), 0);
  previous_count_ = 0;
  next_count_ = 0;
  endpoint_->send(IhuReady{society_, evaluation_, static_cast<uint16_t>(index_)});
}

void IhuUnit::on_frame(const SensorFrame& f) {
  if (!current(f.society, f.evaluation)) return;
  if (f.tick < tick_ && f.tick + 2 >= tick_) {
    // a repeated frame: something of that tick was lost; say it again
    if (f.tick > 0) resend(f.tick - 1);
    resend(f.tick);
    return;
  }
  if (f.tick == tick_ && frame_) {
    // the frame again while we wait for peers: they may miss our last output
    if (tick_ > 0) resend(tick_ - 1);
    return;
  }
  if (f.tick != tick_ || f.sensors.size() != devices_.size() ||
      (wiring_ == Wiring::kRelay && f.outputs.size() != devices_.size())) {
    ++counters_.stale;
    return;
  }
  frame_ = f;
  try_compute();
}

void IhuUnit::on_output(const IhuOutput& o) {
  if (!current(o.society, o.evaluation)) return;
  if (o.device == index_) return;  // our own sample, echoed
  if (o.device >= devices_.size()) {
    ++counters_.stale;
    return;
  }
  // o(tick_-1) is what we wait for; o(tick_) comes from peers one step ahead
  if (tick_ > 0 && o.tick == tick_ - 1) {
    if (!have_previous_[o.device]) {
      have_previous_[o.device] = 1;
      previous_[o.device] = o.value;
      ++previous_count_;
    }
  } else if (o.tick == tick_) {
    if (!have_next_[o.device]) {
      have_next_[o.device] = 1;
      next_[o.device] = o.value;
      ++next_count_;
    }
  } else {
    ++counters_.stale;
    return;
  }
  try_compute();
}

void IhuUnit::resend(uint32_t tick) {
  if (tick >= tick_) return;
  ++counters_.resent;
  endpoint_->send(IhuOutput{society_, evaluation_, tick, static_cast<uint16_t>(index_), sent_[tick % 2]});
}

void IhuUnit::try_compute() {
  if (!frame_) return;
  const std::size_t n = devices_.size();
  const std::size_t self = static_cast<std::size_t>(index_);
  if (wiring_ == Wiring::kMesh && tick_ > 0 && previous_count_ < static_cast<int>(n) - 1) {
    return;
  }
  // inputs: o(t-1) of every IHU; own slot the quantised sensor for a sensor IHU
  const double own_previous = previous_[self];
  if (wiring_ == Wiring::kRelay) {
    std::copy(frame_->outputs.begin(), frame_->outputs.end(), input_.begin());
  } else {
    std::copy(previous_.begin(), previous_.end(), input_.begin());
  }
  const DeviceInfo& device = devices_[self];
  input_[self] = device.kind == DeviceKind::kSensor ? quantise_sensor(device, frame_->sensors[self])
                                                    : own_previous;
  const double value = quantise_output(device, network_.activate(input_));

  const uint32_t tick = tick_;
  sent_[tick % 2] = value;
  // advance before sending: a synchronous transport may deliver the next tick re-entrantly
  ++tick_;
  ++counters_.ticks;
  frame_.reset();
  previous_.swap(next_);
  have_previous_.swap(have_next_);
  previous_count_ = next_count_;
  previous_[self] = value;
  std::fill(have_next_.begin(), have_next_.end(), 0);
  next_count_ = 0;
  endpoint_->send(IhuOutput{society_, evaluation_, tick, static_cast<uint16_t>(index_), value});
}

}  // namespace ihu
