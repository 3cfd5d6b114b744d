#include "mujoco_bridge/engine.hpp"

#include "mujoco_bridge/mujoco_bridge.hpp"
#include "physics_node/physics_bridge.hpp"

namespace ihu {

std::unique_ptr<Bridge> make_simulation_bridge(const RobotDescription& robot, Engine engine) {
  if (engine == Engine::kMujoco) return std::make_unique<mujoco::MujocoBridge>(robot);
  return std::make_unique<physics::PhysicsBridge>(robot);
}

}  // namespace ihu
