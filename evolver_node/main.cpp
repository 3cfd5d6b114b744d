// evolver_node: ESP over every IHU network of a robot, evaluated on IHU societies.
//   hears: ihu/manifest (which societies exist), ihu/episode_result
//   says:  ihu/chromosome (one per IHU per evaluation), ihu/episode_start
#include <iostream>

#include <CLI/CLI.hpp>

#include "dds/dds_fabric.hpp"
#include "evolver_node/commands.hpp"
#include "evolver_node/checkpoint.hpp"
#include "evolver_node/evolution.hpp"
#include "evolver_node/experiment.hpp"
#include "society/input_error.hpp"
#include "society/command_line.hpp"
#include "society/shutdown_signal.hpp"

int main(int argc, char** argv) {
  // before any thread: Ctrl-C / TERM stop the work where it can stop (between episodes),
  // unwinding everything (DDS participants, files); a run resumes from its last checkpoint
  const ihu::StopOnSignal stop;
  ihu::stop_with_launcher();
  CLI::App cli{"Evolver of IHU societies (ESP)"};
  ihu::add_version_flag(cli);
  cli.require_subcommand(1);
  ihu::evolver::EvolveOptions evolve;
  evolve.domain = ihu::dds::default_domain();
  evolve.pool = ihu::dds::default_pool();
  auto* e = cli.add_subcommand("evolve", "evolve a society; writes champion, CSV and plot to the run dir");
  e->add_option("--config", evolve.config, "experiment config (protobuf text)");
  e->add_option("--run-dir", evolve.run_dir, "output directory");
  e->add_option("--resume", evolve.resume, "continue RUN_DIR from its checkpoint");
  e->add_option("--checkpoint", evolve.checkpoint, "with --resume: this checkpoint file (default RUN_DIR/checkpoint.pb)");
  auto* e_inprocess = e->add_flag("--inprocess", evolve.inprocess, "compose the society in this process (no DDS)");
  auto* e_workers = e->add_option("--workers", evolve.workers, "in-process: societies on this many threads");
  // a DDS flag beside --inprocess, or an in-process one without it, would be ignored: refused
  e_workers->needs(e_inprocess);
  e->add_option("--societies", evolve.societies, "DDS societies to wait for")->check(CLI::Range(1, 100000))->excludes(e_inprocess);
  e->add_option("--domain", evolve.domain, "DDS domain id")->excludes(e_inprocess);
  e->add_option("--pool", evolve.pool, "DDS: use the societies of this pool (default: $IHU_POOL or 'default')")
      ->excludes(e_inprocess);
  evolve.secure = ihu::dds::default_secure_dir().string();
  e->add_option("--secure", evolve.secure, "DDS-Security: the society's directory from launch_scripts/secure_society.sh (default: $IHU_SECURE)")->excludes(e_inprocess);
  e->add_option("--seed", evolve.seed, "override the config's seed")->check(ihu::kNonNegativeInteger);
  e->add_option("--generations", evolve.generations, "override the config's generation count");

  ihu::evolver::EvaluateOptions evaluate;
  evaluate.domain = ihu::dds::default_domain();
  evaluate.pool = ihu::dds::default_pool();
  auto* v = cli.add_subcommand("evaluate", "run one episode of a champion; prints one JSON line");
  v->add_option("--champion", evaluate.champion, "champion file")->required();
  auto* v_inprocess = v->add_flag("--inprocess", evaluate.inprocess, "compose the society in this process (no DDS)");
  v->add_option("--wiring", evaluate.wiring, "in-process wiring: mesh or relay")->needs(v_inprocess);
  v->add_option("--engine", evaluate.engine, "in-process engine: bullet or mujoco (default: the experiment's)");
  v->add_option("--domain", evaluate.domain, "DDS domain id")->excludes(v_inprocess);
  v->add_option("--pool", evaluate.pool, "DDS: use a society of this pool")->excludes(v_inprocess);
  evaluate.secure = ihu::dds::default_secure_dir().string();
  v->add_option("--secure", evaluate.secure, "DDS-Security: the society's directory from launch_scripts/secure_society.sh (default: $IHU_SECURE)")->excludes(v_inprocess);
  v->add_option("--seed", evaluate.seed, "episode seed")->check(ihu::kNonNegativeInteger);
  v->add_option("--start", evaluate.start, "start x,y,yaw (m, m, rad)");
  v->add_option("--pose", evaluate.pose, "named start pose of the robot");
  v->add_option("--duration-s", evaluate.duration_s, "episode length in simulated seconds");
  v->add_option("--substeps", evaluate.substeps, "physics substeps per control period (default: the experiment's)");
  v->add_option("--trajectory-csv", evaluate.trajectory_csv, "write the base trajectory here");
  v->add_option("--trajectory-svg", evaluate.trajectory_svg, "draw the world and the path here");
  v->add_option("--rules", evaluate.rules, "tasks with rules: the rules on, e.g. 1,2,3,4 or none (default: the champion's)");
  v->add_option("--gait-csv", evaluate.gait_csv, "write the gait analysis (feet down, speed, height, drift per tick) here");
  v->add_option("--gait-svg", evaluate.gait_svg, "draw the gait diagram, speed, height and heading drift here");
  v->add_option("--record", evaluate.record, "write every tick as MCAP here (Foxglove, Lichtblick, view.sh)");
  std::filesystem::path plot_dir;
  std::string plot_robot = "robot";
  auto* p = cli.add_subcommand(
      "plot", "redraw RUN_DIR/fitness.svg, best_trials.svg and rules.svg from the run's CSVs");
  p->add_option("--run-dir", plot_dir, "run directory")->required();
  p->add_option("--robot", plot_robot, "robot name for the title");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& bad) {
    // a bad command line is bad input (status 2, which the launchers do not restart); --help
    // is no error
    return ihu::command_line_exit(cli, bad);
  }
  try {
    if (e->parsed()) return ihu::evolver::run_evolve(evolve, std::cout);
    if (p->parsed()) {
      // the run's optimiser names the plot, from its checkpoint (ESP without one)
      std::string optimizer = "esp";
      if (std::filesystem::exists(plot_dir / ihu::evolver::kCheckpointFile)) {
        optimizer = ihu::evolver::optimizer_name(
            ihu::evolver::read_checkpoint(plot_dir / ihu::evolver::kCheckpointFile).experiment());
      }
      ihu::evolver::write_fitness_plot(plot_dir / "fitness.svg", plot_robot,
                                       ihu::evolver::read_generations_csv(plot_dir / "generations.csv"),
                                       ihu::evolver::optimizer_label(optimizer));
      if (std::filesystem::exists(plot_dir / "best_trials.csv")) {
        ihu::evolver::write_best_trials_plot(plot_dir, plot_robot);
      }
      if (std::filesystem::exists(plot_dir / "rules.csv"))
        ihu::evolver::write_rules_plot(plot_dir, plot_robot);
      if (std::filesystem::exists(plot_dir / "schedule.csv"))
        ihu::evolver::write_schedule_plot(plot_dir, plot_robot);
      return 0;
    }
    return ihu::evolver::run_evaluate(evaluate, std::cout);
  } catch (const ihu::InputError& error) {
    std::cerr << error.what() << std::endl;
    return ihu::kExitBadInput;
  } catch (const ihu::Stopped&) {
    std::cerr << "evolver_node: stopped by signal " << ihu::StopOnSignal::signal_number()
              << "; an evolve run resumes from its last checkpoint (--resume RUN_DIR)" << std::endl;
    return ihu::stopped_exit_code(ihu::StopOnSignal::signal_number());
  } catch (const std::exception& error) {
    std::cerr << "evolver_node: " << error.what() << std::endl;
    return 1;
  }
}
