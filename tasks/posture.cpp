#include "tasks/posture.hpp"

#include <stdexcept>

#include "robot.pb.h"

namespace ihu::tasks {

Stand::Stand(const std::vector<DeviceInfo>&) {}

void Stand::on_tick(const TickRecord& r) {
  final_height_m_ = r.z_m;
  for (int c : r.commands) movements_ += c != 0 ? 1 : 0;
}

TaskOutcome Stand::finish() {
  TaskOutcome out;
  out.fitness = final_height_m_ / (movements_ + 1);
  return out;
}

StandUp::StandUp(const std::vector<DeviceInfo>& devices) {
  for (std::size_t i = 0; i < devices.size(); ++i) {
    if (devices[i].type == schema::Device::CONTACT) paws_.push_back(static_cast<int>(i));
  }
  if (paws_.empty()) throw std::invalid_argument("stand_up needs CONTACT sensors on the feet");
}

void StandUp::on_tick(const TickRecord& r) {
  final_height_m_ = r.z_m;
  paws_down_ = 0;
  for (int p : paws_) paws_down_ += r.devices[static_cast<std::size_t>(p)] > 0.5 ? 1 : 0;
}

TaskOutcome StandUp::finish() {
  TaskOutcome out;
  out.fitness = paws_down_ * final_height_m_;
  out.measurements = {{"paws_down", paws_down_}};
  return out;
}

}  // namespace ihu::tasks
