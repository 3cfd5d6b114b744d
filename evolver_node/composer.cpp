#include "evolver_node/composer.hpp"

#include <algorithm>
#include <exception>

namespace ihu::evolver {

InProcessSociety::InProcessSociety(InProcessBus& bus, const RobotDescription& robot, Wiring wiring,
                                   uint32_t society, Engine engine)
    : bridge_(make_simulation_bridge(robot, engine)) {
  driver_ = std::make_unique<BridgeDriver>(society, wiring, "inprocess", *bridge_);
  bridge_endpoint_ = bus.open(driver_->endpoint_spec(),
                              [this](const Message& m) { driver_->on_message(m); });
  for (const DeviceInfo& d : robot.devices) {
    auto unit = std::make_unique<IhuUnit>(society, robot.name, d.name, wiring);
    IhuUnit* u = unit.get();
    auto endpoint = bus.open(u->endpoint_spec(), [u](const Message& m) { u->on_message(m); });
    u->attach(endpoint.get());
    endpoint->start();
    units_.push_back(std::move(unit));
    unit_endpoints_.push_back(std::move(endpoint));
  }
  // announce last: the bus keeps the manifest for late endpoints anyway
  driver_->attach(bridge_endpoint_.get());
  bridge_endpoint_->start();
}

InProcessSociety::~InProcessSociety() {
  unit_endpoints_.clear();
  bridge_endpoint_.reset();
}

struct InProcessWorkers::Worker {
  InProcessBus bus;
  InProcessSociety society;
  Farm farm;

  Worker(const RobotDescription& robot, Wiring wiring, Engine engine)
      : society(bus, robot, wiring, 0, engine), farm(bus, FarmOptions{robot.name}) {
    farm.wait_for_societies(1);
  }
};

InProcessWorkers::InProcessWorkers(const RobotDescription& robot, Wiring wiring, int workers, Engine engine) {
  for (int w = 0; w < std::max(workers, 1); ++w) workers_.push_back(std::make_unique<Worker>(robot, wiring, engine));
}

InProcessWorkers::~InProcessWorkers() = default;

void InProcessWorkers::set_progress(std::function<void(std::size_t, std::size_t)> progress) {
  for (std::size_t w = 0; w < workers_.size(); ++w) {
    workers_[w]->farm.set_progress([progress, w](std::size_t done) { progress(w, done); });
  }
}

std::vector<EpisodeResult> InProcessWorkers::evaluate(const std::vector<EvaluationRequest>& requests) {
  const std::size_t n = workers_.size();
  if (n == 1) return workers_[0]->farm.run(requests);
  // deal the requests round-robin, run every share on its own thread, gather in order
  std::vector<std::vector<EvaluationRequest>> shares(n);
  for (std::size_t i = 0; i < requests.size(); ++i) shares[i % n].push_back(requests[i]);
  std::vector<std::vector<EpisodeResult>> answers(n);
  std::vector<std::exception_ptr> errors(n);
  std::vector<std::thread> threads;
  for (std::size_t w = 0; w < n; ++w) {
    threads.emplace_back([&, w] {
      try {
        answers[w] = workers_[w]->farm.run(shares[w]);
      } catch (...) {
        errors[w] = std::current_exception();
      }
    });
  }
  for (auto& t : threads) t.join();
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  std::vector<EpisodeResult> results(requests.size());
  for (std::size_t i = 0; i < requests.size(); ++i) results[i] = std::move(answers[i % n][i / n]);
  return results;
}

}  // namespace ihu::evolver
