#pragma once
// One Intelligent Hardware Unit: the logic of an ihu_node, free of any transport. It learns
// its device from the bridge's manifest, loads the chromosome the evolver pushes, and each
// tick computes o_i(t) = net_i(o(t-1), own slot = quantised s_i(t) for a sensor IHU).
//
// Inputs per tick: the bridge's SensorFrame(t) and, in the mesh wiring, every other IHU's
// IhuOutput(t-1); in the relay wiring the frame carries o(t-1). o(-1) = 0 for every IHU.
// Samples of another society, another evaluation or an old tick are dropped and counted.
// Recovery: the tick topics may be best-effort. A frame repeated for a tick this IHU has
// already computed means a sample was lost; the IHU re-sends its outputs of that tick and the
// one before (from a two-tick cache), so the bridge and the peers can complete the tick.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "society/messages.hpp"
#include "society/network.hpp"
#include "society/transport.hpp"

namespace ihu {

struct IhuCounters {
  uint64_t foreign = 0;          // another society
  uint64_t stale = 0;            // another evaluation, or an old / future tick
  uint64_t rejected = 0;         // a chromosome of the wrong shape
  uint64_t ticks = 0;            // outputs computed
  uint64_t resent = 0;           // outputs sent again for a repeated frame
};

class IhuUnit {
 public:
  IhuUnit(uint32_t society, std::string robot, std::string device, Wiring wiring);

  // Topics an IHU hears and says in this wiring.
  EndpointSpec endpoint_spec() const;
  void attach(Endpoint* endpoint) { endpoint_ = endpoint; }
  void on_message(const Message& message);

  const IhuCounters& counters() const { return counters_; }
  // Set once when the unit cannot work (its device is not in the manifest, ...).
  const std::string& fatal_error() const { return fatal_error_; }
  int device_index() const { return index_; }
  uint64_t evaluation() const { return evaluation_; }

 private:
  void on_manifest(const Manifest& m);
  void on_chromosome(const ChromosomePush& c);
  void on_frame(const SensorFrame& f);
  void on_output(const IhuOutput& o);
  bool current(uint32_t society, uint64_t evaluation);
  void try_compute();
  void resend(uint32_t tick);

  uint32_t society_;
  std::string robot_;
  std::string device_name_;
  Wiring wiring_;
  Endpoint* endpoint_ = nullptr;

  std::vector<DeviceInfo> devices_;
  int index_ = -1;
  Network network_;
  bool has_network_ = false;

  uint64_t evaluation_ = 0;
  uint32_t tick_ = 0;                      // the tick being computed
  std::optional<SensorFrame> frame_;       // frame of tick_
  std::vector<double> previous_;           // o(tick_-1) as heard
  std::vector<double> input_;              // scratch
  // mesh: peers' outputs of tick_-1 (have_previous_) and of tick_ (next_)
  std::vector<char> have_previous_;
  int previous_count_ = 0;
  std::vector<double> next_;
  std::vector<char> have_next_;
  int next_count_ = 0;

  // the last two outputs sent, for a repeated frame: [tick % 2]
  double sent_[2] = {0, 0};
  IhuCounters counters_;
  std::string fatal_error_;
};

}  // namespace ihu
