#include "bridge/bridge_driver.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>

#include "robot.pb.h"
#include "society/quantisation.hpp"

namespace ihu {

uint64_t fnv1a(uint64_t hash, const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    hash = (hash ^ bytes[i]) * 1099511628211ull;
  }
  return hash;
}

namespace {

// An episode request from the network, checked before any bridge acts on it: the evolver's
// own limits (evolver_node/experiment.cpp), so a stray or damaged request is answered as a
// failed episode instead of wedging or killing the bridge.
void check_episode(const EpisodeStart& s) {
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!(s.control_period_s >= kMinControlPeriod_s && s.control_period_s <= kMaxControlPeriod_s)) {
    throw std::invalid_argument(
        "episode control period must be in [" + std::to_string(kMinControlPeriod_s) + ", " +
        std::to_string(kMaxControlPeriod_s) + "] s, got " + std::to_string(s.control_period_s));
  }
  if (s.substeps < 1 || s.substeps > kMaxSubsteps) {
    throw std::invalid_argument("episode substeps must be in [1, " + std::to_string(kMaxSubsteps) +
                                "], got " + std::to_string(s.substeps));
  }
  const PhysicsSettings& p = s.physics;
  if (p.solver_iterations < 1 || p.solver_iterations > kMaxSolverIterations) {
    throw std::invalid_argument("episode solver iterations must be in [1, " +
                                std::to_string(kMaxSolverIterations) + "], got " +
                                std::to_string(p.solver_iterations));
  }
  if (!(p.solver_residual_threshold >= 0 &&
        p.solver_residual_threshold <= kMaxSolverResidualThreshold)) {
    throw std::invalid_argument("episode solver residual threshold must be in [0, " +
                                std::to_string(kMaxSolverResidualThreshold) + "], got " +
                                std::to_string(p.solver_residual_threshold));
  }
  if (!(p.contact_erp >= 0 && p.contact_erp <= 1)) {
    throw std::invalid_argument("episode contact ERP must be in [0, 1], got " +
                                std::to_string(p.contact_erp));
  }
  if (!(p.collision_margin_m >= 0 && p.collision_margin_m <= kMaxCollisionMargin_m)) {
    throw std::invalid_argument("episode collision margin must be in [0, " +
                                std::to_string(kMaxCollisionMargin_m) + "] m, got " +
                                std::to_string(p.collision_margin_m));
  }
  if (s.ticks < 1 || s.ticks > kMaxEpisodeTicks) {
    throw std::invalid_argument("episode ticks must be in [1, " + std::to_string(kMaxEpisodeTicks) +
                                "], got " + std::to_string(s.ticks));
  }
  if (!(s.blend >= 0 && s.blend <= 1)) {
    throw std::invalid_argument("episode pose blend must be in [0, 1], got " +
                                std::to_string(s.blend));
  }
  if (s.place && !(finite(s.x_m) && finite(s.y_m) && finite(s.yaw_rad))) {
    throw std::invalid_argument("episode start position must be finite");
  }
}

}  // namespace

// Robot-agnostic measurements every episode reports, whatever the task.
struct BridgeDriver::Odometry {
  double distance_m = 0;  // path length of the base in the ground plane
  double start_x = 0, start_y = 0, start_yaw = 0;
  double last_x = 0, last_y = 0;
  double forward_m = 0;  // travelled along the initial heading
  double final_height_m = 0;
  double contact_ticks = 0;  // ticks in which the robot touched an obstacle
  double movements = 0;      // step commands sent to actuators
  // per device: the tick a CONTACT sensor first went from touching to not (-1: never), and
  // the last reading of every device
  std::vector<double> first_lift_tick;
  std::vector<double> last_reading;
  // how far the sensor IHUs' outputs were from the quantised readings they heard (each in
  // [0, 1]), summed over sensors and ticks, and how many there were; and per device, summed
  // over ticks (actuators: 0)
  double relay_error = 0, relay_samples = 0;
  std::vector<double> device_relay_error, device_relay_samples;
  bool first = true;
};

