#include "evolver_node/evolution.hpp"

#include "evolver_node/progress.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>

#include "evolver_node/champion.hpp"
#include "evolver_node/checkpoint.hpp"
#include "evolver_node/experiment.hpp"
#include "evolver_node/svg_plot.hpp"
#include "society/exact_text.hpp"
#include "society/input_error.hpp"
#include "society/text_proto.hpp"
#include "tasks/task.hpp"

namespace ihu::evolver {
void write_fitness_plot(const std::filesystem::path& file, const std::string& robot,
                        const std::vector<esp::GenerationStats>& history,
                        const std::string& optimizer) {
  PlotSeries best{"best of generation", "#1f77b4", {}};
  PlotSeries mean{"mean of generation", "#999999", {}};
  PlotSeries ever{"best so far", "#d62728", {}};
  for (const auto& g : history) {
    best.y.push_back(g.best);
    mean.y.push_back(g.mean);
    ever.y.push_back(g.best_ever);
  }
  write_file_atomically(
      file, line_plot_svg(optimizer + " on " + robot, "generation", "fitness", {best, mean, ever}));
}

void write_best_trials_plot(const std::filesystem::path& run_dir, const std::string& robot) {
  const auto file = run_dir / "best_trials.csv";
  std::istringstream in(read_file(file));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::stringstream header(line); std::getline(header, line, ',');) names.push_back(line);
  std::vector<std::vector<double>> columns(names.size());
  for (int row = 2; std::getline(in, line); ++row) {
    std::stringstream fields(line);
    std::string field;
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (!std::getline(fields, field, ',')) {
        throw InputError(file.string(), "line " + std::to_string(row),
                         "fewer fields than the header", line);
      }
      columns[c].push_back(std::strtod(field.c_str(), nullptr));
    }
  }
  struct Panel {
    const char* column;
    const char* label;
    const char* colour;
  };
  const std::vector<Panel> posture = {{"fitness", "fitness", "#1f77b4"},
                                      {"final_height_m", "final height (m)", "#2ca02c"},
                                      {"movements", "movement commands", "#d62728"},
                                      {"contacts_down", "feet down at the end", "#9467bd"}};
  // a task with rules (the walk): what it scores and which rules were on
  const std::vector<Panel> walk = {{"fitness", "fitness", "#1f77b4"},
                                   {"walk_forward_m", "forward distance (m)", "#2ca02c"},
                                   {"walk_height_m", "mean trunk height (m)", "#9467bd"},
                                   {"rules_on", "rules on", "#d62728"}};
  const bool has_rules = std::find(names.begin(), names.end(), "rules_on") != names.end();
  std::vector<std::string> svgs;
  for (const Panel& p : has_rules ? walk : posture) {
    const auto at = std::find(names.begin(), names.end(), p.column);
    if (at == names.end()) continue;
    std::vector<double> y = columns[static_cast<std::size_t>(at - names.begin())];
    if (std::string(p.column) == "rules_on") {
      for (double& v : y)
        v = std::popcount(static_cast<unsigned>(v));  // rules switch on in order: count them
    }
    svgs.push_back(line_plot_svg(robot + ": best trial of each generation", "generation", p.label,
                                 {{p.label, p.colour, y}}));
  }
  write_file_atomically(run_dir / "best_trials.svg", stacked_svg(svgs));
}

void write_schedule_plot(const std::filesystem::path& run_dir, const std::string& robot) {
  const auto file = run_dir / "schedule.csv";
  std::istringstream in(read_file(file));
  std::string line;
  std::getline(in, line);  // header
  PlotSeries best{"best, stage's start", "#1f77b4", {}};
  PlotSeries task{"that trial, task's start", "#ff7f0e", {}};
  PlotSeries champion{"champion, task's start", "#2ca02c", {}};
  PlotSeries stage{"stage", "#7f7f7f", {}};
  long first = -1;
  for (int row = 2; std::getline(in, line); ++row) {
    long generation = 0;
    int s = 0;
    double blend = 0, b = 0, t = 0, c = 0;
    if (std::sscanf(line.c_str(), "%ld,%d,%lf,%lf,%lf,%lf", &generation, &s, &blend, &b, &t, &c) !=
        6) {
      throw InputError(file.string(), "line " + std::to_string(row), "not a schedule.csv row",
                       line);
    }
    if (first < 0) first = generation;
    best.y.push_back(b);
    task.y.push_back(t);
    champion.y.push_back(c);
    stage.y.push_back(s);
  }
  if (first < 0) return;  // no generation yet
  write_file_atomically(
      run_dir / "schedule.svg",
      stacked_svg({line_plot_svg(robot + ": the start-pose schedule", "generation", "fitness",
                                 {best, task, champion}, 0, first),
                   line_plot_svg(robot + ": the stage of each generation", "generation", "stage",
                                 {stage}, 0, first)}));
}

