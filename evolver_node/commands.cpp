#include "evolver_node/commands.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "dds/dds_fabric.hpp"
#include "evolver_node/champion.hpp"
#include "evolver_node/checkpoint.hpp"
#include "evolver_node/composer.hpp"
#include "evolver_node/evolution.hpp"
#include "evolver_node/experiment.hpp"
#include "evolver_node/gait.hpp"
#include "evolver_node/recording.hpp"
#include "evolver_node/svg_plot.hpp"
#include "society/exact_text.hpp"
#include "society/input_error.hpp"
#include "society/shutdown_signal.hpp"
#include "society/text_proto.hpp"
#include "tasks/task.hpp"

namespace ihu::evolver {
namespace {

// An evolver's DDS participant and its farm, once `count` complete societies have joined.
// Without security one wait of the farm's discovery timeout (60 s). With DDS-Security, Fast DDS
// 2.9.1 sometimes leaves an authentication handshake with one of the society's processes
// unfinished for good (docs/security.md: it resends on wrong state and never starts over), and
// an evolver joining a 32-process society has 32 of them. A fresh participant has a fresh GUID
// and so fresh handshakes with everyone: the same 60 s are spent as several attempts, each
// with a new participant (join_dds_farm).
struct JoinedFarm {
  std::unique_ptr<dds::DdsFabric> fabric;
  std::unique_ptr<Farm> farm;
};
// `waiting`: said once the first participant exists (a domain Fast DDS cannot open is refused
// before it, in one line).
JoinedFarm join_dds_farm(const dds::DdsOptions& dds_options, const FarmOptions& farm_options, std::size_t count,
                         const std::function<void()>& waiting = {}) {
  // With security, each attempt is given up once the joined societies have matched nothing
  // new for a while: 6 s, then 12 s, 18 s... (a busy machine is slow, not stuck), all within
  // the one discovery timeout.
  const bool secure = !dds_options.secure_dir.empty();
  constexpr int kMaxAttempts = 6;
  const auto deadline = std::chrono::steady_clock::now() + farm_options.discovery_timeout;
  for (int attempt = 1;; ++attempt) {
    JoinedFarm joined;
    dds::DdsOptions options = dds_options;
    // the evolver meets 32 participants at once; under security one receive thread for all of
    // their discoveries (dds_fabric.hpp, Discovery::kByAnswers)
    if (secure) options.discovery = dds::Discovery::kByAnswers;
    joined.fabric = std::make_unique<dds::DdsFabric>(options);
    joined.farm = std::make_unique<Farm>(*joined.fabric, farm_options);
    if (attempt == 1 && waiting) waiting();
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    try {
      if (!secure) {
        joined.farm->wait_for_societies(count, farm_options.discovery_timeout);
      } else {
        joined.farm->wait_for_societies(count, std::max(left, std::chrono::milliseconds(1)),
                                        std::chrono::milliseconds(6000) * attempt);
      }
      return joined;
    } catch (const Stopped&) {
      throw;
    } catch (const std::runtime_error& error) {
      if (!secure || attempt == kMaxAttempts || std::chrono::steady_clock::now() >= deadline) throw;
      std::clog << "farm: " << error.what() << "; with DDS-Security a handshake may be stuck "
                << "(docs/security.md): trying again with a fresh participant (" << attempt + 1
                << " of at most " << kMaxAttempts << ")" << std::endl;
    }
  }
}

// "x,y,yaw" -> three finite numbers, or InputError naming the flag.
void parse_start(const std::string& text, EpisodeStart& episode) {
  double v[3];
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &tail) != 3 ||
      !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) {
    throw InputError("command line", "--start", "must be x,y,yaw in metres and radians", text);
  }
  episode.place = true;
  episode.x_m = v[0];
  episode.y_m = v[1];
  episode.yaw_rad = v[2];
}

