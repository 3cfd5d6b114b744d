#pragma once
// The society's messages as plain structs. The DDS types in idl/society.idl mirror them and
// only dds/translate.cpp converts between the two. Every tick-path message carries
// (society, evaluation, tick): evaluation 0 means "no evaluation" (start-up announcements).

#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "society/network.hpp"
#include "society/robot_description.hpp"

namespace ihu {

inline constexpr int kMaxDevices = 64;

enum class Wiring : int { kMesh = 0, kRelay = 1 };
const char* wiring_name(Wiring w);
// Throws InputError naming `field` for anything but "mesh" or "relay".
Wiring parse_wiring(const std::string& text, const std::string& field);
// A pool is the set of societies and the evolver of one experiment on a DDS domain: every
// topic is partitioned by it, so pools never hear each other. Throws InputError naming
// `field` unless `text` is 1-32 letters, digits, '_' or '-'.
std::string parse_pool(const std::string& text, const std::string& field);

// Bridge -> all, durable: the robot's devices, and whether every IHU is up. Sent again every
// heartbeat period, so the evolver knows the society is alive and what it is doing.
struct Manifest {
  uint32_t society = 0;
  std::string robot;
  Wiring wiring = Wiring::kRelay;
  std::string host;
  bool complete = false;
  std::vector<DeviceInfo> devices;
  uint64_t evaluation = 0;  // the episode in hand (waiting for its IHUs or running), 0: idle
  uint64_t answered = 0;    // the last evaluation answered, 0: none
};

// Bridge -> IHUs at the start of tick t.
struct SensorFrame {
  uint32_t society = 0;
  uint64_t evaluation = 0;
  uint32_t tick = 0;
  std::vector<double> sensors;  // raw readings s(t), device units, one per device
  std::vector<double> outputs;  // relay wiring: o(t-1) per device; empty in the mesh wiring
};

// IHU -> bridge (and every IHU in the mesh wiring): o_i(t), quantised.
struct IhuOutput {
  uint32_t society = 0;
  uint64_t evaluation = 0;
  uint32_t tick = 0;
  uint16_t device = 0;
  double value = 0;
};

// Evolver -> one IHU.
struct ChromosomePush {
  uint32_t society = 0;
  uint64_t evaluation = 0;
  uint16_t device = 0;
  NetworkKind kind = NetworkKind::kFeedForward;
  int hidden = 0;
  std::vector<double> weights;
};

// IHU -> bridge: holds the chromosome of `evaluation` (0: just up).
struct IhuReady {
  uint32_t society = 0;
  uint64_t evaluation = 0;
  uint16_t device = 0;
};

// An episode's ticks are bounded: a bridge keeps every tick's trajectory (and a gait record's
// readings) in memory. The evolver refuses longer experiments; a bridge refuses longer
// episodes.
inline constexpr uint32_t kMaxEpisodeTicks = 1000000;
// The control period and physics substeps an episode may ask for (the evolver refuses other
// experiments, a bridge other requests).
inline constexpr double kMinControlPeriod_s = 1e-4, kMaxControlPeriod_s = 1.0;
inline constexpr int kMaxSubsteps = 10000;
// The most weights a ChromosomePush carries (idl/society.idl: sequence<double, 8192>).
inline constexpr int kMaxChromosomeWeights = 8192;
// The most measurements an EpisodeResult carries (idl/society.idl: sequence<Measurement, 256>).
// The bridge reports 9 of its own and the walk 9; per sensor the bridge one (its relay error)
// and one more for a CONTACT or JOINT_ANGLE sensor, the walk three more per paw (lifts, steps,
// fault share) and two per joint angle (fault share, swings). robot_description refuses a
// robot whose count, so reckoned (measurements_for), exceeds kMaxMeasurements.
inline constexpr std::size_t kMaxMeasurements = 256;
inline constexpr std::size_t kFixedMeasurements = 24;

// How a simulating bridge integrates an episode (idl/experiment.proto PhysicsConfig, whose
// defaults these are); a bridge to real hardware ignores it. The limits are what the evolver
// and a bridge accept.
struct PhysicsSettings {
  int solver_iterations = 10;             // sequential-impulse iterations per physics step
  // a step's iterations stop once the squared residual of one is at most this (0: never)
  double solver_residual_threshold = 0;
  double contact_erp = 0.2;               // share of a contact's penetration corrected per step
  double collision_margin_m = 0.0005;     // margin around box and cylinder shapes
};
inline constexpr int kMaxSolverIterations = 1000;
inline constexpr double kMaxSolverResidualThreshold = 1.0;
inline constexpr double kMaxCollisionMargin_m = 0.1;

// Evolver -> bridge.
struct EpisodeStart {
  uint32_t society = 0;
  uint64_t evaluation = 0;
  uint64_t seed = 0;
  std::string task;
  uint32_t ticks = 0;
  double control_period_s = 0.032;
  int substeps = 16;
  PhysicsSettings physics;
  std::string pose;
  bool place = false;  // override the pose's position
  double x_m = 0;
  double y_m = 0;
  double yaw_rad = 0;
  // a start-pose schedule's stage: the joints start `blend` (0..1) of the way from `pose`'s
  // toward `blend_pose`'s angles, the robot resting on the ground (none if empty)
  std::string blend_pose;
  double blend = 0;
  // steady_clock of the evolver when it sent the request, in ns (the same clock as the
  // bridge's only on one host: for the dispatch latency benchmark, never for a result)
  uint64_t dispatched_ns = 0;
  // bit i-1 switches the task's rule i on (the walk task's gait rules; other tasks have none)
  uint32_t rules = 0;
  // tasks that judge contacts (the walk): ticks a contact reading must hold a new state
  // before it counts (1: none; TaskConfig.contact_debounce_ticks)
  uint32_t contact_debounce_ticks = 1;
  // answer with every device's raw reading after every tick (gait analysis)
  bool record_devices = false;
  // a task with rules judges the whole episode: no early end at a broken rule (the walk's
  // soft rules, task.shaping.soft_rules_weight)
  bool run_to_end = false;
};

struct Measurement {
  std::string name;
  double value = 0;
};

// Bridge -> evolver.
struct EpisodeResult {
  uint32_t society = 0;
  uint64_t evaluation = 0;
  uint32_t ticks = 0;
  double fitness = 0;
  bool ok = true;
  // not run (an IHU went silent, or a newer request replaced it): the evaluation is to be
  // asked again, here or elsewhere; ok is false and error says why
  bool lost = false;
  std::string error;
  uint64_t trajectory_digest = 0;
  uint64_t ignored_samples = 0;
  // from dispatched_ns to the first frame, on the bridge's clock: wall time, kept out of the
  // measurements so it never reaches a result file
  double first_tick_latency_s = 0;
  std::vector<Measurement> measurements;
  std::vector<double> trajectory;  // x_m, y_m, z_m, yaw_rad of the base after every tick
  // record_devices: tick after tick, every device's raw reading (ticks x devices)
  std::vector<double> device_trace;

