#pragma once
// The bridge side of the tick protocol, for any Bridge (physics or a real robot). It
// announces the robot (manifest), waits until every IHU is up, and for each episode:
//   wait for EpisodeStart(E) and IhuReady(E) from every IHU;
//   for t = 0 .. ticks-1: send SensorFrame(t) (relay: with o(t-1)); wait IhuOutput(t) from
//   every IHU; turn actuator outputs into commands; advance the bridge one control period;
//   then send EpisodeResult(E) with the task's fitness and the episode's measurements.
// The episode ends early when the task is done (nothing more can change its outcome: a
// broken gait rule); EpisodeResult.ticks says how many ticks ran.
// Samples of another society, evaluation or tick are dropped and counted (ignored_samples).
// Recovery: the tick topics may be best-effort. If a tick makes no progress for
// `stall_timeout` (doubling, up to 1 s, while it stays stalled), on_idle() sends its frame
// again; IHUs answer a repeated frame with their last outputs (IhuUnit), so one lost sample
// costs a timeout, not the episode.
// Faults: an episode in hand that makes no progress for `abandon_after` (an IHU died, or never
// got its chromosome) is abandoned and answered `lost`, naming the silent IHUs, so the evolver
// asks again instead of waiting for its deadline. A new EpisodeStart replaces the episode in
// hand (the evolver only sends one when it has given up on the old one, e.g. after its own
// restart). Every second (kHeartbeat) the manifest is announced again with the evaluation in hand: the
// evolver's sign that the society lives. Any IhuReady marks its IHU up, so a restarted bridge
// finds its IHUs from their durable last samples.
// Real time (set_real_time; a robot, or a simulation paced like one): tick t's frame goes out at
// t0 + t control periods by the wall clock, t0 being tick 0's frame. The outputs heard within
// the deadline (a fraction of the period after the frame) count; an IHU that has not spoken by
// then holds (an actuator: the hold command; a sensor: its previous output in the relay
// frame), and the miss is counted for it; its late output is dropped. Lockstep's repeated
// frames are off; an episode is abandoned when no IHU at all has spoken for `abandon_after`.
// The episode's result then carries rt_ticks_late (frames sent more than 1 ms after their
// time), rt_jitter_p50_ms / p99 / max (send time against schedule), rt_deadline_misses,
// rt_late_outputs, rt_watchdog_hold_ticks and rt_missed_<device> per IHU that missed (most
// misses first, as many as fit in a result's kMaxMeasurements).
// Emergency stop: any participant of the pool may publish ihu/emergency_stop (bin/emergency_stop).
// Engaged (for this society or all): every actuator's torque off, the episode in hand answered
// lost, and every episode asked for answered lost until each source that engaged it released it;
// each event goes to the event log.
// The safety watchdog (real time; the robot file's `safety`): a tick is complete when every IHU
// answered by its deadline. After `hold_after_ticks` incomplete ticks in a row every actuator
// holds, whatever the IHUs that did answer say; after `torque_off_after_ticks` more the bridge
// turns every actuator's torque off and the episode is answered lost. Each event goes to the
// event log (the node prints it); the result counts rt_watchdog_hold_ticks.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "society/bridge.hpp"
#include "society/transport.hpp"
#include "tasks/task.hpp"

namespace ihu {

class BridgeDriver {
 public:
  BridgeDriver(uint32_t society, Wiring wiring, std::string host, Bridge& bridge);
  ~BridgeDriver();

  EndpointSpec endpoint_spec() const;
  // Attaches the endpoint and announces the robot.
  void attach(Endpoint* endpoint);
  void on_message(const Message& message);
  // Call now and then (every few ms) from the node's loop: re-sends a stalled frame.
  void on_idle(std::chrono::steady_clock::time_point now);
  void set_stall_timeout(std::chrono::milliseconds t) { stall_timeout_ = t; }
  void set_abandon_after(std::chrono::milliseconds t) { abandon_after_ = t; }
  // Real-time pacing with the outputs' deadline at `deadline_fraction` (0 < f <= 1) of the
  // control period after each frame; lockstep (the default) again with std::nullopt.
  void set_real_time(std::optional<double> deadline_fraction);
  bool real_time() const { return real_time_; }
  struct SafetyLimits {
    int hold_after_ticks = 3;
    int torque_off_after_ticks = 10;
  };
  void set_safety(SafetyLimits limits) { safety_ = limits; }
  // Where safety events (and nothing else) are told; default: nowhere.
  void set_event_log(std::function<void(const std::string&)> log) { event_log_ = std::move(log); }
  // Told after every tick's advance (recordings): what the bridge observed and the IHUs'
  // outputs of that tick, in device order. Default: nobody.
  using TickObserver = std::function<void(const TickRecord&, const std::vector<double>& outputs)>;
  void set_tick_observer(TickObserver observer) { tick_observer_ = std::move(observer); }
  uint64_t watchdog_torque_offs() const { return torque_offs_; }
  bool emergency_stopped() const { return !stopped_by_.empty(); }
  uint64_t emergency_stops() const { return emergency_stops_; }
  // When on_idle() is next due: a real-time frame or deadline, else within 10 ms.
  std::chrono::steady_clock::time_point next_wakeup() const;
  uint64_t resent_frames() const { return resent_frames_; }
  // episodes answered lost, and episodes replaced by a newer request; why the last was lost
  uint64_t lost_episodes() const { return lost_; }
  uint64_t replaced_episodes() const { return replaced_; }
  const std::string& last_loss() const { return last_loss_; }

