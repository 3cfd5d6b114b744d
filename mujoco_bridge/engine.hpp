#pragma once
// The simulation bridge of a society on either engine (society/engine.hpp).

#include <memory>

#include "society/bridge.hpp"
#include "society/engine.hpp"
#include "society/robot_description.hpp"

namespace ihu {

// The simulation bridge of `robot` on `engine`; throws InputError for what it cannot represent.
std::unique_ptr<Bridge> make_simulation_bridge(const RobotDescription& robot, Engine engine);

}  // namespace ihu