// "1,2,4" or "none" -> a rule mask; InputError naming --rules for anything else.
uint32_t parse_rules(const std::string& text, int rule_count) {
  if (text == "none") return 0;
  uint32_t rules = 0;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    char* end = nullptr;
    const long r = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || r < 1 || r > rule_count) {
      throw InputError(
          "command line", "--rules",
          "must be 'none' or a list of rules in 1.." + std::to_string(rule_count) + ", like 1,2",
          text);
    }
    rules |= 1u << (r - 1);
  }
  if (rules == 0)
    throw InputError("command line", "--rules", "must name a rule or be 'none'", text);
  return rules;
}

std::string json_result(const EpisodeResult& r, const std::string& robot, const std::string& mode,
                        const EpisodeStart& e) {
  std::ostringstream j;
  j << "{\"robot\":\"" << robot << "\",\"mode\":\"" << mode << "\",\"seed\":" << e.seed
    << ",\"pose\":\"" << e.pose << "\"";
  if (e.place) {
    j << ",\"start\":{\"x_m\":" << exact_text(e.x_m) << ",\"y_m\":" << exact_text(e.y_m)
      << ",\"yaw_rad\":" << exact_text(e.yaw_rad) << "}";
  }
  if (e.rules != 0) j << ",\"rules\":\"" << rules_text(e.rules) << "\"";
  j << ",\"ticks\":" << r.ticks << ",\"fitness\":" << exact_text(r.fitness)
    << ",\"trajectory_digest\":\"" << std::hex << r.trajectory_digest << std::dec
    << "\",\"ignored_samples\":" << r.ignored_samples << ",\"measurements\":{";
  for (std::size_t i = 0; i < r.measurements.size(); ++i) {
    j << (i ? "," : "") << "\"" << r.measurements[i].name
      << "\":" << exact_text(r.measurements[i].value);
  }
  j << "}}";
  return j.str();
}

}  // namespace

// A file the command will write: not a directory, in a directory that exists.
void require_writable_file(const std::filesystem::path& file, const std::string& flag) {
  if (std::filesystem::is_directory(file))
    throw InputError("command line", flag, "is a directory, not a file", file.string());
  const std::filesystem::path parent =
      file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(parent)) {
    throw InputError("command line", flag, "its directory does not exist", file.string());
  }
}

