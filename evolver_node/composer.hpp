#pragma once
// The in-process composition: the same IHU, bridge and farm code as the DDS processes, on one
// InProcessBus with no DDS at all. The only place where the evolver side meets a physics
// engine (Bullet, or MuJoCo: mujoco_bridge/engine.hpp).

#include <memory>
#include <thread>
#include <vector>

#include "bridge/bridge_driver.hpp"
#include "evolver_node/evolution.hpp"
#include "evolver_node/farm.hpp"
#include "mujoco_bridge/engine.hpp"
#include "society/ihu_unit.hpp"
#include "society/inprocess_bus.hpp"

namespace ihu::evolver {

class InProcessSociety {
 public:
  // Composes a bridge on `engine` and one IhuUnit per device on `bus`, as society `society`.
  InProcessSociety(InProcessBus& bus, const RobotDescription& robot, Wiring wiring, uint32_t society,
                   Engine engine = Engine::kBullet);
  ~InProcessSociety();

  const BridgeDriver& driver() const { return *driver_; }
  BridgeDriver& driver() { return *driver_; }
  const Bridge& bridge() const { return *bridge_; }
  const std::vector<std::unique_ptr<IhuUnit>>& units() const { return units_; }

 private:
  std::unique_ptr<Bridge> bridge_;
  std::unique_ptr<BridgeDriver> driver_;
  std::unique_ptr<Endpoint> bridge_endpoint_;
  std::vector<std::unique_ptr<IhuUnit>> units_;
  std::vector<std::unique_ptr<Endpoint>> unit_endpoints_;
};

// N in-process societies, each with its own bus and farm on its own thread. Request i goes
// to worker i % N; results come back in request order, so the outcome is the same for any N.
class InProcessWorkers : public Evaluator {
 public:
  InProcessWorkers(const RobotDescription& robot, Wiring wiring, int workers, Engine engine = Engine::kBullet);
  ~InProcessWorkers() override;
  std::vector<EpisodeResult> evaluate(const std::vector<EvaluationRequest>& requests) override;
  void set_progress(std::function<void(std::size_t, std::size_t)> progress) override;
  int workers() const { return static_cast<int>(workers_.size()); }

 private:
  struct Worker;
  std::vector<std::unique_ptr<Worker>> workers_;
};

}  // namespace ihu::evolver
