#include "dds/translate.hpp"

#include <algorithm>

namespace ihu::dds {
namespace {

// Bounded wire strings: longer text is cut, never overflows.
std::string bounded(const std::string& s, std::size_t max) { return s.substr(0, max); }

}  // namespace

ihu_dds::Manifest to_dds(const Manifest& m) {
  ihu_dds::Manifest d;
  d.society(m.society);
  d.robot(bounded(m.robot, 48));
  d.wiring(wiring_name(m.wiring));
  d.host(bounded(m.host, 64));
  d.complete(m.complete);
  d.evaluation(m.evaluation);
  d.answered(m.answered);
  for (const DeviceInfo& dev : m.devices) {
    ihu_dds::DeviceInfo i;
    i.name(bounded(dev.name, 48));
    i.kind(static_cast<uint8_t>(dev.kind));
    i.type(static_cast<uint8_t>(dev.type));
    i.min(dev.min);
    i.max(dev.max);
    i.resolution(dev.resolution);
    i.command_step(dev.command_step);
    i.role(static_cast<uint8_t>(dev.role));
    d.devices().push_back(i);
  }
  return d;
}

Manifest from_dds(const ihu_dds::Manifest& d) {
  Manifest m;
  m.society = d.society();
  m.robot = d.robot().to_string();
  m.wiring = d.wiring().to_string() == "mesh" ? Wiring::kMesh : Wiring::kRelay;
  m.host = d.host().to_string();
  m.complete = d.complete();
  m.evaluation = d.evaluation();
  m.answered = d.answered();
  for (const auto& i : d.devices()) {
    DeviceInfo dev;
    dev.name = i.name().to_string();
    dev.kind = static_cast<DeviceKind>(i.kind());
    dev.type = i.type();
    dev.min = i.min();
    dev.max = i.max();
    dev.resolution = i.resolution();
    dev.command_step = i.command_step();
    dev.role = i.role();
    m.devices.push_back(dev);
  }
  return m;
}

ihu_dds::SensorFrame to_dds(const SensorFrame& m) {
  ihu_dds::SensorFrame d;
  d.society(m.society);
  d.evaluation(m.evaluation);
  d.tick(m.tick);
  const std::size_t n = std::min<std::size_t>(m.sensors.size(), kMaxDevices);
  d.count(static_cast<uint16_t>(n));
  std::copy_n(m.sensors.begin(), n, d.sensors().begin());
  d.has_outputs(!m.outputs.empty());
  std::copy_n(m.outputs.begin(), std::min<std::size_t>(m.outputs.size(), kMaxDevices),
              d.outputs().begin());
  return d;
}

SensorFrame from_dds(const ihu_dds::SensorFrame& d) {
  SensorFrame m;
  m.society = d.society();
  m.evaluation = d.evaluation();
  m.tick = d.tick();
  const std::size_t n = std::min<std::size_t>(d.count(), kMaxDevices);
  m.sensors.assign(d.sensors().begin(), d.sensors().begin() + static_cast<long>(n));
  if (d.has_outputs()) {
    m.outputs.assign(d.outputs().begin(), d.outputs().begin() + static_cast<long>(n));
  }
  return m;
}

ihu_dds::IhuOutput to_dds(const IhuOutput& m) {
  ihu_dds::IhuOutput d;
  d.society(m.society);
  d.evaluation(m.evaluation);
  d.tick(m.tick);
  d.device(m.device);
  d.value(m.value);
  return d;
}

IhuOutput from_dds(const ihu_dds::IhuOutput& d) {
  return IhuOutput{d.society(), d.evaluation(), d.tick(), d.device(), d.value()};
}

ihu_dds::ChromosomePush to_dds(const ChromosomePush& m) {
  ihu_dds::ChromosomePush d;
  d.society(m.society);
  d.evaluation(m.evaluation);
  d.tick(0);
  d.device(m.device);
  d.network_kind(static_cast<uint8_t>(m.kind));
  d.hidden(static_cast<uint16_t>(m.hidden));
  d.weights(m.weights);
  return d;
}

ChromosomePush from_dds(const ihu_dds::ChromosomePush& d) {
  ChromosomePush m;
  m.society = d.society();
  m.evaluation = d.evaluation();
  m.device = d.device();
  m.kind = static_cast<NetworkKind>(d.network_kind());
  m.hidden = d.hidden();
  m.weights = d.weights();
  return m;
}

ihu_dds::IhuReady to_dds(const IhuReady& m) {
  ihu_dds::IhuReady d;
  d.society(m.society);
  d.evaluation(m.evaluation);
  d.tick(0);
  d.device(m.device);
  return d;
}

IhuReady from_dds(const ihu_dds::IhuReady& d) {
  return IhuReady{d.society(), d.evaluation(), d.device()};
}

ihu_dds::EpisodeStart to_dds(const EpisodeStart& m) {
  ihu_dds::EpisodeStart d;
  d.society(m.society);
  d.evaluation(m.evaluation);
  d.tick(0);
  d.seed(m.seed);
  d.task(bounded(m.task, 48));
  d.ticks(m.ticks);
  d.control_period_s(m.control_period_s);
  d.substeps(static_cast<uint32_t>(m.substeps));
  d.physics().solver_iterations(static_cast<uint32_t>(m.physics.solver_iterations));
  d.physics().solver_residual_threshold(m.physics.solver_residual_threshold);
  d.physics().contact_erp(m.physics.contact_erp);
  d.physics().collision_margin_m(m.physics.collision_margin_m);
  d.pose(bounded(m.pose, 48));
  d.place(m.place);
  d.x_m(m.x_m);
  d.y_m(m.y_m);
  d.yaw_rad(m.yaw_rad);
  d.blend_pose(bounded(m.blend_pose, 48));
  d.blend(m.blend);
  d.dispatched_ns(m.dispatched_ns);
  d.rules(m.rules);
  d.contact_debounce_ticks(m.contact_debounce_ticks);
  d.record_devices(m.record_devices);
  d.run_to_end(m.run_to_end);
  return d;
}

EpisodeStart from_dds(const ihu_dds::EpisodeStart& d) {
  EpisodeStart m;
  m.society = d.society();
  m.evaluation = d.evaluation();
  m.seed = d.seed();
  m.task = d.task().to_string();
  m.ticks = d.ticks();
  m.control_period_s = d.control_period_s();
  m.substeps = static_cast<int>(d.substeps());
  // an out-of-range count stays out of range (check_episode refuses it), never wraps negative
  m.physics.solver_iterations =
      static_cast<int>(std::min<uint32_t>(d.physics().solver_iterations(), kMaxSolverIterations + 1));
  m.physics.solver_residual_threshold = d.physics().solver_residual_threshold();
  m.physics.contact_erp = d.physics().contact_erp();
  m.physics.collision_margin_m = d.physics().collision_margin_m();
  m.pose = d.pose().to_string();
  m.place = d.place();
  m.x_m = d.x_m();
  m.y_m = d.y_m();
  m.yaw_rad = d.yaw_rad();
  m.blend_pose = d.blend_pose().to_string();
  m.blend = d.blend();
  m.dispatched_ns = d.dispatched_ns();
  m.rules = d.rules();
  m.contact_debounce_ticks = d.contact_debounce_ticks();
  m.record_devices = d.record_devices();
  m.run_to_end = d.run_to_end();
  return m;
}

ihu_dds::EpisodeResult to_dds(const EpisodeResult& m) {
  ihu_dds::EpisodeResult d;
  d.society(m.society);
  d.evaluation(m.evaluation);
  d.tick(m.ticks);
  d.fitness(m.fitness);
  d.status(m.ok ? 0 : m.lost ? 2 : 1);
  d.error(bounded(m.error, 256));
  d.trajectory_digest(m.trajectory_digest);
  d.ignored_samples(m.ignored_samples);
  d.first_tick_latency_s(m.first_tick_latency_s);
  for (const Measurement& x : m.measurements) {
    if (d.measurements().size() >= kMaxMeasurements) break;
    ihu_dds::Measurement w;
    w.name(bounded(x.name, 48));
    w.value(x.value);
    d.measurements().push_back(w);
  }
  d.trajectory(m.trajectory);
  d.device_trace(m.device_trace);
  return d;
}

EpisodeResult from_dds(const ihu_dds::EpisodeResult& d) {
  EpisodeResult m;
  m.society = d.society();
  m.evaluation = d.evaluation();
  m.ticks = d.tick();
  m.fitness = d.fitness();
  m.ok = d.status() == 0;
  m.lost = d.status() == 2;
  m.error = d.error().to_string();
  m.trajectory_digest = d.trajectory_digest();
  m.ignored_samples = d.ignored_samples();
  m.first_tick_latency_s = d.first_tick_latency_s();
  for (const auto& w : d.measurements()) m.measurements.push_back(Measurement{w.name().to_string(), w.value()});
  m.trajectory = d.trajectory();
  m.device_trace = d.device_trace();
  return m;
}

ihu_dds::EmergencyStop to_dds(const EmergencyStop& m) {
  ihu_dds::EmergencyStop d;
  d.society(m.society);
  d.engaged(m.engaged);
  d.source(bounded(m.source, 128));
  d.reason(bounded(m.reason, 256));
  return d;
}

EmergencyStop from_dds(const ihu_dds::EmergencyStop& d) {
  EmergencyStop m;
  m.society = d.society();
  m.engaged = d.engaged();
  m.source = d.source();
  m.reason = d.reason();
  return m;
}

}  // namespace ihu::dds