BridgeDriver::BridgeDriver(uint32_t society, Wiring wiring, std::string host, Bridge& bridge)
    : society_(society),
      wiring_(wiring),
      host_(std::move(host)),
      bridge_(bridge),
      n_(bridge.devices().size()),
      up_(n_, 0),
      ready_for_(n_, 0),
      outputs_(n_, 0.0),
      have_output_(n_, 0),
      previous_(n_, 0.0),
      commands_(n_, 0),
      odometry_(std::make_unique<Odometry>()),
      missed_(n_, 0) {}

void BridgeDriver::set_real_time(std::optional<double> deadline_fraction) {
  real_time_ = deadline_fraction.has_value();
  if (real_time_) {
    if (!(*deadline_fraction > 0 && *deadline_fraction <= 1)) {
      throw std::invalid_argument(
          "real-time deadline must be a fraction of the period in (0, 1], got " +
          std::to_string(*deadline_fraction));
    }
    deadline_fraction_ = *deadline_fraction;
  }
}

std::chrono::steady_clock::time_point BridgeDriver::next_wakeup() const {
  const auto soon = std::chrono::steady_clock::now() + std::chrono::milliseconds(10);
  if (!real_time_ || !running_) return soon;
  return std::min(soon, stepped_ ? frame_due_ : deadline_);
}

BridgeDriver::~BridgeDriver() = default;

EndpointSpec BridgeDriver::endpoint_spec() const {
  EndpointSpec spec;
  spec.name = "bridge:" + bridge_.robot_name();
  spec.society = society_;
  spec.robot = bridge_.robot_name();
  spec.hears = {Topic::kReady, Topic::kEpisodeStart, Topic::kOutput, Topic::kEmergencyStop};
  spec.says = {Topic::kManifest, Topic::kFrame, Topic::kEpisodeResult};
  return spec;
}

void BridgeDriver::attach(Endpoint* endpoint) {
  endpoint_ = endpoint;
  announce();
}

void BridgeDriver::announce() {
  announced_ = std::chrono::steady_clock::now();
  Manifest m;
  m.society = society_;
  m.robot = bridge_.robot_name();
  m.wiring = wiring_;
  m.host = host_;
  m.complete = complete_;
  m.devices = bridge_.devices();
  m.evaluation = in_hand() ? start_->evaluation : 0;
  m.answered = answered_;
  endpoint_->send(m);
}

// waiting for its IHUs (no result begun for it yet) or running
bool BridgeDriver::in_hand() const {
  return running_ || (start_ && result_.evaluation != start_->evaluation);
}

void BridgeDriver::on_message(const Message& message) {
  if (const auto* e = std::get_if<EmergencyStop>(&message)) {
    if (e->society == kAllSocieties || e->society == society_) on_emergency_stop(*e);
    return;
  }
  if (society_of(message) != society_) {
    ++ignored_;
    return;
  }
  if (const auto* r = std::get_if<IhuReady>(&message)) {
    on_ready(*r);
  } else if (const auto* s = std::get_if<EpisodeStart>(&message)) {
    on_start(*s);
  } else if (const auto* o = std::get_if<IhuOutput>(&message)) {
    on_output(*o);
  }
}

std::string BridgeDriver::stop_reason() const {
  std::string why;
  for (const auto& [source, reason] : stopped_by_) {
    why += (why.empty() ? "" : "; ") + source + (reason.empty() ? "" : " (" + reason + ")");
  }
  return why;
}

void BridgeDriver::on_emergency_stop(const EmergencyStop& e) {
  const std::string source = e.source.empty() ? "(unnamed)" : e.source;
  if (!e.engaged) {
    if (stopped_by_.erase(source) == 0) return;  // a release of nothing (a durable old sample)
    if (event_log_) {
      event_log_(
          "emergency stop released by " + source +
          (stopped_by_.empty() ? ": episodes run again" : "; still held by " + stop_reason()));
    }
    return;
  }
  const bool was = !stopped_by_.empty();
  stopped_by_[source] = e.reason;
  if (!was) ++emergency_stops_;
  bridge_.torque_off();
  if (event_log_)
    event_log_("emergency stop engaged by " + source + (e.reason.empty() ? "" : ": " + e.reason) +
               ": torque off");
  if (in_hand()) abandon("emergency stop engaged by " + stop_reason());
}

