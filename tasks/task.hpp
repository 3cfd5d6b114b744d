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
  virtual TaskOutcome finish() = 0;
};

// Names of the tasks this build knows.
std::vector<std::string> task_names();

// Creates the named task for a robot; throws std::invalid_argument with a one-line reason
// for an unknown task or a robot that lacks what the task needs.
std::unique_ptr<Task> make_task(const std::string& name, const std::vector<DeviceInfo>& devices);

}  // namespace ihu::tasks
