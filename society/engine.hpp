#pragma once
// Which physics engine simulates a society's robot (issue 17): Bullet (the physics node's
// own, the default) or MuJoCo, both built from the same robot folder behind ihu::Bridge
// (mujoco_bridge/engine.hpp makes the bridge).

#include <string>

#include "society/input_error.hpp"

namespace ihu {

enum class Engine { kBullet, kMujoco };

// "bullet" or "mujoco"; anything else throws InputError naming `file` and `field`.
inline Engine parse_engine(const std::string& text, const std::string& file, const std::string& field) {
  if (text == "bullet") return Engine::kBullet;
  if (text == "mujoco") return Engine::kMujoco;
  throw InputError(file, field, "must be bullet or mujoco", text);
}

inline const char* engine_name(Engine engine) { return engine == Engine::kMujoco ? "mujoco" : "bullet"; }

}  // namespace ihu
