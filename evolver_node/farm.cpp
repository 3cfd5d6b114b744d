#include "evolver_node/farm.hpp"

#include "society/shutdown_signal.hpp"

#include <algorithm>
#include <chrono>
#include <deque>
#include <iostream>
#include <stdexcept>

namespace ihu::evolver {

using Clock = std::chrono::steady_clock;

FarmOptions dds_farm_options(const std::string& robot) {
  FarmOptions o;
  o.robot = robot;
  o.lease = std::chrono::milliseconds(4000);  // four heartbeats
  return o;
}

struct Farm::Society {
  Manifest manifest;
  std::unique_ptr<Endpoint> endpoint;  // opened from the caller's thread, never a receiver
  bool alive = true;
  uint64_t busy = 0;                   // evaluation id in flight, 0 when idle
  Clock::time_point deadline;
  Clock::time_point sent;              // when `busy` was dispatched
  Clock::time_point heard;             // the last manifest
  Clock::time_point rest_until;

  bool ready() const {
    return endpoint && alive && busy == 0 && Clock::now() >= rest_until &&
           endpoint->matched_readers(Topic::kChromosome) >= static_cast<int>(manifest.devices.size()) &&
           endpoint->matched_readers(Topic::kEpisodeStart) >= 1;
  }
};

Farm::Farm(Fabric& fabric, FarmOptions options)
    : fabric_(fabric), options_(std::move(options)),
      // evaluation ids unique across evolver restarts, so a bridge never mistakes a new
      // evaluation for one it already answered
      next_evaluation_(static_cast<uint64_t>(
                           std::chrono::system_clock::now().time_since_epoch().count()) &
                       0x00ffffffffffff00ull) {
  EndpointSpec spec;
  spec.name = "evolver:announcements";
  spec.hears = {Topic::kManifest};
  announcements_ = fabric_.open(spec, [this](const Message& m) {
    if (const auto* manifest = std::get_if<Manifest>(&m)) on_manifest(*manifest);
  });
  announcements_->start();
}

Farm::~Farm() {
  // endpoints first: no receiver may run on a half-destroyed farm
  announcements_.reset();
  for (auto& [id, s] : societies_) s->endpoint.reset();
}

void Farm::on_manifest(const Manifest& m) {
  if (m.robot != options_.robot) {
    foreign_.insert({m.robot, m.society});
    counters_.foreign_societies = foreign_.size();
    return;
  }
  auto& slot = societies_[m.society];
  if (!slot) slot = std::make_unique<Society>();
  slot->manifest = m;
  slot->heard = Clock::now();
  if (!slot->alive && m.complete) {
    slot->alive = true;
    ++counters_.returned;
    std::clog << "farm: society " << m.society << " (host " << m.host << ") heard again; back in use"
              << std::endl;
    if (batch_ != nullptr) dispatch();
  }
}

void Farm::wait_for_societies(std::size_t count, std::chrono::milliseconds timeout,
                              std::chrono::milliseconds stall) {
  if (timeout.count() <= 0) timeout = options_.discovery_timeout;
  const auto deadline = Clock::now() + timeout;
  // the readers matched so far in the joined societies, and when that count last grew
  int matched = 0;
  auto progress = Clock::now();
  for (;;) {
    std::size_t ready = 0;
    int now_matched = 0;
    bool joined_unready = false;  // a society whose endpoint is open is not ready yet
    // societies to open, and their manifests as they were: the map and the manifests change
    // on DDS threads (heartbeats), so they are read only inside spin_until
    struct Joining {
      uint32_t id;
      Society* society;
      Manifest manifest;
    };
    std::vector<Joining> to_open;
    fabric_.spin_until(
        [&] {
          ready = 0;
          now_matched = 0;
          joined_unready = false;
          to_open.clear();
          for (const auto& [id, s] : societies_) {
            if (s->manifest.complete && !s->endpoint) to_open.push_back({id, s.get(), s->manifest});
            ready += s->ready() ? 1 : 0;
            if (s->endpoint) {
              now_matched += s->endpoint->matched_readers(Topic::kChromosome) +
                             s->endpoint->matched_readers(Topic::kEpisodeStart);
              joined_unready = joined_unready || !s->ready();
            }
          }
          return ready >= count || !to_open.empty() || StopOnSignal::requested();
        },
        std::chrono::milliseconds(100));
    if (StopOnSignal::requested()) throw Stopped();  // asked to stop while societies join
    // open endpoints here, on the caller's thread, not inside a DDS listener
    for (const Joining& joining : to_open) {
      const uint32_t id = joining.id;
      Society* s = joining.society;
      EndpointSpec spec;
      spec.name = "evolver:society" + std::to_string(id);
      spec.society = id;
      spec.robot = options_.robot;
      spec.hears = {Topic::kEpisodeResult};
      spec.says = {Topic::kChromosome, Topic::kEpisodeStart};
      auto endpoint = fabric_.open(spec, [this](const Message& m) {
        if (const auto* r = std::get_if<EpisodeResult>(&m)) on_result(*r);
      });
      endpoint->start();
      fabric_.spin_until([&] { s->endpoint = std::move(endpoint); return true; }, std::chrono::milliseconds(0));
      const Manifest& m = joining.manifest;
      std::clog << "farm: society " << id << " (" << m.robot << ", " << wiring_name(m.wiring)
                << ", host " << m.host << ", " << m.devices.size() << " IHUs) joined" << std::endl;
    }
    if (ready >= count) return;
    if (now_matched > matched || !to_open.empty()) {
      matched = now_matched;
      progress = Clock::now();
    }
    const bool stalled = stall.count() > 0 && joined_unready && Clock::now() - progress > stall;
    if (Clock::now() > deadline || stalled) {
      // what each joined society still lacks: the IHUs and the bridge the evolver has not matched
      std::string lacking;
      fabric_.spin_until(
          [&] {
            if (societies_.empty()) lacking = "; no society's manifest heard";
            for (const auto& [id, s] : societies_) {
              if (!s->endpoint || s->ready()) continue;
              lacking += "; society " + std::to_string(id) + ": chromosome readers of " +
                         std::to_string(s->endpoint->matched_readers(Topic::kChromosome)) + " of " +
                         std::to_string(s->manifest.devices.size()) +
                         " IHUs and the bridge's episode start " +
                         (s->endpoint->matched_readers(Topic::kEpisodeStart) >= 1 ? "" : "not ") +
                         "matched";
            }
            return true;
          },
          std::chrono::milliseconds(0));
      const std::string found = std::to_string(ready) + " of " + std::to_string(count) +
                                " complete societies of robot " + options_.robot;
      if (stalled) {
        throw std::runtime_error(found + ": nothing new matched for " +
                                 std::to_string(stall.count() / 1000) + " s" + lacking);
      }
      throw std::runtime_error(found + " after " + std::to_string(timeout.count() / 1000) + " s" +
                               lacking);
    }
  }
}

std::vector<ChromosomePush> chromosome_pushes(const EvaluationRequest& request, uint32_t society,
                                              uint64_t evaluation) {
  std::vector<ChromosomePush> pushes;
  for (std::size_t d = 0; d < request.weights.size(); ++d) {
    ChromosomePush push;
    push.society = society;
    push.evaluation = evaluation;
    push.device = static_cast<uint16_t>(d);
    push.kind = request.kind;
    push.hidden = request.hidden[d];
    push.weights = request.weights[d];
    pushes.push_back(std::move(push));
  }
  return pushes;
}

void Farm::dispatch() {
  for (auto& [id, s] : societies_) {
    if (pending_.empty()) return;
    if (!s->ready()) continue;
    const std::size_t index = pending_.front();
    pending_.erase(pending_.begin());
    const EvaluationRequest& request = (*batch_)[index];
    const uint64_t evaluation = next_evaluation_++;
    for (const ChromosomePush& push : chromosome_pushes(request, id, evaluation))
      s->endpoint->send(push);
    EpisodeStart start = request.episode;
    start.society = id;
    start.evaluation = evaluation;
    start.dispatched_ns = static_cast<uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count());
    s->endpoint->send(start);
    s->busy = evaluation;
    s->sent = Clock::now();
    s->deadline = s->sent + options_.deadline_base +
                  std::chrono::duration_cast<Clock::duration>(options_.deadline_per_tick * start.ticks);
    in_flight_[evaluation] = index;
    ++counters_.dispatched;
  }
}

