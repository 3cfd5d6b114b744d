#pragma once
// The evolver's side of the society protocol: it finds the societies of a robot by their
// manifests and hands evaluations to idle ones. For each evaluation it pushes one chromosome
// per IHU and an EpisodeStart to the bridge, then collects the EpisodeResult, keyed by
// evaluation id. Results come back in request order, whichever society ran which request,
// so the outcome does not depend on how many societies there are or which answered first.
// Faults: an evaluation goes back to the queue (and to the next idle society, under a new
// evaluation id) when its society answers it `lost`, does not take it up, falls silent
// (no heartbeat manifest for `lease`) or misses the episode's deadline. A silent or late
// society is not used until it is heard again (a restarted bridge announces itself).
// Late or duplicate results are dropped and counted; nothing is counted twice.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "society/messages.hpp"
#include "society/transport.hpp"

namespace ihu::evolver {

struct EvaluationRequest {
  std::vector<std::vector<double>> weights;  // per device, in device order
  NetworkKind kind = NetworkKind::kFeedForward;
  std::vector<int> hidden;                   // hidden units per device's network
  EpisodeStart episode;                      // society and evaluation are filled by the farm
};

// The chromosome pushes that send `request` to society `society` as evaluation `evaluation`,
// one per device, in device order (then its EpisodeStart follows).
std::vector<ChromosomePush> chromosome_pushes(const EvaluationRequest& request, uint32_t society,
                                              uint64_t evaluation);

struct FarmOptions {
  std::string robot;
  // how long to wait for the societies at start-up, and for one to come back when none is left
  std::chrono::milliseconds discovery_timeout{60000};
  // deadline of one episode = base + per_tick * ticks
  std::chrono::milliseconds deadline_base{20000};
  std::chrono::microseconds deadline_per_tick{20000};
  // liveness, for societies that can die (processes): a society not heard for `lease` is
  // taken for dead, and one that has not taken up its evaluation `lease` after it was sent
  // loses it. 0 turns both off (in-process societies have no heartbeat and cannot die).
  std::chrono::milliseconds lease{0};
  // a society that lost an evaluation rests this long before it gets another (time for a
  // restarted IHU to be discovered)
  std::chrono::milliseconds rest_after_loss{1000};
  // a request lost this many times fails the run
  int max_losses = 20;
};

// The liveness settings for DDS societies (bridges beat every second).
FarmOptions dds_farm_options(const std::string& robot);

struct FarmCounters {
  uint64_t dispatched = 0;
  uint64_t late_results = 0;   // unknown, duplicate or timed-out evaluation ids
  uint64_t timeouts = 0;       // episodes past their deadline
  uint64_t silent = 0;         // evaluations of a society that fell silent
  uint64_t lost = 0;           // evaluations answered lost, or never taken up
  uint64_t returned = 0;       // societies heard again after being given up
  uint64_t foreign_societies = 0;  // societies of another robot, never used
};

class Farm {
 public:
  Farm(Fabric& fabric, FarmOptions options);
  ~Farm();

  // Waits for `count` complete societies of the robot, at most `timeout` (0: the options'
  // discovery_timeout); throws std::runtime_error on timeout. With `stall` > 0 it also gives up
  // when the societies that joined have matched no further reader of the evolver for that long
  // while some are still unmatched (a stuck DDS-Security handshake, docs/security.md).
  void wait_for_societies(std::size_t count,
                          std::chrono::milliseconds timeout = std::chrono::milliseconds(0),
                          std::chrono::milliseconds stall = std::chrono::milliseconds(0));

  // Runs every request; result i answers request i. Throws std::runtime_error if no society
  // is left or an episode failed on the bridge.
  std::vector<EpisodeResult> run(const std::vector<EvaluationRequest>& requests);

  // Called (from run's thread) with the episodes of the batch done so far, about every 0.2 s.
  void set_progress(std::function<void(std::size_t done)> progress) { progress_ = std::move(progress); }

  const FarmCounters& counters() const { return counters_; }
  // per answered evaluation, from its dispatch to its first tick (wall time, one host)
  const std::vector<double>& first_tick_latencies() const { return first_tick_latency_s_; }

 private:
  struct Society;
  void on_manifest(const Manifest& m);
  void on_result(const EpisodeResult& r);
  void dispatch();
  void check_liveness();
  // puts the evaluation in flight at society s back in the queue; `dead`: s is not used
  // until heard again
  void take_back(uint32_t id, Society& s, const std::string& why, bool dead);

  Fabric& fabric_;
  FarmOptions options_;
  std::unique_ptr<Endpoint> announcements_;
  std::map<uint32_t, std::unique_ptr<Society>> societies_;

  // the batch being run (touched only in the fabric's serialised context)
  const std::vector<EvaluationRequest>* batch_ = nullptr;
  std::vector<EpisodeResult> results_;
  std::vector<char> done_;
  std::vector<int> losses_;                 // per request
  std::vector<std::size_t> pending_;        // request indices not yet dispatched
  std::map<uint64_t, std::size_t> in_flight_; // evaluation id -> request index
  std::size_t done_count_ = 0;
  std::string failure_;
  std::chrono::steady_clock::time_point none_alive_since_{};
  bool none_alive_ = false;
  std::set<std::pair<std::string, uint32_t>> foreign_;
  uint64_t next_evaluation_;
  FarmCounters counters_;
  std::vector<double> first_tick_latency_s_;
  std::function<void(std::size_t)> progress_;
  std::chrono::steady_clock::time_point progress_at_{};
  unsigned progress_polls_ = 0;
};

}  // namespace ihu::evolver