void write_rules_plot(const std::filesystem::path& run_dir, const std::string& robot) {
  const auto file = run_dir / "rules.csv";
  std::istringstream in(read_file(file));
  std::string line;
  std::getline(in, line);  // header
  PlotSeries kept{"kept every rule on", "#2ca02c", {}};
  std::array<PlotSeries, 4> broke{PlotSeries{"broke rule 1 (J1)", "#1f77b4", {}},
                                  PlotSeries{"broke rule 2 (J3)", "#ff7f0e", {}},
                                  PlotSeries{"broke rule 3 (paws)", "#d62728", {}},
                                  PlotSeries{"broke rule 4 (lifts)", "#9467bd", {}}};
  PlotSeries broken_tick{"median tick of a break", "#d62728", {}};
  PlotSeries ticks{"median episode ticks", "#1f77b4", {}};
  long first = -1;
  for (int row = 2; std::getline(in, line); ++row) {
    long generation = 0;
    unsigned rules = 0;
    int episodes = 0, k = 0;
    std::array<int, 4> b{};
    double broken_at = 0, length = 0;
    if (std::sscanf(line.c_str(), "%ld,%u,%d,%d,%d,%d,%d,%d,%lf,%lf", &generation, &rules,
                    &episodes, &k, &b[0], &b[1], &b[2], &b[3], &broken_at, &length) != 10 ||
        episodes < 1) {
      throw InputError(file.string(), "line " + std::to_string(row), "not a rules.csv row", line);
    }
    if (first < 0) first = generation;
    kept.y.push_back(static_cast<double>(k) / episodes);
    for (std::size_t r = 0; r < 4; ++r) broke[r].y.push_back(static_cast<double>(b[r]) / episodes);
    broken_tick.y.push_back(broken_at);
    ticks.y.push_back(length);
  }
  if (first < 0) return;  // no generation yet
  std::vector<PlotSeries> fractions{kept};
  fractions.insert(fractions.end(), broke.begin(), broke.end());
  write_file_atomically(
      run_dir / "rules.svg",
      stacked_svg({line_plot_svg(robot + ": how each generation's episodes ended", "generation",
                                 "fraction of the episodes", fractions, 0, first),
                   line_plot_svg(robot + ": when", "generation", "ticks", {broken_tick, ticks}, 0,
                                 first)}));
}

std::vector<esp::GenerationStats> read_generations_csv(const std::filesystem::path& file) {
  std::istringstream in(read_file(file));
  std::string line;
  std::getline(in, line);  // header
  std::vector<esp::GenerationStats> history;
  for (int row = 2; std::getline(in, line); ++row) {
    esp::GenerationStats g;
    int burst = 0;
    if (std::sscanf(line.c_str(), "%d,%lf,%lf,%lf,%d", &g.generation, &g.best, &g.mean,
                    &g.best_ever, &burst) != 5) {
      throw InputError(file.string(), "line " + std::to_string(row),
                       "not generation,best,mean,best_ever,burst", line);
    }
    g.burst = burst == 1;
    g.lesion = burst == 2;
    history.push_back(g);
  }
  return history;
}

