#pragma once
// The evolution loop: the experiment's optimiser (ESP, CoSyNE or CMA-ES) over every IHU
// network of the robot at once, evaluated by any
// Evaluator (DDS societies, or the in-process composition). Writes into the run directory:
//   generations.csv  one line per generation (deterministic: no wall times)
//   best_trials.csv  per generation, the measurements of its best trial (deterministic)
//   timing.csv       wall time and evaluations per second per generation
//   champion.pbtxt   the best society so far
//   fitness.svg      best, mean and best-ever fitness per generation
//   checkpoint.pb    everything needed to continue (and checkpoint.previous.pb), written
//                    after each generation's lines; `resume` continues from it and the files
//                    end byte-identical to an uninterrupted run's

#include <filesystem>
#include <functional>
#include <ostream>
#include <vector>

#include "evolver_node/esp/esp.hpp"
#include "evolver_node/farm.hpp"
#include "experiment.pb.h"
#include "society/robot_description.hpp"

namespace ihu::evolver {

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  // Result i answers request i.
  virtual std::vector<EpisodeResult> evaluate(const std::vector<EvaluationRequest>& requests) = 0;
  // Called during evaluate() with the episodes done so far by one source (a worker's index:
  // sources count separately), from the source's thread. Optional.
  virtual void set_progress(std::function<void(std::size_t source, std::size_t done)>) {}
};

class FarmEvaluator : public Evaluator {
 public:
  explicit FarmEvaluator(Farm& farm) : farm_(farm) {}
  std::vector<EpisodeResult> evaluate(const std::vector<EvaluationRequest>& r) override {
    return farm_.run(r);
  }
  void set_progress(std::function<void(std::size_t, std::size_t)> progress) override {
    farm_.set_progress([progress](std::size_t done) { progress(0, done); });
  }

 private:
  Farm& farm_;
};

struct EvolutionOptions {
  std::filesystem::path run_dir;
  std::ostream* progress = nullptr;  // one line per generation
  // Continue from this checkpoint (its experiment must be the one passed to evolve()).
  std::filesystem::path resume_from;
  // the output is a terminal: a live progress line within each generation (else a plain line
  // every 30 s, evolver_node/progress.hpp)
  bool terminal = false;
};

struct EvolutionSummary {
  int generations = 0;
  double best_fitness = 0;
  int best_generation = 0;
  double wall_s = 0;
  uint64_t evaluations = 0;
  std::filesystem::path champion_file;
  std::vector<esp::GenerationStats> history;
};

// Writes the fitness plot of a run from its per-generation history (`optimizer`: its label,
// "ESP", "CoSyNE", "CMA-ES", for the title).
void write_fitness_plot(const std::filesystem::path& file, const std::string& robot,
                        const std::vector<esp::GenerationStats>& history, const std::string& optimizer = "ESP");
// Draws RUN_DIR/best_trials.svg from RUN_DIR/best_trials.csv: per generation, the best trial's
// fitness and, where the task reports them, final height, movement commands and feet down (for
// a task with rules: forward distance, mean trunk height and the rules on).
void write_best_trials_plot(const std::filesystem::path& run_dir, const std::string& robot);
// RUN_DIR/rules.svg from RUN_DIR/rules.csv (a task with rules): the fraction of each
// generation's episodes that kept every rule on or broke each rule, and the median tick of a
// break and episode length.
void write_rules_plot(const std::filesystem::path& run_dir, const std::string& robot);
// schedule.svg from schedule.csv (task.start_schedule): each generation's best, its best
// trial from the task's start, the champion, and the stage.
void write_schedule_plot(const std::filesystem::path& run_dir, const std::string& robot);
// Reads a run directory's generations.csv; throws InputError for a malformed file.
std::vector<esp::GenerationStats> read_generations_csv(const std::filesystem::path& file);

EvolutionSummary evolve(const schema::Experiment& experiment, const RobotDescription& robot,
                        Evaluator& evaluator, const EvolutionOptions& options);

}  // namespace ihu::evolver
