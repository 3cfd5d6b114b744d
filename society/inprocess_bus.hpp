#pragma once
// The in-process fabric: every node of a society in one process, no DDS. Deliveries go
// through one FIFO drained by spin_until(), so a run is single-threaded and its order is
// fixed. Manifest and ready samples are durable, as over DDS: a late endpoint receives each
// writer's last one.

#include <deque>
#include <map>
#include <memory>
#include <utility>

#include "society/transport.hpp"

namespace ihu {

class InProcessBus : public Fabric {
 public:
  InProcessBus();
  ~InProcessBus() override;
  std::unique_ptr<Endpoint> open(const EndpointSpec& spec, Receiver receiver) override;
  bool spin_until(const std::function<bool()>& done, std::chrono::milliseconds timeout) override;

  // Deliveries made since construction.
  uint64_t deliveries() const { return deliveries_; }
  // Fault injection for tests: a delivery for which `drop(message, receiver name)` holds is
  // lost, as a best-effort sample can be.
  void set_drop(std::function<bool(const Message&, const std::string&)> drop) { drop_ = std::move(drop); }
  uint64_t dropped() const { return dropped_; }

 private:
  class BusEndpoint;
  struct Delivery {
    BusEndpoint* to = nullptr;                 // null: a posted task
    std::shared_ptr<const Message> message;
    std::function<void()> task;
  };

  void route(BusEndpoint* from, const Message& message);
  void detach(BusEndpoint* endpoint);

  std::vector<BusEndpoint*> endpoints_;
  std::deque<Delivery> queue_;
  // last durable sample per (writer, topic)
  std::map<std::pair<BusEndpoint*, int>, std::shared_ptr<const Message>> durable_;
  uint64_t deliveries_ = 0;
  uint64_t dropped_ = 0;
  std::function<bool(const Message&, const std::string&)> drop_;
};

}  // namespace ihu
