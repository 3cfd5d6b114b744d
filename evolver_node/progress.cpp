#include "evolver_node/progress.hpp"

#include <cstdlib>
#include <iomanip>
#include <numeric>
#include <sstream>

namespace ihu::evolver {

using Clock = std::chrono::steady_clock;

GenerationProgress::GenerationProgress(std::ostream& out, bool terminal, const std::filesystem::path& jsonl,
                                       double period_s)
    : out_(out), terminal_(terminal), period_s_(period_s) {
  if (!jsonl.empty()) jsonl_.open(jsonl, std::ios::app);
}

double GenerationProgress::default_period_s() {
  if (const char* e = std::getenv("IHU_PROGRESS_PERIOD_S")) {
    char* end = nullptr;
    const double v = std::strtod(e, &end);
    if (end != e && v > 0) return v;
  }
  return 30;
}

void GenerationProgress::begin(int generation, std::size_t episodes) {
  const std::lock_guard lock(mutex_);
  generation_ = generation;
  total_ = episodes;
  done_.clear();
  started_ = printed_ = json_written_ = Clock::now();
}

void GenerationProgress::report(std::size_t source, std::size_t done_by_source) {
  const std::lock_guard lock(mutex_);
  if (done_.size() <= source) done_.resize(source + 1, 0);
  done_[source] = done_by_source;
  const double since = std::chrono::duration<double>(Clock::now() - printed_).count();
  if (since >= (terminal_ ? 0.5 : period_s_)) print();
}

void GenerationProgress::print() {
  printed_ = Clock::now();
  const std::size_t done = std::accumulate(done_.begin(), done_.end(), std::size_t{0});
  const double elapsed = std::chrono::duration<double>(printed_ - started_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0;
  const double eta = rate > 0 ? static_cast<double>(total_ - std::min(done, total_)) / rate : 0;
  std::ostringstream line;
  line << std::fixed << std::setprecision(1) << "gen " << generation_ << ": " << done << "/" << total_
       << " episodes, " << rate << " episodes/s, ETA " << std::setprecision(0) << eta << " s";
  if (terminal_) {
    out_ << "\r" << line.str() << "\033[K" << std::flush;
    live_shown_ = true;
  } else {
    out_ << "         " << line.str() << std::endl;
  }
  // the JSON file gets the plain lines' cadence, also under a live line
  if (jsonl_.is_open() && (!terminal_ || std::chrono::duration<double>(printed_ - json_written_).count() >= period_s_)) {
    json_written_ = printed_;
    jsonl_ << std::fixed << std::setprecision(3) << "{\"type\":\"progress\",\"generation\":" << generation_
           << ",\"episodes_done\":" << done << ",\"episodes\":" << total_ << ",\"episodes_per_s\":" << rate
           << ",\"eta_s\":" << eta << ",\"elapsed_s\":" << elapsed << "}\n"
           << std::flush;
  }
}

void GenerationProgress::end(double best, double mean, double best_ever, double wall_s) {
  const std::lock_guard lock(mutex_);
  if (live_shown_) {
    out_ << "\r\033[K" << std::flush;
    live_shown_ = false;
  }
  if (jsonl_.is_open()) {
    jsonl_ << std::setprecision(17) << std::defaultfloat << "{\"type\":\"generation\",\"generation\":" << generation_
           << ",\"episodes\":" << total_ << ",\"best\":" << best << ",\"mean\":" << mean
           << ",\"best_ever\":" << best_ever << ",\"wall_s\":" << wall_s << "}\n"
           << std::flush;
  }
}

}  // namespace ihu::evolver
