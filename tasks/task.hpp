#pragma once
// A task turns a bridge's per-tick records into a fitness. Tasks are robot-agnostic: they
// find the devices they need by type in the device list, and run on any bridge.

#include <memory>
#include <string>
#include <vector>

#include "society/bridge.hpp"
#include "society/messages.hpp"

namespace ihu::tasks {

struct TaskOutcome {
  double fitness = 0;
  std::vector<Measurement> measurements;
};

class Task {
 public:
  virtual ~Task() = default;
  virtual void on_tick(const TickRecord& record) = 0;
  // True once nothing more can change the outcome: the bridge ends the episode early.
  virtual bool done() const { return false; }
  virtual TaskOutcome finish() = 0;
};

// Names of the tasks this build knows.
std::vector<std::string> task_names();

// How many rules the named task has (EpisodeStart.rules bits it reads); 0 for most tasks.
int task_rule_count(const std::string& name);

// Creates the named task for a robot, with its rules `rules` (bit i-1: rule i) switched on;
// `run_to_end`: a task with rules judges the whole episode and never ends it early
// (EpisodeStart.run_to_end). Throws std::invalid_argument with a one-line reason for an
// unknown task or a robot that lacks what the task needs.
std::unique_ptr<Task> make_task(const std::string& name, const std::vector<DeviceInfo>& devices,
                                uint32_t rules = 0, uint32_t contact_debounce_ticks = 1,
                                bool run_to_end = false);

}  // namespace ihu::tasks