void Farm::on_result(const EpisodeResult& r) {
  const auto it = in_flight_.find(r.evaluation);
  if (it == in_flight_.end() || batch_ == nullptr) {
    ++counters_.late_results;
    return;
  }
  const std::size_t index = it->second;
  auto s = societies_.find(r.society);
  if (s == societies_.end() || s->second->busy != r.evaluation) {
    ++counters_.late_results;  // an answer from a society that was not asked: not ours
    return;
  }
  if (r.lost) {
    ++counters_.lost;
    take_back(r.society, *s->second, "lost evaluation " + std::to_string(r.evaluation) + " (" + r.error + ")",
              false);
    s->second->rest_until = Clock::now() + options_.rest_after_loss;
    dispatch();
    return;
  }
  in_flight_.erase(it);
  s->second->busy = 0;
  first_tick_latency_s_.push_back(r.first_tick_latency_s);
  if (!r.ok) {
    failure_ = "society " + std::to_string(r.society) + ": episode failed: " + r.error;
  }
  results_[index] = r;
  done_[index] = 1;
  ++done_count_;
  dispatch();
}

void Farm::take_back(uint32_t id, Society& s, const std::string& why, bool dead) {
  const auto it = in_flight_.find(s.busy);
  std::clog << "farm: society " << id << " " << why << "; evaluation re-sent" << (dead ? "; society given up until heard again" : "")
            << std::endl;
  if (it != in_flight_.end()) {
    const std::size_t index = it->second;
    in_flight_.erase(it);
    pending_.insert(pending_.begin(), index);
    if (++losses_[index] >= options_.max_losses) {
      failure_ = "evaluation of request " + std::to_string(index) + " lost " + std::to_string(losses_[index]) +
                 " times; the last: society " + std::to_string(id) + " " + why;
    }
  }
  s.busy = 0;
  if (dead) s.alive = false;
}

