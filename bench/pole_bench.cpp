// Pole balancing with this project's optimisers (ESP, CoSyNE, CMA-ES: evolver_node/esp and
// evolver_node/optimizer), to check them against the published figures
// (shared/reference/esp.md; docs/results.md holds the table). N independent runs of a task,
// each seeded (seed + run index), printing evaluations to solve per run and the mean, median,
// worst, failures, the mean with failures counted at the cap, and wall time. Each solving
// champion can be written as JSON (docs/pole_champion_format.md).
//   pole_bench --task dpv [--optimizer esp|cosyne|cmaes] [--runs 50] [--seed 1]
//              [--max-evaluations 1000000] [--hidden H] [--export-dir DIR] [--trace]
//              ESP:    [--subpopulation-size N] [--stagnation S] [--best-credit] [--phases]
//                      [--queue-stagnation] [--lesion-threshold T] [--init-weight-range R]
//              CoSyNE: [--population M] [--mutation-rate P] [--init-weight-range R]
//                      [--fitness-permutation]
//              CMA-ES: [--population L] [--sigma S] [--mean-range R] [--covariance full|separable]
//                      [--restarts]
//              nets:   [--relax P] [--bias-input B] [--angle-scale A] [--jiggle state|inputs]
//              damping: [--no-generalisation]
// ESP settings default to JMLR 2008 appendix B: full-state tasks feed-forward, no-velocity tasks
// fully recurrent, 5 hidden units (subpopulations); one pole 20 neurons each, burst after 10
// stagnant generations; two poles with velocities 40, after 10; without 100, after 5; mutation
// 0.4 everywhere. CoSyNE's to the same paper's
// section 5: one hidden unit (a fully recurrent net of two units, the output and one hidden, on
// every task: the feed-forward net cannot reverse the force with one), 20 societies with one
// pole and 30 with two, mutation 0.3, initial weights +-10. CMA-ES's to the tutorial's defaults
// (population 4 + floor(3 ln n)) from the origin with sigma 1, on the same net
// (docs/optimizers.md).
#include <algorithm>
#include <functional>
#include <memory>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>

#include "bench/pole/pole_task.hpp"
#include "evolver_node/optimizer/cmaes.hpp"
#include "evolver_node/optimizer/cosyne.hpp"
#include "evolver_node/optimizer/esp_optimizer.hpp"
#include "society/exact_text.hpp"
#include "society/command_line.hpp"

