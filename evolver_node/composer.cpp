#include "evolver_node/composer.hpp"

namespace ihu::evolver {

InProcessSociety::InProcessSociety(InProcessBus& bus, const RobotDescription& robot, Wiring wiring,
                                   uint32_t society)
    : bridge_(robot) {
  driver_ = std::make_unique<BridgeDriver>(society, wiring, "inprocess", bridge_);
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

}  // namespace ihu::evolver