void Farm::check_liveness() {
  const auto now = Clock::now();
  using std::chrono::duration_cast;
  using std::chrono::milliseconds;
  for (auto& [id, s] : societies_) {
    if (!s->endpoint) continue;
    const bool silent = options_.lease.count() > 0 && now - s->heard > options_.lease;
    if (s->busy != 0) {
      if (now >= s->deadline) {
        ++counters_.timeouts;
        take_back(id, *s, "did not answer evaluation " + std::to_string(s->busy) + " by its deadline", true);
      } else if (silent) {
        ++counters_.silent;
        take_back(id, *s,
                  "silent for " + std::to_string(duration_cast<milliseconds>(now - s->heard).count()) +
                      " ms during evaluation " + std::to_string(s->busy),
                  true);
      } else if (options_.lease.count() > 0 && now - s->sent > options_.lease && s->heard - s->sent > options_.lease / 2 &&
                 s->manifest.evaluation != s->busy) {
        // heartbeats since the dispatch, and none says the evaluation is in hand: its start
        // or chromosomes went nowhere (e.g. to a process that died before it was
        // undiscovered), or its answer was lost on the way
        ++counters_.lost;
        take_back(id, *s,
                  s->manifest.answered == s->busy
                      ? "answered evaluation " + std::to_string(s->busy) + " but the answer never came"
                      : "did not take up evaluation " + std::to_string(s->busy),
                  false);
        s->rest_until = now + options_.rest_after_loss;
      }
    } else if (silent && s->alive) {
      s->alive = false;
      std::clog << "farm: society " << id << " silent for "
                << duration_cast<milliseconds>(now - s->heard).count() << " ms; given up until heard again"
                << std::endl;
    }
  }
  const bool any = std::any_of(societies_.begin(), societies_.end(),
                               [](const auto& kv) { return kv.second->alive && kv.second->endpoint; });
  if (any) {
    none_alive_ = false;
  } else if (!none_alive_) {
    none_alive_ = true;
    none_alive_since_ = now;
  } else if (now - none_alive_since_ > options_.discovery_timeout) {
    failure_ = "no society of robot " + options_.robot + " answered for " +
               std::to_string(options_.discovery_timeout.count() / 1000) + " s";
  }
}

std::vector<EpisodeResult> Farm::run(const std::vector<EvaluationRequest>& requests) {
  fabric_.spin_until(
      [&] {
        batch_ = &requests;
        results_.assign(requests.size(), EpisodeResult{});
        done_.assign(requests.size(), 0);
        losses_.assign(requests.size(), 0);
        pending_.clear();
        for (std::size_t i = 0; i < requests.size(); ++i) pending_.push_back(i);
        in_flight_.clear();
        done_count_ = 0;
        failure_.clear();
        dispatch();
        return true;
      },
      std::chrono::milliseconds(0));
  for (;;) {
    const bool finished = fabric_.spin_until(
        [&] {
          // the in-process bus asks between deliveries: the clock is read every 64th time
          if (progress_ && (++progress_polls_ & 63u) == 0) {
            const auto now = std::chrono::steady_clock::now();
            if (now - progress_at_ > std::chrono::milliseconds(200)) {
              progress_at_ = now;
              progress_(done_count_);
            }
          }
          return done_count_ == requests.size() || !failure_.empty() || StopOnSignal::requested();
        },
        std::chrono::milliseconds(200));
    if (progress_) progress_(done_count_);
    if (finished && !StopOnSignal::requested()) break;
    if (StopOnSignal::requested()) {
      // a signal asked the program to stop: drop the batch (a resume repeats the generation)
      fabric_.spin_until([&] { batch_ = nullptr; return true; }, std::chrono::milliseconds(0));
      throw Stopped();
    }
    // deadlines and heartbeats: a silent society loses its evaluation, which goes elsewhere
    fabric_.spin_until(
        [&] {
          check_liveness();
          dispatch();
          return true;
        },
        std::chrono::milliseconds(0));
  }
  std::string failure;
  fabric_.spin_until([&] { failure = failure_; batch_ = nullptr; return true; }, std::chrono::milliseconds(0));
  if (!failure.empty()) throw std::runtime_error(failure);
  return results_;
}

}  // namespace ihu::evolver