int run_evolve(const EvolveOptions& options, std::ostream& out) {
  const auto robots_root = default_robots_root();
  schema::Experiment experiment;
  std::filesystem::path run_dir = options.run_dir;
  std::filesystem::path resume_from;
  if (!options.resume.empty()) {
    // the run's own config travels in its checkpoint; only the generation count may change
    if (!options.config.empty()) {
      throw InputError("command line", "--config",
                       "not allowed with --resume (the run's config is in its checkpoint)",
                       options.config.string());
    }
    if (!options.run_dir.empty() && options.run_dir != options.resume) {
      throw InputError("command line", "--run-dir",
                       "not allowed with --resume (the run directory is the resumed one)",
                       options.run_dir.string());
    }
    if (options.seed) {
      throw InputError("command line", "--seed",
                       "not allowed with --resume (the run's seed is in its checkpoint)",
                       std::to_string(*options.seed));
    }
    run_dir = options.resume;
    resume_from = options.checkpoint.empty() ? run_dir / kCheckpointFile : options.checkpoint;
    const schema::Checkpoint checkpoint = read_checkpoint(resume_from);
    experiment = checkpoint.experiment();
    if (options.generations && *options.generations < checkpoint.generation()) {
      throw InputError(resume_from.string(), "generation",
                       "the run is past the generations asked for (--generations " +
                           std::to_string(*options.generations) + ")",
                       std::to_string(checkpoint.generation()));
    }
    validate_experiment(experiment, load_robot(robots_root, experiment.robot()),
                        resume_from.string());
    // a checkpoint given by --checkpoint continues this run, not another one
    const std::filesystem::path own = run_dir / "experiment.pbtxt";
    if (!options.checkpoint.empty() && std::filesystem::exists(own)) {
      schema::Experiment mine;
      parse_text_proto(own, mine);
      schema::Experiment theirs = experiment;
      mine.clear_generations();
      theirs.clear_generations();
      if (mine.SerializeAsString() != theirs.SerializeAsString()) {
        throw InputError(
            resume_from.string(), "experiment",
            "is not the run's own (" + own.string() + ": robot " + mine.robot() + ", seed " +
                std::to_string(mine.seed()) + ")",
            "robot " + experiment.robot() + ", seed " + std::to_string(experiment.seed()));
      }
    }
  } else {
    if (options.config.empty())
      throw InputError("command line", "--config", "required (or --resume RUN_DIR)", "");
    if (options.run_dir.empty())
      throw InputError("command line", "--run-dir", "required with --config", "");
    if (!options.checkpoint.empty()) {
      throw InputError("command line", "--checkpoint", "only with --resume",
                       options.checkpoint.string());
    }
    experiment = load_experiment(options.config, robots_root);
    if (options.seed) experiment.set_seed(*options.seed);
  }
  if (options.generations) {
    if (*options.generations < 1) {
      throw InputError("command line", "--generations", "must be at least 1",
                       std::to_string(*options.generations));
    }
    experiment.set_generations(*options.generations);
  }
  const RobotDescription robot = load_robot(robots_root, experiment.robot());
  if (options.inprocess && (options.workers < 1 || options.workers > 256)) {
    throw InputError("command line", "--workers", "must be in [1, 256]",
                     std::to_string(options.workers));
  }
  // nothing is written until everything is checked: evolve() writes the run directory (and
  // its experiment.pbtxt) once the checkpoint, if any, has been restored

  EvolutionOptions evo{run_dir, &out, resume_from};
  evo.terminal = &out == &std::cout && ::isatty(STDOUT_FILENO) == 1;
  EvolutionSummary summary;
  if (options.inprocess) {
    const Engine engine = parse_engine(experiment.engine(), options.config.string(), "engine");
    InProcessWorkers evaluator(robot, parse_wiring(experiment.wiring(), "wiring"), options.workers, engine);
    out << "evolve: in-process, " << evaluator.workers() << " worker thread(s), engine "
        << engine_name(engine) << std::endl;
    summary = evolve(experiment, robot, evaluator, evo);
  } else {
    JoinedFarm joined = join_dds_farm(
        {options.domain, {}, {}, "evolver", parse_pool(options.pool, "--pool"), options.secure, "evolver"},
        dds_farm_options(robot.name), static_cast<std::size_t>(options.societies), [&] {
          out << "evolve: waiting for " << options.societies << " societ"
              << (options.societies == 1 ? "y" : "ies") << " of robot " << robot.name << " on DDS domain "
              << options.domain << ", pool " << options.pool << std::endl;
        });
    Farm& farm = *joined.farm;
    FarmEvaluator evaluator(farm);
    summary = evolve(experiment, robot, evaluator, evo);
    const FarmCounters& c = farm.counters();
    out << "evolve: " << c.dispatched << " evaluations dispatched, " << c.lost
        << " lost and re-sent, " << c.silent << " re-sent from silent societies, " << c.timeouts
        << " past their deadline, " << c.late_results << " late results dropped, " << c.returned
        << " societies back after a fault, " << c.foreign_societies
        << " societies of other robots ignored" << std::endl;
    std::vector<double> latency = farm.first_tick_latencies();
    if (!latency.empty()) {
      std::sort(latency.begin(), latency.end());
      out << "evolve: dispatch to first tick: median " << std::fixed << std::setprecision(2)
          << 1e3 * latency[latency.size() / 2] << " ms, 90th percentile "
          << 1e3 * latency[latency.size() * 9 / 10] << " ms, max " << 1e3 * latency.back()
          << " ms over " << latency.size() << " evaluations" << std::defaultfloat << std::endl;
    }
  }
  out << "evolve: done, " << summary.generations << " generations, " << summary.evaluations
      << " episodes in " << std::fixed << std::setprecision(1) << summary.wall_s
      << " s; best fitness " << std::setprecision(4) << summary.best_fitness << " (generation "
      << summary.best_generation << ")" << std::defaultfloat << "\n"
      << "evolve: champion " << summary.champion_file.string() << "\n"
      << "evolve: per-generation log " << (run_dir / "generations.csv").string() << " and "
      << (run_dir / "best_trials.csv").string() << "\n"
      << "evolve: plot " << (run_dir / "fitness.svg").string() << "\n"
      << "evolve: checkpoint " << (run_dir / kCheckpointFile).string()
      << " (continue with --resume " << run_dir.string() << ")" << std::endl;
  return 0;
}