namespace {

using ihu::pole::TaskSpec;

struct RunResult {
  bool solved = false;
  long evaluations = 0;
  int generations = 0;
  std::vector<double> weights;
  int hidden = 0;
  int generalisation = -1;
  // the champion from 4.0 degrees exactly (0.0698 rad; the literature's start is 0.07 rad)
  int steps_from_4_degrees = 0;
};

ihu::NetworkShape shape_of(const TaskSpec& task, int hidden) {
  return ihu::NetworkShape{task.kind, task.inputs(), hidden};
}

struct NetOptions {
  int relax = 1;       // fully recurrent: activation passes per step
  double bias = 1.0;   // fully recurrent: the constant input
  bool trace = false;  // print every generation's best, mean and event
  ihu::pole::Jiggle jiggle = ihu::pole::Jiggle::kState;  // damping fitness
  // damping fitness: the generation's best must also keep >= 200 of the 625 starts (Gruau;
  // ESP's and Igel's criterion); off: 100,000 steps from the standard start suffice (CoSyNE's)
  bool generalisation = true;
};

using OptimizerFactory = std::function<std::unique_ptr<ihu::optimizer::Optimizer>(uint64_t seed)>;

RunResult run_once(const TaskSpec& task, const OptimizerFactory& make, const NetOptions& net_options,
                   uint64_t seed, long max_evaluations) {
  const std::unique_ptr<ihu::optimizer::Optimizer> made = make(seed);
  ihu::optimizer::Optimizer& opt = *made;
  RunResult r;
  while (r.evaluations < max_evaluations) {
    const auto trials = static_cast<std::size_t>(opt.trial_count());
    std::vector<double> fitness(trials, 0.0);
    bool complete = true;
    for (std::size_t t = 0; t < trials; ++t) {
      if (r.evaluations >= max_evaluations) {
        complete = false;
        break;
      }
      const int trial = static_cast<int>(t);
      const int hidden = opt.trial_hidden(trial, 0);
      ihu::pole::PoleNet net(task, hidden, opt.trial_weights(trial, 0), net_options.relax, net_options.bias);
      ++r.evaluations;
      if (task.damping) {
        fitness[t] = ihu::pole::damping_fitness(task, net, net_options.jiggle, net_options.bias);
      } else {
        const int steps = ihu::pole::balance_steps(task, net, ihu::pole::CartPole(task.poles).state(),
                                                   ihu::pole::kSolvedSteps);
        fitness[t] = steps;
        if (steps == ihu::pole::kSolvedSteps) {
          r.solved = true;
          r.weights = opt.trial_weights(trial, 0);
          r.hidden = hidden;
          r.generations = opt.generation() + 1;
          return r;
        }
      }
    }
    if (!complete) break;
    if (task.damping && !opt.testing_generation()) {
      // the generation's best by the damping fitness must balance 100,000 steps and
      // generalise to >= 200 of the 625 starts
      const int best = static_cast<int>(std::max_element(fitness.begin(), fitness.end()) - fitness.begin());
      const std::vector<double> w = opt.trial_weights(best, 0);
      const int hidden = opt.trial_hidden(best, 0);
      ihu::pole::PoleNet net(task, hidden, w, net_options.relax, net_options.bias);
      const int long_steps =
          ihu::pole::balance_steps(task, net, ihu::pole::CartPole(task.poles).state(), ihu::pole::kSolvedSteps);
      if (net_options.trace) std::cout << "  champion test: " << long_steps << " steps";
      if (long_steps == ihu::pole::kSolvedSteps) {
        const int score = net_options.generalisation ? ihu::pole::generalisation_score(task, net) : -1;
        if (net_options.trace && score >= 0) std::cout << ", generalisation " << score << "/625";
        if (!net_options.generalisation || score >= 200) {
          r.solved = true;
          r.weights = w;
          r.hidden = hidden;
          r.generalisation = score;
          r.generations = opt.generation() + 1;
          return r;
        }
      }
    }
    if (task.damping && net_options.trace) std::cout << "\n";
    const ihu::optimizer::GenerationStats& g = opt.tell(fitness);
    if (net_options.trace) {
      std::cout << "  generation " << g.generation + 1 << ": best " << g.best << ", mean " << g.mean
                << ", best-ever " << g.best_ever << ", evaluations " << r.evaluations
                << (g.burst ? ", burst" : "") << (g.lesion ? ", lesion" : "")
                << (g.hidden_change != 0 ? ", hidden " + std::to_string(g.hidden_change) : std::string()) << "\n";
    }
  }
  r.generations = opt.generation();
  return r;
}

// `switches`: the ESP / network switches of the run (everything but --task, --runs, --seed and
// --export-dir), so the file says how to evolve it again.
std::string champion_json(const TaskSpec& task, const NetOptions& net_options, const std::string& optimizer,
                          const std::string& switches, uint64_t seed, const RunResult& r) {
  const bool recurrent = task.kind == ihu::NetworkKind::kRecurrent;
  const ihu::NetworkShape shape = shape_of(task, r.hidden);
  std::ostringstream j;
  j << "{\n  \"format\": \"ihu-pole-champion-1\",\n  \"task\": \"" << task.name << "\",\n"
    << "  \"optimizer\": \"" << optimizer << "\",\n"
    << "  \"poles\": " << task.poles << ",\n  \"velocities\": " << (task.velocities ? "true" : "false") << ",\n"
    << "  \"fitness\": \"" << (task.damping ? "damping" : "standard") << "\",\n"
    << (task.damping ? std::string("  \"damping_jiggle\": \"") +
                           (net_options.jiggle == ihu::pole::Jiggle::kInputs ? "inputs" : "state") + "\",\n" +
                           "  \"damping_solved\": \"" +
                           (net_options.generalisation ? "100000 steps and >= 200 of the 625 starts"
                                                       : "100000 steps") + "\",\n"
                     : std::string())
    << "  \"simulator\": {\"cart_mass_kg\": 1.0, \"pole_half_lengths_m\": [0.5, 0.05], \"pole_masses_kg\": [0.1, 0.01], "
       "\"gravity_m_s2\": -9.8, \"cart_friction\": 0.0005, \"pole_friction\": 0.000002, \"force_n\": 10.0, "
       "\"min_force_n\": 0.0390625, \"track_m\": 2.4, \"failure_angle_rad\": "
    << (task.poles == 1 ? "0.20943951023931956" : "0.62831853071795862")
    << ", \"rk4_step_s\": 0.01, \"rk4_steps_per_action\": 2, \"start\": {\"theta1_rad\": 0.07}, "
       "\"solved_steps\": 100000},\n"
    << "  \"inputs\": [";
  const double angle = task.angle_scale();
  std::vector<std::pair<std::string, double>> inputs{{"x", 2.4}};
  if (task.velocities) inputs.push_back({"x_dot", 10.0});
  for (int p = 1; p <= task.poles; ++p) {
    inputs.push_back({"theta" + std::to_string(p), angle});
    if (task.velocities) inputs.push_back({"theta" + std::to_string(p) + "_dot", p == 1 ? 5.0 : 16.0});
  }
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    j << (i ? ", " : "") << "{\"name\": \"" << inputs[i].first << "\", \"divide_by\": " << ihu::exact_text(inputs[i].second)
      << "}";
  }
  j << "],\n  \"network\": {\n    \"type\": \"" << (shape.kind == ihu::NetworkKind::kRecurrent ? "recurrent" : "feed_forward")
    << "\",\n    \"inputs\": " << shape.inputs << ",\n    \"bias_input\": " << (recurrent ? net_options.bias : ihu::kBiasInput)
    << ",\n    \"relax_passes\": " << (recurrent ? net_options.relax : 1)
    << ",\n    \"hidden\": " << shape.hidden << ",\n    \"output_unit\": "
    << (shape.kind == ihu::NetworkKind::kRecurrent ? "\"hidden unit 1\"" : "\"separate logistic unit\"")
    << ",\n    \"outputs\": 1,\n    \"activation\": \"logistic\",\n"
    << "    \"weight_order\": \"hidden unit by hidden unit: "
    << (shape.kind == ihu::NetworkKind::kRecurrent
            ? "inputs, bias, previous-step activations of units 1..H; the output is unit 1's activation"
            : "inputs, bias, output")
    << "\",\n    \"weights\": [";
  for (std::size_t i = 0; i < r.weights.size(); ++i) j << (i ? ", " : "") << ihu::exact_text(r.weights[i]);
  j << "]\n  },\n  \"output_to_force\": \"F = (2 o - 1) * 10 N, |F| >= 10/256 N\",\n"
    << "  \"seed\": " << seed << ",\n  \"evaluations_to_solve\": " << r.evaluations
    << ",\n  \"balanced_from_4_degrees\": " << r.steps_from_4_degrees
    << ",\n  \"evolved_by\": \"pole_bench --task " << task.name << " --optimizer " << optimizer << " --runs 1 --seed "
    << seed << switches << "\"";
  if (r.generalisation >= 0) {
    // the 625 starts, as levels of each varied state variable (every combination; the rest 0)
    const std::vector<ihu::pole::State> starts = ihu::pole::generalisation_starts();
    const auto levels = [&](const char* name, auto field, std::size_t stride) {
      j << "\"" << name << "\": [";
      for (std::size_t k = 0; k < 5; ++k) j << (k ? ", " : "") << ihu::exact_text(field(starts[k * stride]));
      j << "]";
    };
    j << ",\n  \"generalisation\": {\"steps\": " << ihu::pole::kDampingSteps
      << ", \"required\": 200, \"levels\": {";
    levels("x", [](const ihu::pole::State& st) { return st.x; }, 125);
    j << ", ";
    levels("x_dot", [](const ihu::pole::State& st) { return st.x_dot; }, 25);
    j << ", ";
    levels("theta1", [](const ihu::pole::State& st) { return st.theta[0]; }, 5);
    j << ", ";
    levels("theta1_dot", [](const ihu::pole::State& st) { return st.theta_dot[0]; }, 1);
    j << "}},\n  \"generalisation_starts_balanced\": " << r.generalisation;
  }
  j << "\n}\n";
  return j.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"Pole balancing with ESP, CoSyNE or CMA-ES: evaluations to solve over N seeded runs"};
  ihu::add_version_flag(cli);
  std::string task_name = "dpv", optimizer = "esp";
  int runs = 50;
  uint64_t seed = 1;
  long max_evaluations = 1000000;
  int subpop = 0, hidden = 0, stagnation = 0, population = 0;
  std::filesystem::path export_dir;
  NetOptions net_options;
  bool best_credit = false;
  double lesion_threshold = 0.9;
  cli.add_option("--task", task_name, "one_full, one_novel, dpv, dpnv, dpnv_damping");
  cli.add_option("--optimizer", optimizer, "esp (default), cosyne or cmaes");
  cli.add_option("--runs", runs);
  cli.add_option("--seed", seed, "run k uses seed + k")->check(ihu::kNonNegativeInteger);
  cli.add_option("--max-evaluations", max_evaluations, "a run that has not solved by then fails");
  cli.add_option("--hidden", hidden,
                 "hidden units (ESP: initial subpopulations); default ESP 5, CoSyNE and CMA-ES 2 (fully recurrent: "
                 "one hidden unit beside the output unit; 1 with --network feed_forward)");
  cli.add_option("--subpopulation-size", subpop,
                 "ESP: default 20 (one pole), 40 (two poles, full state) or 100 (two poles, no velocities)");
  cli.add_option("--stagnation", stagnation,
                 "ESP: generations without gain before a burst: default 10, or 5 for two poles without velocities");
  cli.add_option("--population", population,
                 "CoSyNE: societies per generation (default 20 with one pole, 30 with two); CMA-ES: lambda (default 4 + "
                 "floor(3 ln n))");
  double mutation_rate = -1;
  cli.add_option("--mutation-rate", mutation_rate, "ESP: per neuron (default 0.4); CoSyNE: per weight (default 0.3)");
  double sigma = 1, mean_range = 0;
  cli.add_option("--sigma", sigma, "CMA-ES: initial step size (default 1)");
  cli.add_option("--mean-range", mean_range, "CMA-ES: initial mean uniform in [-R, R] (default 0: the origin)");
  std::string covariance = "auto";
  cli.add_option("--covariance", covariance, "CMA-ES: full, separable or auto (default: full up to 1,000 weights)");
  bool restarts = false;
  cli.add_flag("--restarts", restarts, "CMA-ES: IPOP restarts (population x2) when a run stops progressing");
  double population_growth = 2;
  cli.add_option("--population-growth", population_growth,
                 "CMA-ES --restarts: the population is multiplied by this at each restart (default 2, IPOP; 1: "
                 "plain restarts)");
  int restart_stagnation = 0;
  cli.add_option("--restart-stagnation", restart_stagnation,
                 "CMA-ES --restarts: restart when the best is this many generations old (default 10 + ceil(30 n / "
                 "lambda))");
  bool mutate_population = false;
  cli.add_flag("--mutate-population", mutate_population,
               "CoSyNE: mutate every weight of the population (p. 945), not only the offspring's (p. 950)");
  bool fitness_permutation = false;
  cli.add_flag("--fitness-permutation", fitness_permutation,
               "CoSyNE: mark weights for permutation by the paper's Eq. 1 instead of every weight");
  std::string network = "task";
  cli.add_option("--network", network,
                 "feed_forward, recurrent (ESP's fully recurrent net) or task (the default: ESP feed-forward with "
                 "velocities and recurrent without; CoSyNE and CMA-ES recurrent on every task)");
  bool no_generalisation = false;
  cli.add_flag("--no-generalisation", no_generalisation,
               "damping fitness: solved at 100,000 steps from the standard start without the 625-start test "
               "(CoSyNE's JMLR criterion)");
  cli.add_option("--export-dir", export_dir, "write each solving champion as JSON here");
  cli.add_flag("--best-credit", best_credit, "ESP: a neuron's fitness is the best of its trials, not their mean");
  bool phases = false;
  cli.add_flag("--phases", phases,
               "ESP 2.9's phases: burst around the best team since the last size change, lesion that team, no burst after adding a unit");
  bool queue_stagnation = false;
  cli.add_flag("--queue-stagnation", queue_stagnation,
               "ESP 2.9's stagnation test: this generation's best no better than the best-ever of "
               "stagnation - 1 generations before");
  cli.add_option("--lesion-threshold", lesion_threshold, "ESP: size adaptation keeps a lesion at >= this x the best");
  cli.add_option("--relax", net_options.relax, "fully recurrent nets: activation passes per step (default 1)");
  cli.add_option("--bias-input", net_options.bias, "fully recurrent nets: the constant input (default 1)");
  double init_weight_range = 0;
  cli.add_option("--init-weight-range", init_weight_range,
                 "ESP, CoSyNE: initial weights uniform in [-R, R] (default ESP 6, CoSyNE 10)");
  std::string jiggle = "state";
  cli.add_option("--jiggle", jiggle,
                 "damping fitness: 'state' sums |x|+|x'|+|th1|+|th1'| (Gruau, NEAT; default), 'inputs' the "
                 "scaled inputs and the bias (Gomez's ESP code)");
  cli.add_flag("--trace", net_options.trace, "print every generation's best, mean and burst / lesion");
  double angle_scale = 0;
  cli.add_option("--angle-scale", angle_scale,
                 "divide the pole angles by this (rad; default the failure angle, 0.2094 or 0.6283; "
                 "the reference's no-velocity inputs use 0.52)");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& bad) {
    return ihu::command_line_exit(cli, bad);
  }
  const auto bad = [](const std::string& flag, const std::string& problem, const std::string& value) {
    std::cerr << "command line: " << flag << ": " << problem << " (value '" << value << "')" << std::endl;
    return 2;
  };
  TaskSpec task;
  try {
    task = ihu::pole::task_spec(task_name);
  } catch (const std::exception& e) {
    std::cerr << "command line: --task: " << e.what() << std::endl;
    return 2;
  }
  if (optimizer != "esp" && optimizer != "cosyne" && optimizer != "cmaes") {
    return bad("--optimizer", "not esp, cosyne or cmaes", optimizer);
  }
  if (!(angle_scale >= 0) || angle_scale > 10) return bad("--angle-scale", "must be in (0, 10] rad", std::to_string(angle_scale));
  task.angle_scale_rad = angle_scale;
  for (const auto& [name, value] : {std::pair<const char*, long>{"--runs", runs}, {"--max-evaluations", max_evaluations}}) {
    if (value < 1) return bad(name, "must be positive", std::to_string(value));
  }
  if (hidden < 0 || hidden > 64) return bad("--hidden", "must be in [1, 64]", std::to_string(hidden));
  if (population < 0) return bad("--population", "must be positive", std::to_string(population));
  if (!(init_weight_range >= 0) || init_weight_range > 1e6) {
    return bad("--init-weight-range", "must be positive", ihu::exact_text(init_weight_range));
  }
  if (mutation_rate != -1 && !(mutation_rate >= 0 && mutation_rate <= 1)) {
    return bad("--mutation-rate", "must be in [0, 1]", ihu::exact_text(mutation_rate));
  }
  if (!(sigma > 0) || sigma > 1e6) return bad("--sigma", "must be in (0, 1e6]", ihu::exact_text(sigma));
  if (!(mean_range >= 0) || mean_range > 1e6) return bad("--mean-range", "must be in [0, 1e6]", ihu::exact_text(mean_range));
  if (!(population_growth >= 1 && population_growth <= 100)) {
    return bad("--population-growth", "must be in [1, 100]", ihu::exact_text(population_growth));
  }
  if (covariance != "auto" && covariance != "full" && covariance != "separable") {
    return bad("--covariance", "not auto, full or separable", covariance);
  }
  if (jiggle == "inputs") {
    net_options.jiggle = ihu::pole::Jiggle::kInputs;
  } else if (jiggle != "state") {
    return bad("--jiggle", "not 'state' or 'inputs'", jiggle);
  }
  if (net_options.relax < 1) return bad("--relax", "must be at least 1", std::to_string(net_options.relax));
  net_options.generalisation = !no_generalisation;
  // CoSyNE and CMA-ES default to the fully recurrent net on every task: the feed-forward net's
  // output unit has no bias, so one hidden unit cannot reverse the force (docs/optimizers.md)
  if (network == "recurrent" || (network == "task" && optimizer != "esp")) {
    task.kind = ihu::NetworkKind::kRecurrent;
  } else if (network == "feed_forward") {
    if (!task.velocities) return bad("--network", "a task without velocities needs a recurrent network", network);
    task.kind = ihu::NetworkKind::kFeedForward;
  } else if (network != "task") {
    return bad("--network", "not feed_forward, recurrent or task", network);
  }
  const bool recurrent = ihu::pole::PoleNet::recurrent(task);
  if (hidden == 0) hidden = optimizer == "esp" ? 5 : recurrent ? 2 : 1;  // 2: the output and one hidden unit
  const ihu::esp::NeuronLayout layout{ihu::pole::PoleNet::head(task), recurrent, ihu::pole::PoleNet::tail(task)};
  const ihu::optimizer::Genome genome{1, hidden, layout};

  OptimizerFactory make;
  std::string description;
  try {
    if (optimizer == "esp") {
      ihu::esp::EspParams params;
      params.hidden_units = hidden;
      // JMLR 2008 appendix B: one pole 20 neurons, burst after 10; two poles with velocities
      // 40, after 10; without 100, after 5
      params.subpopulation_size = subpop > 0 ? subpop : task.poles == 1 ? 20 : task.velocities ? 40 : 100;
      params.stagnation = stagnation > 0 ? stagnation : task.poles == 1 || task.velocities ? 10 : 5;
      params.mutation_rate = mutation_rate >= 0 ? mutation_rate : 0.4;
      params.best_credit = best_credit;
      params.queue_stagnation = queue_stagnation;
      params.phases = phases;
      params.lesion_threshold = lesion_threshold;
      params.init_weight_range = init_weight_range > 0 ? init_weight_range : 6;
      make = [=](uint64_t s) { return std::make_unique<ihu::optimizer::EspOptimizer>(params, 1, layout, s); };
    } else if (optimizer == "cosyne") {
      ihu::optimizer::CosyneParams params;
      params.population_size = population > 0 ? population : (task.poles == 1 ? 20 : 30);
      params.mutation_rate = mutation_rate >= 0 ? mutation_rate : 0.3;
      params.init_weight_range = init_weight_range > 0 ? init_weight_range : 10;
      params.fitness_permutation = fitness_permutation;
      params.mutate_population = mutate_population;
      make = [=](uint64_t s) { return std::make_unique<ihu::optimizer::Cosyne>(params, genome, s); };
    } else {
      ihu::optimizer::CmaesParams params;
      params.population = population;
      params.initial_sigma = sigma;
      params.init_mean_range = mean_range;
      params.restarts = restarts;
      params.stagnation = restart_stagnation;
      params.population_growth = population_growth;
      params.covariance = covariance == "full"        ? ihu::optimizer::CmaesParams::Covariance::kFull
                          : covariance == "separable" ? ihu::optimizer::CmaesParams::Covariance::kSeparable
                                                      : ihu::optimizer::CmaesParams::Covariance::kAuto;
      make = [=](uint64_t s) { return std::make_unique<ihu::optimizer::Cmaes>(params, genome, s); };
    }
    description = make(seed)->describe();
  } catch (const std::invalid_argument& e) {
    std::cerr << "command line: " << e.what() << std::endl;
    return 2;
  }
  if (!export_dir.empty()) {
    std::error_code error;
    std::filesystem::create_directories(export_dir, error);
    if (error || !std::filesystem::is_directory(export_dir)) {
      return bad("--export-dir", "cannot be created: " + error.message(), export_dir.string());
    }
  }
  std::string switches;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    const std::string name = arg.substr(0, arg.find('='));
    if (name == "--task" || name == "--runs" || name == "--seed" || name == "--export-dir" || name == "--optimizer") {
      if (name == arg) ++a;  // "--seed 5": skip the value too
    } else if (arg != "--trace") {
      switches += " " + arg;
    }
  }

  std::cout << "pole " << task.name << ": " << description << ", " << (recurrent ? "fully recurrent" : "feed-forward")
            << " networks of " << hidden << " unit(s)";
  if (optimizer == "esp") {
    std::cout << (best_credit ? ", best-of-trials credit" : "") << (queue_stagnation ? ", ESP 2.9 queue stagnation" : "")
              << (phases ? ", ESP 2.9 phases" : "") << ", lesion threshold " << lesion_threshold;
  }
  if (recurrent) {
    std::cout << ", " << net_options.relax << " pass(es) per step, bias input " << ihu::exact_text(net_options.bias);
  }
  if (task.damping) std::cout << (net_options.generalisation ? ", solved with the 625-start test" : ", solved at 100,000 steps");
  std::cout << "; " << runs << " runs, seeds " << seed << ".." << seed + static_cast<uint64_t>(runs) - 1 << std::endl;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<long> solved;
  int failures = 0;
  for (int k = 0; k < runs; ++k) {
    const uint64_t s = seed + static_cast<uint64_t>(k);
    RunResult r = run_once(task, make, net_options, s, max_evaluations);
    std::cout << "run " << std::setw(3) << k << " seed " << s << ": "
              << (r.solved ? "solved after " : "FAILED after ") << r.evaluations << " evaluations, "
              << r.generations << " generations";
    if (r.generalisation >= 0) std::cout << ", generalisation " << r.generalisation << "/625";
    std::cout << std::endl;
    if (!r.solved) {
      ++failures;
      continue;
    }
    solved.push_back(r.evaluations);
    if (!export_dir.empty()) {
      ihu::pole::PoleNet net(task, r.hidden, r.weights, net_options.relax, net_options.bias);
      ihu::pole::State from4 = ihu::pole::CartPole(task.poles).state();
      from4.theta[0] = 4.0 * M_PI / 180.0;
      r.steps_from_4_degrees = ihu::pole::balance_steps(task, net, from4, ihu::pole::kSolvedSteps);
      const auto file = export_dir / ("pole_" + task.name + "_seed" + std::to_string(s) + ".json");
      std::ofstream out(file);
      out << champion_json(task, net_options, optimizer, switches, s, r);
      if (!out.flush()) {
        std::cerr << file.string() << ": cannot be written" << std::endl;
        return 1;
      }
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::sort(solved.begin(), solved.end());
  double mean = 0;
  for (long e : solved) mean += static_cast<double>(e);
  const double capped = (mean + static_cast<double>(failures) * static_cast<double>(max_evaluations)) / runs;
  if (!solved.empty()) mean /= static_cast<double>(solved.size());
  const double median = solved.empty() ? 0
                        : solved.size() % 2 ? static_cast<double>(solved[solved.size() / 2])
                                            : 0.5 * static_cast<double>(solved[solved.size() / 2 - 1] + solved[solved.size() / 2]);
  std::cout << std::fixed << std::setprecision(0) << "pole " << task.name << ": " << runs << " runs, "
            << solved.size() << " solved, " << failures << " failed (cap " << max_evaluations << " evaluations); "
            << "evaluations to solve: mean " << mean << ", median " << median << ", worst "
            << (solved.empty() ? 0 : solved.back()) << ", mean with failures at the cap " << capped
            << std::setprecision(1) << "; wall " << wall << " s" << std::endl;
  return 0;
}