  bool complete() const { return complete_; }
  bool running() const { return running_; }  // an episode's ticks are under way
  uint64_t ignored_samples() const { return ignored_; }
  uint64_t episodes() const { return episodes_; }

 private:
  void on_ready(const IhuReady& r);
  void on_start(const EpisodeStart& s);
  void on_output(const IhuOutput& o);
  void on_emergency_stop(const EmergencyStop& e);
  std::string stop_reason() const;  // who holds the emergency stop, "" if nobody
  void announce();
  bool in_hand() const;
  void try_begin();
  void send_frame();
  void finish(bool ok, const std::string& error);
  void step();           // every output in (or its deadline passed): actuate and advance
  void miss_deadline();  // real time: the IHUs not heard hold, and are counted
  void add_timing_measurements();
  void abandon(const std::string& why);
  void answer();  // sends result_ (done or lost) and remembers it as answered

  uint32_t society_;
  Wiring wiring_;
  std::string host_;
  Bridge& bridge_;
  Endpoint* endpoint_ = nullptr;
  std::size_t n_;

  std::vector<char> up_;                  // announced itself (evaluation 0)
  bool complete_ = false;
  std::vector<uint64_t> ready_for_;       // last evaluation each IHU holds a chromosome for

  std::optional<EpisodeStart> start_;     // the episode waiting or running
  bool running_ = false;
  uint32_t tick_ = 0;
  std::unique_ptr<tasks::Task> task_;
  std::vector<double> outputs_;           // o(tick_) as it arrives
  std::vector<char> have_output_;
  std::size_t output_count_ = 0;
  std::vector<double> previous_;          // o(tick_-1)
  std::vector<int> commands_;
  TickRecord record_;
  EpisodeResult result_;                  // being built / last sent
  struct Odometry;
  std::unique_ptr<Odometry> odometry_;

  SensorFrame frame_;                     // the frame of tick_, as sent
  // the last sign of progress of the episode in hand: its start, an IHU ready, a frame
  // sent, an output heard
  std::chrono::steady_clock::time_point progress_;
  std::chrono::steady_clock::time_point resent_;   // when frame_ was last sent
  std::chrono::milliseconds stall_timeout_{50};
  std::chrono::milliseconds stall_wait_{50};       // stall_timeout_, doubled per repeat
  std::chrono::milliseconds abandon_after_{5000};
  static constexpr std::chrono::milliseconds kHeartbeat{1000};
  std::chrono::steady_clock::time_point announced_;
  uint64_t resent_frames_ = 0;
  uint64_t answered_ = 0;                 // the last evaluation answered
  uint64_t lost_ = 0;
  uint64_t replaced_ = 0;
  std::string last_loss_;

  uint64_t ignored_ = 0;
  uint64_t episodes_ = 0;

  // real time
  bool real_time_ = false;
  double deadline_fraction_ = 0.5;
  bool stepped_ = false;  // tick_-1 is done; tick_'s frame waits for its time
  std::chrono::steady_clock::time_point t0_, frame_due_, deadline_;
  std::vector<double> jitter_s_;   // per frame after the first: sent minus due
  std::vector<uint64_t> missed_;   // per IHU, this episode
  uint64_t late_outputs_ = 0;
  bool tick_incomplete_ = false;   // this tick, some IHU missed its deadline

  // emergency stop: the sources that engaged it, with their reasons
  std::map<std::string, std::string> stopped_by_;
  uint64_t emergency_stops_ = 0;

  // the watchdog
  SafetyLimits safety_;
  std::function<void(const std::string&)> event_log_;
  TickObserver tick_observer_;
  int incomplete_run_ = 0;         // incomplete ticks in a row
  bool holding_ = false;
  uint64_t hold_ticks_ = 0;        // this episode
  uint64_t torque_offs_ = 0;
};

// FNV-1a over raw bytes; the trajectory digest of a result.
uint64_t fnv1a(uint64_t hash, const void* data, std::size_t size);
inline constexpr uint64_t kFnvOffset = 1469598103934665603ull;

}  // namespace ihu