  // Value of a named measurement, or `fallback`.
  double measurement(const std::string& name, double fallback = 0) const;
};

// Anyone in the pool -> every bridge of the pool (or one society's): engaged, every actuator's
// torque goes off, the episode in hand is lost and no episode runs until a release (engaged
// false) from the same source. Durable while its writer runs: a bridge that starts during a held
// stop (bin/emergency_stop --hold) hears it.
inline constexpr uint32_t kAllSocieties = 0xFFFFFFFF;
struct EmergencyStop {
  uint32_t society = kAllSocieties;  // one society's bridge, or every one
  bool engaged = true;
  std::string source;                // who: a host and program, for the log
  std::string reason;
};

using Message = std::variant<Manifest, SensorFrame, IhuOutput, ChromosomePush, IhuReady,
                             EpisodeStart, EpisodeResult, EmergencyStop>;

// One DDS topic per alternative, in the variant's order.
enum class Topic : int {
  kManifest = 0,
  kFrame,
  kOutput,
  kChromosome,
  kReady,
  kEpisodeStart,
  kEpisodeResult,
  kEmergencyStop,
};
inline constexpr int kTopicCount = 8;

inline Topic topic_of(const Message& m) { return static_cast<Topic>(m.index()); }
const char* topic_name(Topic t);
uint32_t society_of(const Message& m);

}  // namespace ihu
