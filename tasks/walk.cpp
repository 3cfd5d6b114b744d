#include "tasks/walk.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "robot.pb.h"

namespace ihu::tasks {

WalkRuleSpec walk_rule_spec(const std::vector<DeviceInfo>& devices) {
  WalkRuleSpec spec;
  for (std::size_t i = 0; i < devices.size(); ++i) {
    const int index = static_cast<int>(i);
    switch (devices[i].role) {
      case schema::Device::SWING_ANGLE: spec.j1.push_back(index); break;
      case schema::Device::KNEE_ANGLE: spec.j3.push_back(index); break;
      case schema::Device::FRONT_FOOT: spec.front_paws.push_back(index); break;
      case schema::Device::HIND_FOOT: spec.back_paws.push_back(index); break;
      default: break;
    }
  }
  const auto need = [](const std::vector<int>& found, const char* role) {
    if (found.empty()) throw std::invalid_argument(std::string("walk needs devices with role ") + role);
  };
  need(spec.j1, "SWING_ANGLE");
  need(spec.j3, "KNEE_ANGLE");
  need(spec.front_paws, "FRONT_FOOT");
  need(spec.back_paws, "HIND_FOOT");
  return spec;
}

namespace {

std::vector<std::string> names_of(const std::vector<DeviceInfo>& devices) {
  std::vector<std::string> names;
  for (const auto& d : devices) names.push_back(d.name);
  return names;
}

WalkRuleSpec debounced(WalkRuleSpec spec, uint32_t contact_debounce_ticks) {
  spec.paw_debounce_ticks = static_cast<int>(std::max<uint32_t>(1, contact_debounce_ticks));
  return spec;
}

}  // namespace

Walk::Walk(const std::vector<DeviceInfo>& devices, uint32_t rules, uint32_t contact_debounce_ticks,
           bool run_to_end)
    : rules_(debounced(walk_rule_spec(devices), contact_debounce_ticks), names_of(devices), rules),
      run_to_end_(run_to_end),
      paw_names_(devices.size()),
      device_names_(names_of(devices)) {
  for (const int p : rules_.spec().front_paws) paw_names_[static_cast<std::size_t>(p)] = devices[static_cast<std::size_t>(p)].name;
  for (const int p : rules_.spec().back_paws) paw_names_[static_cast<std::size_t>(p)] = devices[static_cast<std::size_t>(p)].name;
  if (run_to_end_) {
    for (std::size_t i = 0; i < devices.size(); ++i) {
      if (devices[i].kind == DeviceKind::kSensor && devices[i].type == schema::Device::JOINT_ANGLE)
        swings_.push_back(Swing{static_cast<int>(i)});
    }
  }
}

void Walk::on_tick(const TickRecord& r) {
  if (ticks_ == 0) {
    start_x_ = r.x_m;
    start_y_ = r.y_m;
    heading_ = r.yaw_rad;
  }
  ++ticks_;
  height_sum_m_ += r.z_m;
  forward_m_ = (r.x_m - start_x_) * std::cos(heading_) + (r.y_m - start_y_) * std::sin(heading_);
  rules_.observe(r.tick, r.devices);
  for (Swing& w : swings_) {
    const double a = r.devices[static_cast<std::size_t>(w.device)];
    if (ticks_ == 1) {
      w.extreme = a;  // the start, from which the first kSwingRad is measured
      continue;
    }
    if (w.direction == 0) {
      if (std::fabs(a - w.extreme) >= kSwingRad) {
        w.direction = a > w.extreme ? 1 : -1;
        w.extreme = a;
      }
    } else if ((a - w.extreme) * w.direction > 0) {
      w.extreme = a;  // further the same way
    } else if ((w.extreme - a) * w.direction >= kSwingRad) {
      ++w.swings;     // turned back far enough
      w.direction = -w.direction;
      w.extreme = a;
    }
  }
}

TaskOutcome Walk::finish() {
  TaskOutcome out;
  const double height = ticks_ > 0 ? height_sum_m_ / ticks_ : 0;
  const double distance = std::max(0.0, forward_m_);
  const auto& broken = rules_.broken();
  out.fitness = broken ? 0.0 : height * distance;
  double front_lifts = 0, hind_lifts = 0;
  std::vector<double> paw_lifts(paw_names_.size(), 0.0);
  const WalkRuleSpec& spec = rules_.spec();
  for (std::size_t k = 0; k < rules_.lifts().size(); ++k) {
    const int p = rules_.lifts()[k];
    const bool front = std::find(spec.front_paws.begin(), spec.front_paws.end(), p) != spec.front_paws.end();
    (front ? front_lifts : hind_lifts) += 1;
    // a paw's own lifts count once the robot has landed (a bounce on landing is no step)
    if (rules_.lift_ticks()[k] >= spec.settle_ticks) paw_lifts[static_cast<std::size_t>(p)] += 1;
  }
  out.measurements = {
      {"walk_height_m", height},
      {"walk_forward_m", forward_m_},
      {"rules_on", static_cast<double>(rules_.enabled())},
      {"broken_rule", broken ? static_cast<double>(broken->rule) : 0.0},
      {"broken_tick", broken ? static_cast<double>(broken->tick) : -1.0},
      {"broken_device", broken ? static_cast<double>(broken->device) : -1.0},
      {"front_lifts", front_lifts},
      {"hind_lifts", hind_lifts},
  };
  // every paw's own lifts after the landing and before the episode ended (lifts_<paw>), and its
  // steps: those lifts that landed again (steps_<paw>); the walk's per-IHU credits
  for (std::size_t p = 0; p < paw_names_.size(); ++p) {
    if (paw_names_[p].empty()) continue;
    out.measurements.push_back({"lifts_" + paw_names_[p], paw_lifts[p]});
    out.measurements.push_back({"steps_" + paw_names_[p], static_cast<double>(rules_.steps(static_cast<int>(p)))});
  }
  if (run_to_end_) {
    double kept = 1;
    for (int rule = 1; rule <= 4; ++rule) kept *= 1.0 - rules_.broken_share(rule);
    out.measurements.push_back({"walk_soft_fitness", height * distance * kept});
    for (const auto* group : {&spec.j1, &spec.j3, &spec.front_paws, &spec.back_paws}) {
      for (const int d : *group) {
        out.measurements.push_back({"fault_share_" + device_names_[static_cast<std::size_t>(d)], rules_.fault_share(d)});
      }
    }
    for (const Swing& w : swings_) {
      out.measurements.push_back({"swings_" + device_names_[static_cast<std::size_t>(w.device)], static_cast<double>(w.swings)});
    }
  }
  return out;
}

}  // namespace ihu::tasks