void BridgeDriver::on_ready(const IhuReady& r) {
  if (r.device >= n_) {
    ++ignored_;
    return;
  }
  // any IhuReady says the IHU is up: a restarted bridge hears the durable last sample of each
  // IHU, which may name an evaluation
  up_[r.device] = 1;
  if (!complete_ && std::all_of(up_.begin(), up_.end(), [](char c) { return c != 0; })) {
    complete_ = true;
    announce();
  }
  if (r.evaluation == 0) return;
  ready_for_[r.device] = r.evaluation;
  if (in_hand() && !running_ && r.evaluation == start_->evaluation) {
    progress_ = std::chrono::steady_clock::now();
  }
  try_begin();
}

void BridgeDriver::on_start(const EpisodeStart& s) {
  if (start_ && s.evaluation == start_->evaluation) {
    // a repeated request: answer again if the episode is over, else keep running it
    if (!running_ && result_.evaluation == s.evaluation) endpoint_->send(result_);
    return;
  }
  if (in_hand()) {
    // the evolver gave up on the episode in hand (it only asks an idle society): drop it
    ++replaced_;
    running_ = false;
  }
  start_ = s;
  progress_ = std::chrono::steady_clock::now();
  try_begin();
}

void BridgeDriver::try_begin() {
  if (running_ || !start_ || result_.evaluation == start_->evaluation) return;
  if (!stopped_by_.empty()) {
    // no episode runs under an emergency stop: lost, so the evolver asks another society
    abandon("emergency stop engaged by " + stop_reason());
    return;
  }
  const uint64_t e = start_->evaluation;
  if (!std::all_of(ready_for_.begin(), ready_for_.end(), [e](uint64_t r) { return r == e; })) {
    return;
  }
  result_ = EpisodeResult{};
  result_.society = society_;
  result_.evaluation = e;
  result_.trajectory_digest = kFnvOffset;
  try {
    check_episode(*start_);
    task_ = tasks::make_task(start_->task, bridge_.devices(), start_->rules,
                             start_->contact_debounce_ticks, start_->run_to_end);
    bridge_.begin_episode(*start_);
    result_.trajectory.reserve(4 * static_cast<std::size_t>(start_->ticks));
  } catch (const BridgeFault& fault) {
    abandon(fault.what());  // the robot's fault: lost, so the evolver tries another society
    return;
  } catch (const std::exception& error) {
    finish(false, error.what());
    return;
  }
  *odometry_ = Odometry{};
  running_ = true;
  tick_ = 0;
  std::fill(previous_.begin(), previous_.end(), 0.0);
  std::fill(have_output_.begin(), have_output_.end(), 0);
  output_count_ = 0;
  stepped_ = false;
  tick_incomplete_ = false;
  incomplete_run_ = 0;
  holding_ = false;
  hold_ticks_ = 0;
  jitter_s_.clear();
  std::fill(missed_.begin(), missed_.end(), 0);
  late_outputs_ = 0;
  send_frame();
  if (start_->dispatched_ns != 0) {
    const auto now =
        std::chrono::duration_cast<std::chrono::nanoseconds>(progress_.time_since_epoch()).count();
    result_.first_tick_latency_s =
        1e-9 * static_cast<double>(now - static_cast<int64_t>(start_->dispatched_ns));
  }
}

void BridgeDriver::send_frame() {
  frame_.society = society_;
  frame_.evaluation = start_->evaluation;
  frame_.tick = tick_;
  bridge_.read_devices(frame_.sensors);
  if (wiring_ == Wiring::kRelay) {
    frame_.outputs = previous_;
  } else {
    frame_.outputs.clear();
  }
  const auto now = std::chrono::steady_clock::now();
  if (real_time_) {
    if (tick_ == 0) {
      t0_ = now;
      progress_ = now;
    } else {
      jitter_s_.push_back(std::chrono::duration<double>(now - frame_due_).count());
    }
    deadline_ =
        now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                  std::chrono::duration<double>(deadline_fraction_ * start_->control_period_s));
  } else {
    progress_ = now;
  }
  resent_ = now;
  stall_wait_ = stall_timeout_;
  endpoint_->send(frame_);
}

