#include "tasks/task.hpp"

#include <stdexcept>

#include "tasks/obstacle_avoidance.hpp"
#include "tasks/posture.hpp"
#include "tasks/walk.hpp"

namespace ihu::tasks {

std::vector<std::string> task_names() { return {kObstacleAvoidance, kStand, kStandUp, kWalk}; }

int task_rule_count(const std::string& name) { return name == kWalk ? 4 : 0; }

std::unique_ptr<Task> make_task(const std::string& name, const std::vector<DeviceInfo>& devices,
                                uint32_t rules, uint32_t contact_debounce_ticks, bool run_to_end) {
  if (name == kObstacleAvoidance) return std::make_unique<ObstacleAvoidance>(devices);
  if (name == kStand) return std::make_unique<Stand>(devices);
  if (name == kStandUp) return std::make_unique<StandUp>(devices);
  if (name == kWalk) return std::make_unique<Walk>(devices, rules, contact_debounce_ticks, run_to_end);
  std::string known;
  for (const auto& n : task_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown task '" + name + "' (known: " + known + ")");
}

}  // namespace ihu::tasks