namespace {

bool tasks_have_rules(const schema::Experiment& e) {
  return tasks::task_rule_count(e.task().name()) > 0;
}

// Keeps a CSV's header and its first `rows` data lines (a resumed run drops the lines of the
// generation the checkpoint did not cover). Throws InputError if fewer lines are there.
void keep_rows(const std::filesystem::path& file, int rows) {
  const std::string text = read_file(file);
  std::size_t at = 0;
  for (int line = 0; line <= rows; ++line) {
    const std::size_t nl = text.find('\n', at);
    if (nl == std::string::npos) {
      throw InputError(file.string(), "rows",
                       "fewer lines than the checkpoint's " + std::to_string(rows) + " generations",
                       std::to_string(line));
    }
    at = nl + 1;
  }
  if (at != text.size()) write_file_atomically(file, text.substr(0, at));
}

// Keeps the header and the rows of generations up to `last` (the first field) of a CSV that
// may have started mid-run (rules.csv, new in a run resumed by a build that writes it).
void keep_generations(const std::filesystem::path& file, int last) {
  std::istringstream in(read_file(file));
  std::string line, kept;
  for (int row = 0; std::getline(in, line); ++row) {
    if (row > 0 && std::atoi(line.c_str()) > last) break;
    kept += line + "\n";
  }
  write_file_atomically(file, kept);
}

// Tasks with rules: how a generation's episodes ended, one row of rules.csv. The median of
// an empty set is written as -1.
constexpr const char* kRulesHeader =
    "generation,rules_on,episodes,kept,broke_1,broke_2,broke_3,broke_4,median_broken_tick,"
    "median_ticks\n";
std::string rules_row(int generation, uint32_t rules, const std::vector<EpisodeResult>& results) {
  const auto median = [](std::vector<double> v) {
    if (v.empty()) return -1.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::array<int, 5> broke{};  // [0]: kept
  std::vector<double> broken_ticks, ticks;
  for (const EpisodeResult& r : results) {
    const int rule = static_cast<int>(r.measurement("broken_rule"));
    ++broke[static_cast<std::size_t>(std::clamp(rule, 0, 4))];
    if (rule > 0) broken_ticks.push_back(r.measurement("broken_tick"));
    ticks.push_back(r.ticks);
  }
  std::ostringstream row;
  row << generation << "," << rules << "," << results.size();
  for (int n : broke) row << "," << n;
  row << "," << median(broken_ticks) << "," << median(ticks) << "\n";
  return row.str();
}

// The walk: how much each generation's episodes stepped, one row of steps.csv (issue 16, the
// walk's search: best_trials.csv shows only the best trial, which may stand still while others
// step). `paws`: the paw switches' names. A paw's steps are the walk's steps_<paw> (docs/walk.md
// "Credit for steps"): lifts after the landing that landed again before the episode ended.
std::string steps_header(const std::vector<std::string>& paws) {
  std::string header = "generation,episodes,any_paw_stepped,every_paw_stepped,most_steps_of_least_paw";
  for (const std::string& p : paws) header += ",mean_steps_" + p;
  return header + "\n";
}
std::string steps_row(int generation, const std::vector<std::string>& paws, const std::vector<EpisodeResult>& results) {
  int any = 0, every = 0;
  double most_least = 0;
  std::vector<double> sum(paws.size(), 0.0);
  for (const EpisodeResult& r : results) {
    double least = 1e300, total = 0;
    for (std::size_t k = 0; k < paws.size(); ++k) {
      const double n = r.measurement("steps_" + paws[k], 0);
      least = std::min(least, n);
      total += n;
      sum[k] += n;
    }
    any += total > 0 ? 1 : 0;
    every += least > 0 ? 1 : 0;
    most_least = std::max(most_least, paws.empty() ? 0.0 : least);
  }
  std::ostringstream row;
  row << generation << "," << results.size() << "," << any << "," << every << "," << most_least;
  for (const double total : sum) row << "," << (results.empty() ? 0.0 : total / static_cast<double>(results.size()));
  row << "\n";
  return row.str();
}

// Mean of each measurement over a trial's episodes (same names in every episode of a task).
std::vector<Measurement> mean_measurements(const std::vector<EpisodeResult>& results,
                                           std::size_t first, std::size_t count) {
  std::vector<Measurement> mean = results[first].measurements;
  for (std::size_t i = first + 1; i < first + count; ++i) {
    for (std::size_t m = 0; m < mean.size() && m < results[i].measurements.size(); ++m) {
      mean[m].value += results[i].measurements[m].value;
    }
  }
  for (auto& m : mean) m.value /= static_cast<double>(count);
  return mean;
}

schema::GenerationStats to_proto(const esp::GenerationStats& g) {
  schema::GenerationStats p;
  p.set_generation(g.generation);
  p.set_best(g.best);
  p.set_mean(g.mean);
  p.set_best_ever(g.best_ever);
  p.set_burst(g.burst);
  p.set_lesion(g.lesion);
  return p;
}

esp::GenerationStats from_proto(const schema::GenerationStats& p) {
  esp::GenerationStats g;
  g.generation = p.generation();
  g.best = p.best();
  g.mean = p.mean();
  g.best_ever = p.best_ever();
  g.burst = p.burst();
  g.lesion = p.lesion();
  return g;
}

}  // namespace

EvolutionSummary evolve(const schema::Experiment& experiment, const RobotDescription& robot,
                        Evaluator& evaluator, const EvolutionOptions& options) {
  using Clock = std::chrono::steady_clock;
  const NetworkShape shape = network_shape(experiment, robot);
  std::vector<EpisodeStart> starts = generation_starts(experiment, robot, 0);
  const std::unique_ptr<optimizer::Optimizer> search = make_optimizer(experiment, shape, &robot);
  optimizer::Optimizer& opt = *search;

  EvolutionSummary summary;
  summary.champion_file = options.run_dir / "champion.pbtxt";
  const auto csv_file = options.run_dir / "generations.csv";
  const auto best_file = options.run_dir / "best_trials.csv";
  const auto timing_file = options.run_dir / "timing.csv";
  const auto rules_file = options.run_dir / "rules.csv";
  const auto schedule_file = options.run_dir / "schedule.csv";
  const bool has_rules = tasks_have_rules(experiment);
  const auto steps_file = options.run_dir / "steps.csv";
  std::vector<std::string> paws;  // the walk's paw switches, for steps.csv
  if (experiment.task().name() == "walk") {
    for (const DeviceInfo& d : robot.devices) {
      if (d.role == schema::Device::FRONT_FOOT || d.role == schema::Device::HIND_FOOT) paws.push_back(d.name);
    }
  }
  const bool has_steps = !paws.empty();
  const bool has_schedule = experiment.task().has_start_schedule();
  const int stages = schedule_stages(experiment);
  // task.shaping: the optimiser ranks by the shaped fitness, the champion by the task's
  const std::optional<FitnessShaping> shaping = fitness_shaping(experiment, robot);
  const char* const schedule_header =
      "generation,stage,blend,best,best_trial_task_fitness,champion_fitness\n";
  schema::Checkpoint checkpoint;
  std::ostream& out = *options.progress;
  int first_generation = 0;
  int fired = 0;        // rule switches fired so far
  int last_switch = 0;  // the generation after which the last one fired
  int stage = 1;        // task.start_schedule's stage now (1 without one)
  int stage_began = 0;  // the generation after which it began
  if (!options.resume_from.empty()) {
    checkpoint = read_checkpoint(options.resume_from);
    try {
      restore_optimizer_state(opt, checkpoint);
    } catch (const std::invalid_argument& e) {
      throw InputError(options.resume_from.string(), "checkpoint", e.what(),
                       std::to_string(checkpoint.generation()));
    }
    first_generation = checkpoint.generation();
    fired = checkpoint.rule_switched_after_size();
    if (fired > experiment.task().rule_switch_size()) {
      throw InputError(options.resume_from.string(), "rule_switched_after",
                       "more switches than the experiment has", std::to_string(fired));
    }
    last_switch = fired > 0 ? checkpoint.rule_switched_after(fired - 1) : 0;
    stage = 1 + checkpoint.stage_started_after_size();
    if (stage > stages) {
      throw InputError(options.resume_from.string(), "stage_started_after",
                       "more stages than the experiment has", std::to_string(stage));
    }
    stage_began = stage > 1 ? checkpoint.stage_started_after(stage - 2) : 0;

    // checked: now the run directory may be written
    std::filesystem::create_directories(options.run_dir);
    write_text_proto(options.run_dir / "experiment.pbtxt", experiment);
    for (const auto& g : checkpoint.history()) summary.history.push_back(from_proto(g));
    summary.best_generation = checkpoint.best_generation();
    summary.evaluations = checkpoint.evaluations();
    for (const auto& f : {csv_file, best_file, timing_file}) keep_rows(f, first_generation);
    if (has_rules && std::filesystem::exists(rules_file))
      keep_generations(rules_file, first_generation);
    if (has_rules && !std::filesystem::exists(rules_file))
      write_file_atomically(rules_file, kRulesHeader);
    if (has_steps && std::filesystem::exists(steps_file))
      keep_generations(steps_file, first_generation);
    if (has_steps && !std::filesystem::exists(steps_file))
      write_file_atomically(steps_file, steps_header(paws));
    if (has_schedule && std::filesystem::exists(schedule_file))
      keep_generations(schedule_file, first_generation);
    if (has_schedule && !std::filesystem::exists(schedule_file))
      write_file_atomically(schedule_file, schedule_header);
    if (checkpoint.has_champion()) write_text_proto(summary.champion_file, checkpoint.champion());
    out << "evolve: resumed " << options.run_dir.string() << " after generation "
        << first_generation << " from " << options.resume_from.string() << std::endl;
  } else {
    std::filesystem::create_directories(options.run_dir);
    write_text_proto(options.run_dir / "experiment.pbtxt", experiment);
    write_file_atomically(csv_file, "generation,best,mean,best_ever,burst\n");
    write_file_atomically(timing_file, "generation,wall_s,evaluations,evaluations_per_s\n");
    std::filesystem::remove(best_file);  // its header needs the task's measurement names
    if (has_rules) write_file_atomically(rules_file, kRulesHeader);
    if (has_steps) write_file_atomically(steps_file, steps_header(paws));
    if (has_schedule) write_file_atomically(schedule_file, schedule_header);
  }
  *checkpoint.mutable_experiment() = experiment;
  std::ofstream csv(csv_file, std::ios::app);
  std::ofstream timing(timing_file, std::ios::app);
  std::ofstream best_csv(best_file, std::ios::app);
  std::ofstream rules_csv;
  if (has_rules) rules_csv.open(rules_file, std::ios::app);
  std::ofstream steps_csv;
  if (has_steps) steps_csv.open(steps_file, std::ios::app);
  std::ofstream schedule_csv;
  if (has_schedule) schedule_csv.open(schedule_file, std::ios::app);
  // the champion's fitness from the task's own start(s): with a schedule the optimiser's best
  // may be an easier stage's
  bool has_champion = checkpoint.has_champion();
  double champion_fitness = has_champion ? checkpoint.champion().fitness() : 0.0;
  out << "evolve: robot " << robot.name << ", seed " << experiment.seed() << ", " << shape.inputs
      << " networks x " << shape.hidden << " hidden; " << opt.describe() << "; "
      << opt.trial_count() << " trials x " << starts.size() << " episode(s) of "
      << episode_ticks(experiment) << " ticks per generation" << std::endl;
  if (shaping) {
    out << "evolve: the optimiser ranks ";
    if (shaping->fitness_weight != 1) out << shaping->fitness_weight << " x ";
    out << "fitness + " << shaping->weight << " x closeness to pose '"
        << experiment.task().shaping().pose() << "' (" << shaping->joints.size() << " joints)";
    if (shaping->relay_weight > 0)
      out << " + " << shaping->relay_weight << " x (1 - sensor relay error)";
    if (shaping->survival_weight > 0)
      out << " + " << shaping->survival_weight << " x the share of the episode run";
    if (shaping->gait_weight > 0)
      out << " + " << shaping->gait_weight << " x the least-counted paw's share of " << shaping->gait_cap;
    if (shaping->soft_rules_weight > 0)
      out << " + " << shaping->soft_rules_weight
          << " x the soft-rule fitness (episodes run to their end; the rules as shares of them)";
    const schema::FitnessShaping& sh = experiment.task().shaping();
    if (shaping->ihu_credit_weight > 0)
      out << "; each IHU's neurons also get " << shaping->ihu_credit_weight
          << (sh.lift_credit_cap() > 0
                  ? " x its own part (a leg's actuator: its paw's " +
                        std::string(sh.lift_credit_counts() == schema::FitnessShaping::STEPS ? "steps" : "lifts") +
                        " up to " + std::to_string(sh.lift_credit_cap()) + ", over that, " +
                        (sh.soft_rules_weight() > 0 ? "less its joint's and paw's fault shares"
                                                    : "less 1 for the break its joint or paw made") +
                        (sh.swing_credit_cap() > 0
                             ? ", plus its joint's swings up to " + std::to_string(sh.swing_credit_cap()) + ", over that"
                             : std::string()) +
                        "; a sensor: 1 - relay error)"
                  : std::string(" x its own part (joint term or 1 - relay error)"));
    out << "; the champion is judged on the task's fitness alone" << std::endl;
  }
  if (has_rules) {
    out << "evolve: task " << experiment.task().name()
        << ", rules on: " << rules_text(rules_on(experiment, fired)) << " ("
        << experiment.task().rule_switch_size() - fired << " switch(es) to come)";
    if (experiment.task().contact_debounce_ticks() != 1) {
      out << "; contact switches debounced over " << experiment.task().contact_debounce_ticks()
          << " ticks";
    }
    out << std::endl;
  }
  // the best team's society, as a request (its episode to be set)
  const auto best_team = [&] {
    EvaluationRequest r;
    r.kind = shape.kind;
    r.hidden = opt.best_hidden();
    r.weights = opt.best_networks();
    return r;
  };
  // a team's mean fitness over `episodes` under the rules on now (the episodes counted), and
  // in `ranked` what the optimiser ranks it by (the shaped fitness under shaping)
  const auto team_fitnesses = [&](EvaluationRequest team, const std::vector<EpisodeStart>& episodes,
                                  double* ranked) {
    std::vector<EvaluationRequest> runs;
    for (EpisodeStart s : episodes) {
      s.rules = rules_on(experiment, fired);
      team.episode = s;
      runs.push_back(team);
    }
    const std::vector<EpisodeResult> results = evaluator.evaluate(runs);
    double f = 0, shaped = 0;
    for (const auto& r : results) {
      f += r.fitness;
      shaped += shaping ? shaping->fitness(r) : r.fitness;
    }
    summary.evaluations += results.size();
    if (ranked) *ranked = shaped / static_cast<double>(results.size());
    return f / static_cast<double>(results.size());
  };
  const auto team_fitness = [&](const EvaluationRequest& team,
                                const std::vector<EpisodeStart>& episodes) {
    return team_fitnesses(team, episodes, nullptr);
  };
  const auto champion_now = [&](int generation) {
    schema::Champion c = make_champion(experiment, robot, shape, opt.best_networks(),
                                       opt.best_hidden(), opt.best_fitness(), generation);
    if (has_rules) c.set_rules(rules_on(experiment, fired));
    return c;
  };

  // the target counts once every rule is on, and from the task's own start
  const auto reached_target = [&] {
    if (!experiment.has_target_fitness()) return false;
    if (has_schedule || shaping)
      return has_champion && champion_fitness >= experiment.target_fitness();
    return fired >= experiment.task().rule_switch_size() && opt.has_best() &&
           opt.best_fitness() >= experiment.target_fitness();
  };
  const auto t0 = Clock::now();
  // within a generation: a live line on a terminal, a plain line every 30 s elsewhere, and
  // RUN_DIR/progress.jsonl (issue 18)
  GenerationProgress progress(out, options.terminal, options.run_dir / "progress.jsonl",
                              GenerationProgress::default_period_s());
  evaluator.set_progress([&progress](std::size_t source, std::size_t done) { progress.report(source, done); });
  summary.generations = first_generation;
  for (int g = first_generation; g < experiment.generations(); ++g) {
    if (reached_target()) break;
    const auto tg = Clock::now();
    starts = stage_starts(experiment, robot, g, stage);
    for (EpisodeStart& s : starts) s.rules = rules_on(experiment, fired);
    // every trial, once per start
    const auto trials = static_cast<std::size_t>(opt.trial_count());
    std::vector<EvaluationRequest> requests;
    requests.reserve(trials * starts.size());
    for (int t = 0; t < opt.trial_count(); ++t) {
      EvaluationRequest r;
      r.kind = shape.kind;
      for (int net = 0; net < shape.inputs; ++net) {
        r.hidden.push_back(opt.trial_hidden(t, net));
        r.weights.push_back(opt.trial_weights(t, net));
      }
      for (const EpisodeStart& s : starts) {
        r.episode = s;
        requests.push_back(r);
      }
    }
    progress.begin(g + 1, requests.size());
    const std::vector<EpisodeResult> results = evaluator.evaluate(requests);
    // what the optimiser ranks, and (shaped) the task's own fitness, per trial
    std::vector<double> fitness(trials, 0.0), task(trials, 0.0);
    // task.shaping.ihu_credit_weight: each IHU's own part, per trial and IHU (ESP's neurons)
    const bool ihu_credit = shaping && shaping->ihu_credit_weight > 0;
    const auto nets = static_cast<std::size_t>(shape.inputs);
    std::vector<double> credit(ihu_credit ? trials * nets : 0, 0.0);
    for (std::size_t i = 0; i < results.size(); ++i) {
      const std::size_t t = i / starts.size();
      fitness[t] += shaping ? shaping->fitness(results[i]) : results[i].fitness;
      task[t] += results[i].fitness;
      if (ihu_credit) shaping->add_ihu_credit(results[i], std::span(credit).subspan(t * nets, nets));
    }
    for (double& f : fitness) f /= static_cast<double>(starts.size());
    for (double& f : task) f /= static_cast<double>(starts.size());
    for (double& c : credit) c /= static_cast<double>(starts.size());
    std::size_t best_trial = 0;
    for (std::size_t t = 1; t < fitness.size(); ++t) {
      if (fitness[t] > fitness[best_trial]) best_trial = t;
    }

    // a schedule's stage before the last: the generation's best trial from the task's start;
    // shaping: the trial that scores best on the task's own fitness
    double best_trial_task_fitness = fitness[best_trial];
    std::size_t champion_trial = best_trial;
    if (shaping) {
      for (std::size_t t = 1; t < task.size(); ++t) {
        if (task[t] > task[champion_trial]) champion_trial = t;
      }
      best_trial_task_fitness = task[champion_trial];
    }
    const EvaluationRequest& best_trial_team = requests[champion_trial * starts.size()];
    if (stage < stages) {
      best_trial_task_fitness =
          team_fitness(best_trial_team, generation_starts(experiment, robot, g));
    }

    // the optimiser decides what counts as a new best; the champion file follows it, judged
    // from the task's own start under a schedule
    const bool had_best = opt.has_best();
    const double best_before = opt.best_fitness();
    esp::GenerationStats stats = ihu_credit ? opt.tell_credited(fitness, credit) : opt.tell(fitness);
    stats.generation = g + 1;
    const bool opt_improved = !had_best || opt.best_fitness() > best_before;
    bool improved = opt_improved;
    std::optional<schema::Champion> trial_champion;
    if ((has_schedule && stage < stages) || shaping) {
      improved = !has_champion || best_trial_task_fitness > champion_fitness;
      if (improved) {
        trial_champion = make_champion(experiment, robot, shape, best_trial_team.weights,
                                       best_trial_team.hidden, best_trial_task_fitness, g + 1);
        if (has_rules) trial_champion->set_rules(rules_on(experiment, fired));
      }
    } else if (has_schedule) {
      improved = opt_improved && (!has_champion || opt.best_fitness() > champion_fitness);
    }
    summary.history.push_back(stats);
    summary.evaluations += results.size();
    const double wall_g = std::chrono::duration<double>(Clock::now() - tg).count();
    const double episodes = static_cast<double>(results.size());
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();

    // the run's files first, then the checkpoint that covers them
    csv << g + 1 << "," << exact_text(stats.best) << "," << exact_text(stats.mean) << ","
        << exact_text(stats.best_ever) << ","
        << (stats.lesion  ? 2
            : stats.burst ? 1
                          : 0)
        << "\n";
    csv.flush();
    const std::vector<Measurement> best_m =
        mean_measurements(results, best_trial * starts.size(), starts.size());
    if (g == 0) {
      best_csv << "generation,trial,fitness";
      for (const auto& m : best_m) best_csv << "," << m.name;
      best_csv << "\n";
    }
    best_csv << g + 1 << "," << best_trial << "," << exact_text(fitness[best_trial]);
    for (const auto& m : best_m) best_csv << "," << exact_text(m.value);
    best_csv << "\n";
    best_csv.flush();
    timing << g + 1 << "," << wall_g << "," << results.size() << "," << episodes / wall_g << "\n";
    timing.flush();
    if (has_rules) {
      rules_csv << rules_row(g + 1, rules_on(experiment, fired), results);
      rules_csv.flush();
    }
    if (has_steps) {
      steps_csv << steps_row(g + 1, paws, results);
      steps_csv.flush();
    }
    if (improved) {
      summary.best_generation = g + 1;
      *checkpoint.mutable_champion() = trial_champion ? *trial_champion : champion_now(g + 1);
      write_text_proto(summary.champion_file, checkpoint.champion());
      has_champion = true;
      champion_fitness = checkpoint.champion().fitness();
    }
    const int generation_stage = stage;
    if (has_schedule) {
      schedule_csv << g + 1 << "," << stage << ","
                   << exact_text(static_cast<double>(stage) / stages) << ","
                   << exact_text(stats.best) << "," << exact_text(best_trial_task_fitness) << ","
                   << exact_text(champion_fitness) << "\n";
      schedule_csv.flush();
    }
    // a schedule's next stage, once this one is solved (or has had its generations); the
    // best team is measured again from the new stage's start, as after a rule switch
    std::string stage_line;
    if (stage < stages) {
      const auto& sc = experiment.task().start_schedule();
      const bool solved = opt.has_best() && opt.best_fitness() >= sc.advance_at_fitness();
      const bool spent = sc.max_generations_per_stage() > 0 &&
                         g + 1 - stage_began >= sc.max_generations_per_stage();
      if (solved || spent) {
        ++stage;
        stage_began = g + 1;
        checkpoint.add_stage_started_after(g + 1);
        std::ostringstream line;
        line << std::setprecision(6) << "evolve: after generation " << g + 1 << " stage " << stage
             << " of " << stages << " begins ("
             << (solved
                     ? "the best reached " + exact_text(sc.advance_at_fitness())
                     : std::to_string(sc.max_generations_per_stage()) + " generations in the stage")
             << "): ";
        if (stage < stages) {
          line << "joints " << 100.0 * stage / stages << " % of the way from " << sc.from_pose()
               << " to " << experiment.task().start(0).pose();
        } else {
          line << "the task's own start, " << experiment.task().start(0).pose();
        }
        if (opt.has_best()) {
          const double f = team_fitness(best_team(), stage_starts(experiment, robot, g + 1, stage));
          line << "; the best team scores " << f << " from it (was " << opt.best_fitness() << ")";
          opt.rescore_best(f);
          if (stage == stages && f > champion_fitness) {
            summary.best_generation = g + 1;
            *checkpoint.mutable_champion() = champion_now(g + 1);
            write_text_proto(summary.champion_file, checkpoint.champion());
            champion_fitness = f;
          }
        }
        stage_line = line.str();
      }
    }
    // incremental evolution: the next rule, if its time has come; the best team is measured
    // again under the new rules, so the best-ever (and the champion) stay comparable with
    // what the next generations score
    std::string why, switch_line;
    if (rule_switch_due(experiment, fired, g + 1 - last_switch, opt.has_best(), opt.best_fitness(),
                        why)) {
      const int rule = experiment.task().rule_switch(fired).rule();
      ++fired;
      last_switch = g + 1;
      checkpoint.add_rule_switched_after(g + 1);
      std::ostringstream line;
      line << "evolve: after generation " << g + 1 << " rule " << rule << " switched on (" << why
           << "); rules on: " << rules_text(rules_on(experiment, fired));
      if (opt.has_best()) {
        const auto starts_now = generation_starts(experiment, robot, g + 1);
        double ranked = 0;
        const double f = team_fitnesses(best_team(), starts_now, &ranked);
        line << std::setprecision(6) << "; the best team scores " << f << " under them (was "
             << opt.best_fitness() << ")";
        if (shaping) {
          // the optimiser's best-ever is its shaped fitness; the champion is the best trial by
          // the task's own fitness, so it is measured again under the new rules by itself
          line << ", shaped " << ranked;
          opt.rescore_best(ranked);
          if (has_champion) {
            const LoadedChampion held{checkpoint.champion(), robot, shape};
            champion_fitness = team_fitness(champion_request(held, starts_now.front()), starts_now);
            line << "; the champion scores " << champion_fitness << " under them";
            checkpoint.mutable_champion()->set_fitness(champion_fitness);
            checkpoint.mutable_champion()->set_rules(rules_on(experiment, fired));
          }
        } else {
          opt.rescore_best(f);
          *checkpoint.mutable_champion() = champion_now(summary.best_generation);
        }
        write_text_proto(summary.champion_file, checkpoint.champion());
      }
      switch_line = line.str();
    }
    write_fitness_plot(options.run_dir / "fitness.svg", robot.name, summary.history,
                       optimizer_label(optimizer_name(experiment)));
    write_best_trials_plot(options.run_dir, robot.name);
    if (has_rules) write_rules_plot(options.run_dir, robot.name);
    if (has_schedule) write_schedule_plot(options.run_dir, robot.name);
    store_optimizer_state(opt, checkpoint);
    *checkpoint.add_history() = to_proto(stats);
    checkpoint.set_best_generation(summary.best_generation);
    checkpoint.set_evaluations(summary.evaluations);
    // the rows the checkpoint covers are on disk before it is: a crash of the machine
    // between the two leaves files a resume can trim, never fewer rows than the checkpoint
    for (const auto& f : {csv_file, best_file, timing_file}) sync_file(f);
    if (has_rules) sync_file(rules_file);
    if (has_steps) sync_file(steps_file);
    if (has_schedule) sync_file(schedule_file);
    write_checkpoint(options.run_dir, checkpoint);

    // fitness to 4 significant digits: tasks differ by orders of magnitude (stand ~1e-5)
    std::ostringstream note;
    if (stats.lesion) {
      note << "  (lesion generation, hidden units " << std::showpos << stats.hidden_change << ")";
    } else if (stats.burst) {
      note << "  (burst)";
    }
    progress.end(stats.best, stats.mean, stats.best_ever, wall_g);
    out << "gen " << std::setw(4) << g + 1 << "/" << experiment.generations()
        << std::setprecision(4) << "  best " << stats.best << "  mean " << stats.mean
        << "  best-ever " << stats.best_ever << std::fixed << std::setprecision(1) << "  evals/s "
        << episodes / wall_g << "  elapsed " << elapsed << " s" << note.str() << std::defaultfloat
        << std::endl;
    if (!switch_line.empty()) out << switch_line << std::endl;
    if (generation_stage < stages) {
      out << std::setprecision(4) << "         stage " << generation_stage << "/" << stages
          << ": the best trial scores " << best_trial_task_fitness
          << " from the task's start; champion " << champion_fitness << std::endl;
    }
    if (!stage_line.empty()) out << stage_line << std::endl;
    if (shaping) {
      out << std::setprecision(4) << "         the task's own fitness: best trial "
          << best_trial_task_fitness << ", champion " << champion_fitness << std::endl;
    }
    summary.generations = g + 1;
    if (reached_target()) {
      out << std::setprecision(6) << "evolve: target fitness " << experiment.target_fitness()
          << " reached" << std::endl;
      break;
    }
  }
  summary.best_fitness = has_schedule || shaping ? champion_fitness : opt.best_fitness();
  summary.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return summary;
}

}  // namespace ihu::evolver