void BridgeDriver::on_idle(std::chrono::steady_clock::time_point now) {
  if (!endpoint_) return;
  if (now - announced_ >= kHeartbeat) announce();
  if (in_hand() && now - progress_ >= abandon_after_) {
    // name the IHUs the episode waits for
    std::string silent;
    const auto& devices = bridge_.devices();
    for (std::size_t i = 0; i < n_; ++i) {
      const bool missing = running_ ? !have_output_[i] : ready_for_[i] != start_->evaluation;
      if (missing) silent += (silent.empty() ? "" : ", ") + devices[i].name;
    }
    const std::string waited = std::to_string(abandon_after_.count()) + " ms";
    abandon(running_
                ? "tick " + std::to_string(tick_) + ": no output from " + silent + " for " + waited
                : "no chromosome at " + silent + " after " + waited);
    return;
  }
  if (running_ && real_time_) {
    if (!stepped_ && now >= deadline_) miss_deadline();
    if (running_ && stepped_ && now >= frame_due_) {
      stepped_ = false;
      send_frame();
    }
    return;
  }
  if (!running_ || now - resent_ < stall_wait_) return;
  ++resent_frames_;
  resent_ = now;
  // back off while the tick stays stalled: a slow society is not a lossy one, and every
  // repeat makes every IHU say its outputs again
  stall_wait_ = std::min(2 * stall_wait_, std::chrono::milliseconds(1000));
  endpoint_->send(frame_);
}

void BridgeDriver::on_output(const IhuOutput& o) {
  if (real_time_ && running_ && o.evaluation == start_->evaluation && o.device < n_ &&
      (o.tick + 1 == tick_ || (o.tick == tick_ && stepped_))) {
    ++late_outputs_;  // past its deadline: the tick went on without it
    return;
  }
  if (!running_ || stepped_ || o.evaluation != start_->evaluation || o.tick != tick_ ||
      o.device >= n_ || have_output_[o.device]) {
    ++ignored_;
    return;
  }
  have_output_[o.device] = 1;
  outputs_[o.device] = o.value;
  progress_ = resent_ = std::chrono::steady_clock::now();
  stall_wait_ = stall_timeout_;
  if (++output_count_ < n_) return;
  step();
}

void BridgeDriver::miss_deadline() {
  const auto& devices = bridge_.devices();
  for (std::size_t i = 0; i < n_; ++i) {
    if (have_output_[i]) continue;
    ++missed_[i];
    outputs_[i] =
        devices[i].kind == DeviceKind::kActuator ? command_level(Command::kHold) : previous_[i];
    have_output_[i] = 1;
  }
  output_count_ = n_;
  tick_incomplete_ = true;
  step();
}

