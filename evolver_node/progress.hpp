#pragma once
// Progress within a generation (issue 18): how many of its episodes are done, how fast they
// go and when the generation ends. On a terminal a live line, redrawn at most every half
// second; elsewhere (a log file, a pipe) a plain line every `period_s` (30 s unless
// IHU_PROGRESS_PERIOD_S says otherwise). Each plain line, and each generation, is also one
// JSON object in RUN_DIR/progress.jsonl. Thread-safe: in-process workers report from their
// own threads.

#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <ostream>
#include <string>
#include <vector>

namespace ihu::evolver {

class GenerationProgress {
 public:
  GenerationProgress(std::ostream& out, bool terminal, const std::filesystem::path& jsonl, double period_s);

  // A generation of `episodes` episodes begins (generations count from 1).
  void begin(int generation, std::size_t episodes);
  // `done` more episodes are done since the last report of `source` (a worker's index).
  void report(std::size_t source, std::size_t done_by_source);
  // The generation ended: the live line is cleared, and its figures go to the JSON file.
  void end(double best, double mean, double best_ever, double wall_s);

  // The period for lines off a terminal: IHU_PROGRESS_PERIOD_S if set (> 0), else 30 s.
  static double default_period_s();

 private:
  void print();

  std::ostream& out_;
  bool terminal_;
  std::ofstream jsonl_;
  double period_s_;
  std::mutex mutex_;
  int generation_ = 0;
  std::size_t total_ = 0;
  std::vector<std::size_t> done_;  // per source
  std::chrono::steady_clock::time_point started_{}, printed_{}, json_written_{};
  bool live_shown_ = false;
};

}  // namespace ihu::evolver