int run_evaluate(const EvaluateOptions& options, std::ostream& out) {
  const LoadedChampion champion = load_champion(options.champion, default_robots_root());
  schema::Experiment experiment = champion.champion.experiment();
  if (options.duration_s) {
    if (!(*options.duration_s > 0)) {
      throw InputError("command line", "--duration-s", "must be positive",
                       exact_text(*options.duration_s));
    }
    experiment.mutable_task()->set_episode_s(*options.duration_s);
    require_episode_ticks(experiment, "command line", "--duration-s");
  }
  if (options.substeps) {
    if (*options.substeps < 1 || *options.substeps > kMaxSubsteps) {
      throw InputError("command line", "--substeps",
                       "must be in [1, " + std::to_string(kMaxSubsteps) + "]",
                       std::to_string(*options.substeps));
    }
    experiment.set_substeps(*options.substeps);
  }
  EpisodeStart episode = default_episode(experiment, champion.robot);
  if (options.seed) episode.seed = *options.seed;
  if (!options.pose.empty()) {
    champion.robot.pose(options.pose);  // throws for an unknown pose
    episode.pose = options.pose;
    episode.place = false;
  }
  if (!options.start.empty()) parse_start(options.start, episode);
  if (champion.champion.has_rules()) episode.rules = champion.champion.rules();
  if (!options.rules.empty())
    episode.rules = parse_rules(options.rules, tasks::task_rule_count(experiment.task().name()));
  episode.record_devices = !options.gait_csv.empty() || !options.gait_svg.empty();
  // every output can be written before the episode runs (not found unwritable after it)
  const std::pair<const char*, const std::filesystem::path*> outputs[] = {
      {"--trajectory-csv", &options.trajectory_csv},
      {"--trajectory-svg", &options.trajectory_svg},
      {"--gait-csv", &options.gait_csv},
      {"--gait-svg", &options.gait_svg},
      {"--record", &options.record}};
  for (const auto& [flag, file] : outputs) {
    if (!file->empty()) require_writable_file(*file, flag);
  }
  const EvaluationRequest request = champion_request(champion, episode);

  if (!options.engine.empty() && !options.inprocess) {
    throw InputError("command line", "--engine",
                     "needs --inprocess (a DDS society's engine is its physics_node's --engine)", options.engine);
  }
  EpisodeResult result;
  std::string mode;
  const std::string wiring = options.wiring.empty() ? experiment.wiring() : options.wiring;
  const Engine engine = options.engine.empty() ? parse_engine(experiment.engine(), options.champion.string(), "experiment.engine")
                                               : parse_engine(options.engine, "command line", "--engine");
  // the episode in this process, every tick told to `recorder` if there is one
  const auto run_inprocess = [&](EpisodeRecorder* recorder) {
    InProcessBus bus;
    InProcessSociety society(bus, champion.robot, parse_wiring(wiring, "--wiring"), 0, engine);
    std::vector<LinkPose> links;
    if (recorder) {
      society.driver().set_tick_observer([&](const TickRecord& r, const std::vector<double>& o) {
        society.bridge().link_poses(links);
        recorder->on_tick(r, o, links);
      });
    }
    Farm farm(bus, FarmOptions{champion.robot.name});
    farm.wait_for_societies(1);
    return farm.run({request}).front();
  };
  std::unique_ptr<EpisodeRecorder> recorder;
  if (!options.record.empty()) {
    recorder = std::make_unique<EpisodeRecorder>(
        options.record, champion.robot, episode,
        std::map<std::string, std::string>{{"champion", options.champion.string()},
                                           {"wiring", wiring},
                                           {"engine", engine_name(engine)}});
  }
  if (options.inprocess) {
    mode = "inprocess-" + wiring + (engine == Engine::kBullet ? "" : std::string("-") + engine_name(engine));
    result = run_inprocess(recorder.get());
  } else {
    JoinedFarm joined = join_dds_farm(
        {options.domain, {}, {}, "evaluate", parse_pool(options.pool, "--pool"), options.secure, "evolver"},
        dds_farm_options(champion.robot.name), 1);
    mode = "dds";
    result = joined.farm->run({request}).front();
    if (recorder) {
      // a DDS society's links are not on the wire: the same episode in this process, which
      // the lockstep tick makes the same bit for bit (the digest says so)
      const EpisodeResult replay = run_inprocess(recorder.get());
      if (replay.trajectory_digest != result.trajectory_digest) {
        std::ostringstream why;
        why << "evaluate: --record: the in-process replay's trajectory digest " << std::hex
            << replay.trajectory_digest << " differs from the DDS episode's "
            << result.trajectory_digest << " (a society not of this build?); nothing recorded";
        throw std::runtime_error(why.str());
      }
    }
  }
  if (recorder) {
    recorder->finish(result);
    std::cerr << "evaluate: recorded " << recorder->ticks() << " ticks to " << options.record.string()
              << std::endl;
  }
  if (!options.trajectory_csv.empty()) {
    std::ostringstream csv;
    csv << "tick,x_m,y_m,z_m,yaw_rad\n";
    for (std::size_t i = 0; 4 * i + 3 < result.trajectory.size(); ++i) {
      csv << i << "," << exact_text(result.trajectory[4 * i]) << ","
          << exact_text(result.trajectory[4 * i + 1]) << ","
          << exact_text(result.trajectory[4 * i + 2]) << ","
          << exact_text(result.trajectory[4 * i + 3]) << "\n";
    }
    write_file_atomically(options.trajectory_csv, csv.str());
  }
  if (!options.trajectory_svg.empty()) {
    std::vector<TopViewBox> boxes;
    for (const auto& b : champion.robot.spec.world().box()) {
      boxes.push_back(
          {b.centre_m().x(), b.centre_m().y(), b.size_m().x(), b.size_m().y(), b.yaw_rad()});
    }
    std::vector<std::pair<double, double>> path;
    for (std::size_t i = 0; 4 * i + 1 < result.trajectory.size(); ++i) {
      path.emplace_back(result.trajectory[4 * i], result.trajectory[4 * i + 1]);
    }
    std::ostringstream title;
    title << champion.robot.name << " from "
          << (episode.place ? "(" + exact_text(episode.x_m) + ", " + exact_text(episode.y_m) + ")"
                            : episode.pose)
          << ": " << std::fixed << std::setprecision(2) << result.measurement("distance_m")
          << " m in " << result.measurement("time_s") << " s, " << std::setprecision(0)
          << result.measurement("obstacle_contact_ticks") << " ticks touching";
    write_file_atomically(options.trajectory_svg, top_view_svg(title.str(), boxes, path));
  }
  if (episode.record_devices && result.ok) {
    GaitAnalysis gait;
    try {
      gait = analyse_gait(result, champion.robot.devices, experiment.control_period_s());
    } catch (const std::invalid_argument& e) {
      throw InputError(options.champion.string(), "gait", e.what(), mode);
    }
    if (!options.gait_csv.empty()) write_file_atomically(options.gait_csv, gait_csv(gait));
    if (!options.gait_svg.empty()) {
      std::ostringstream title;
      const double broken = result.measurement("broken_rule");
      title << champion.robot.name << " " << experiment.task().name() << ", rules "
            << rules_text(episode.rules) << ": " << std::fixed << std::setprecision(0)
            << 1e3 * gait.mean_speed_m_s << " mm/s, " << 1e3 * gait.mean_height_m << " mm high"
            << (broken > 0 ? ", rule " + std::to_string(std::lround(broken)) + " broken"
                           : std::string());
      const long mark = broken > 0 ? std::lround(result.measurement("broken_tick")) : -1;
      write_file_atomically(options.gait_svg, gait_svg(gait, title.str(), mark));
    }
    std::cerr << gait_summary(gait) << std::endl;  // stdout holds the one JSON line only
  }
  out << json_result(result, champion.robot.name, mode, episode) << std::endl;
  return 0;
}

}  // namespace ihu::evolver