void BridgeDriver::step() {
  // every IHU has spoken: actuate and advance one control period
  const auto& devices = bridge_.devices();
  for (std::size_t i = 0; i < n_; ++i) {
    commands_[i] = devices[i].kind == DeviceKind::kActuator
                       ? static_cast<int>(command_of_level(outputs_[i]))
                       : 0;
  }
  if (real_time_) {
    // the watchdog: incomplete ticks in a row make every joint hold, then cut the torque
    incomplete_run_ = tick_incomplete_ ? incomplete_run_ + 1 : 0;
    tick_incomplete_ = false;
    if (incomplete_run_ == 0 && holding_) {
      holding_ = false;
      if (event_log_)
        event_log_("watchdog: tick " + std::to_string(tick_) +
                   " complete again: the IHUs' commands apply");
    }
    if (incomplete_run_ >= safety_.hold_after_ticks + safety_.torque_off_after_ticks) {
      bridge_.torque_off();
      ++torque_offs_;
      const std::string why = "watchdog: " + std::to_string(incomplete_run_) +
                              " incomplete ticks in a row at tick " + std::to_string(tick_) +
                              ": torque off";
      if (event_log_) event_log_(why + "; the episode is lost");
      abandon(why);
      return;
    }
    if (incomplete_run_ >= safety_.hold_after_ticks) {
      if (!holding_ && event_log_) {
        event_log_("watchdog: " + std::to_string(incomplete_run_) +
                   " incomplete ticks in a row at tick " + std::to_string(tick_) +
                   ": every joint holds");
      }
      holding_ = true;
      std::fill(commands_.begin(), commands_.end(), 0);
      ++hold_ticks_;
    }
  }
  Odometry& od = *odometry_;
  // a sensor IHU reports its reading (the paper): how far this tick's output was from the
  // reading it heard in this tick's frame
  od.device_relay_error.resize(n_, 0.0);
  od.device_relay_samples.resize(n_, 0.0);
  for (std::size_t i = 0; i < n_ && i < frame_.sensors.size(); ++i) {
    if (devices[i].kind != DeviceKind::kSensor) continue;
    const double error = std::fabs(outputs_[i] - quantise_sensor(devices[i], frame_.sensors[i]));
    od.relay_error += error;
    od.device_relay_error[i] += error;
    od.device_relay_samples[i] += 1;
    od.relay_samples += 1;
  }
  bridge_.advance(commands_, record_);
  record_.tick = tick_;
  task_->on_tick(record_);
  if (tick_observer_) tick_observer_(record_, outputs_);

  if (od.first) {
    od.first = false;
    od.start_x = od.last_x = record_.x_m;
    od.start_y = od.last_y = record_.y_m;
    od.start_yaw = record_.yaw_rad;
  }
  od.distance_m += std::hypot(record_.x_m - od.last_x, record_.y_m - od.last_y);
  od.last_x = record_.x_m;
  od.last_y = record_.y_m;
  od.forward_m = (record_.x_m - od.start_x) * std::cos(od.start_yaw) +
                 (record_.y_m - od.start_y) * std::sin(od.start_yaw);
  od.final_height_m = record_.z_m;
  od.contact_ticks += record_.touched_obstacle ? 1 : 0;
  for (std::size_t i = 0; i < n_; ++i) od.movements += commands_[i] != 0 ? 1 : 0;
  if (od.last_reading.empty()) {
    od.first_lift_tick.assign(n_, -1);
    od.last_reading = record_.devices;
  }
  for (std::size_t i = 0; i < n_ && i < record_.devices.size(); ++i) {
    if (devices[i].type == schema::Device::CONTACT && od.first_lift_tick[i] < 0 &&
        od.last_reading[i] > 0.5 && record_.devices[i] <= 0.5) {
      od.first_lift_tick[i] = tick_;
    }
  }
  od.last_reading = record_.devices;

  const double pose[6] = {record_.x_m,      record_.y_m,       record_.z_m,
                          record_.roll_rad, record_.pitch_rad, record_.yaw_rad};
  uint64_t& digest = result_.trajectory_digest;
  digest = fnv1a(digest, pose, sizeof pose);
  digest = fnv1a(digest, record_.devices.data(), record_.devices.size() * sizeof(double));
  result_.trajectory.insert(result_.trajectory.end(),
                            {record_.x_m, record_.y_m, record_.z_m, record_.yaw_rad});
  if (start_->record_devices) {
    result_.device_trace.insert(result_.device_trace.end(), record_.devices.begin(),
                                record_.devices.end());
  }

  previous_.swap(outputs_);
  std::fill(have_output_.begin(), have_output_.end(), 0);
  output_count_ = 0;
  ++tick_;
  if (tick_ >= start_->ticks || task_->done()) {
    finish(true, "");
  } else if (real_time_) {
    // the next frame at its time on the wall clock
    stepped_ = true;
    frame_due_ = t0_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(tick_ * start_->control_period_s));
  } else {
    send_frame();
  }
}

void BridgeDriver::abandon(const std::string& why) {
  running_ = false;
  ++lost_;
  last_loss_ = "evaluation " + std::to_string(start_->evaluation) + " lost: " + why;
  result_ = EpisodeResult{};
  result_.society = society_;
  result_.evaluation = start_->evaluation;
  result_.ok = false;
  result_.lost = true;
  result_.error = why;
  result_.ticks = tick_;
  result_.ignored_samples = ignored_;
  answer();
}

void BridgeDriver::answer() {
  answered_ = result_.evaluation;
  endpoint_->send(result_);
}

void BridgeDriver::add_timing_measurements() {
  std::vector<double> ms;
  ms.reserve(jitter_s_.size());
  for (const double j : jitter_s_) ms.push_back(1e3 * j);
  std::sort(ms.begin(), ms.end());
  const auto quantile = [&](double q) {
    if (ms.empty()) return 0.0;
    return ms[std::min(ms.size() - 1, static_cast<std::size_t>(
                                          std::ceil(q * static_cast<double>(ms.size())) - 1))];
  };
  const double late =
      static_cast<double>(std::count_if(ms.begin(), ms.end(), [](double v) { return v > 1.0; }));
  uint64_t misses = 0;
  for (const uint64_t m : missed_) misses += m;
  result_.measurements.push_back({"rt_ticks_late", late});
  result_.measurements.push_back({"rt_jitter_p50_ms", quantile(0.5)});
  result_.measurements.push_back({"rt_jitter_p99_ms", quantile(0.99)});
  result_.measurements.push_back({"rt_jitter_max_ms", ms.empty() ? 0.0 : ms.back()});
  result_.measurements.push_back({"rt_deadline_misses", static_cast<double>(misses)});
  result_.measurements.push_back({"rt_late_outputs", static_cast<double>(late_outputs_)});
  result_.measurements.push_back({"rt_watchdog_hold_ticks", static_cast<double>(hold_ticks_)});
  // per IHU that missed, most misses first, as many as a result carries (kMaxMeasurements)
  const auto& devices = bridge_.devices();
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < n_; ++i) {
    if (missed_[i] > 0) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return missed_[a] > missed_[b]; });
  for (const std::size_t i : order) {
    if (result_.measurements.size() >= kMaxMeasurements) break;
    result_.measurements.push_back(
        {"rt_missed_" + devices[i].name, static_cast<double>(missed_[i])});
  }
}

void BridgeDriver::finish(bool ok, const std::string& error) {
  running_ = false;
  ++episodes_;
  result_.ok = ok;
  result_.error = error;
  result_.ticks = tick_;
  result_.ignored_samples = ignored_;
  if (ok) {
    const tasks::TaskOutcome outcome = task_->finish();
    const Odometry& od = *odometry_;
    result_.fitness = outcome.fitness;
    result_.measurements = {
        {"distance_m", od.distance_m},
        {"forward_m", od.forward_m},
        {"displacement_m", std::hypot(od.last_x - od.start_x, od.last_y - od.start_y)},
        {"final_height_m", od.final_height_m},
        {"obstacle_contact_ticks", od.contact_ticks},
        {"movements", od.movements},
        {"time_s", record_.time_s},
    };
    // CONTACT sensors touching at the end, then per device: a foot's first lift (the order
    // in which feet lift) and each joint's final angle
    const auto& devices = bridge_.devices();
    double down = 0;
    for (std::size_t i = 0; i < n_ && i < od.last_reading.size(); ++i) {
      if (devices[i].type == schema::Device::CONTACT) down += od.last_reading[i] > 0.5 ? 1 : 0;
    }
    result_.measurements.push_back({"contacts_down", down});
    result_.measurements.push_back(
        {"sensor_relay_error", od.relay_samples > 0 ? od.relay_error / od.relay_samples : 0.0});
    // each sensor IHU's own mean error (issue 16's per-IHU credit)
    for (std::size_t i = 0; i < n_; ++i) {
      if (devices[i].kind != DeviceKind::kSensor) continue;
      const double samples = i < od.device_relay_samples.size() ? od.device_relay_samples[i] : 0.0;
      result_.measurements.push_back(
          {"relay_error_" + devices[i].name, samples > 0 ? od.device_relay_error[i] / samples : 0.0});
    }
    for (std::size_t i = 0; i < n_ && i < od.last_reading.size(); ++i) {
      if (devices[i].type == schema::Device::CONTACT) {
        result_.measurements.push_back(
            {"first_lift_tick_" + devices[i].name, od.first_lift_tick[i]});
      }
    }
    for (std::size_t i = 0; i < n_ && i < od.last_reading.size(); ++i) {
      if (devices[i].type == schema::Device::JOINT_ANGLE) {
        result_.measurements.push_back({"final_" + devices[i].name + "_rad", od.last_reading[i]});
      }
    }
    result_.measurements.insert(result_.measurements.end(), outcome.measurements.begin(),
                                outcome.measurements.end());
    if (real_time_) add_timing_measurements();
  }
  answer();
}

}  // namespace ihu
