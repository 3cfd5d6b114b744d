#include "evolver_node/experiment.hpp"

#include <cmath>
#include <sstream>

#include "evolver_node/champion.hpp"
#include "evolver_node/esp/rng.hpp"
#include "evolver_node/optimizer/cmaes.hpp"
#include "evolver_node/optimizer/cmaes_per_network.hpp"
#include "evolver_node/optimizer/cosyne.hpp"
#include "evolver_node/optimizer/esp_optimizer.hpp"
#include "society/engine.hpp"
#include "society/input_error.hpp"
#include "society/text_proto.hpp"
#include "tasks/task.hpp"

namespace ihu::evolver {
namespace {

template <typename T>
std::string str(T v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

template <typename T>
void require_range(const std::string& file, const std::string& field, T value, T lo, T hi) {
  if (!(value >= lo && value <= hi)) {
    throw InputError(file, field, "must be in [" + str(lo) + ", " + str(hi) + "]", str(value));
  }
}

// A field that names a pose of the robot.
void require_pose(const std::string& file, const std::string& field, const RobotDescription& robot,
                  const std::string& name) {
  for (const auto& p : robot.spec.pose()) {
    if (p.name() == name) return;
  }
  throw InputError(file, field, "robot " + robot.name + " has no such pose", name);
}

}  // namespace

std::vector<double> initial_champion_weights(const schema::Experiment& e,
                                             const RobotDescription& robot,
                                             const std::string& file) {
  const std::string field = "optimizer.cmaes.initial_champion";
  const std::string& name = e.optimizer().cmaes().initial_champion();
  if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..") {
    throw InputError(file, field, "a file name in robots/" + robot.name + "/champions/", name);
  }
  const std::filesystem::path path = robot.directory / "champions" / name;
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(file, field, "no such champion: " + path.string(), name);
  }
  const LoadedChampion c = load_champion(path, robot.directory.parent_path());
  const NetworkShape shape = network_shape(e, robot);
  if (c.robot.name != robot.name || c.shape.kind != shape.kind || c.shape.inputs != shape.inputs ||
      c.shape.hidden != shape.hidden) {
    throw InputError(
        file, field,
        "the champion's networks (" + c.robot.name + ", " + std::to_string(c.shape.inputs) +
            " inputs, " + std::to_string(c.shape.hidden) +
            " hidden) are not the experiment's shape (" + robot.name + ", " +
            std::to_string(shape.inputs) + " inputs, " + std::to_string(shape.hidden) + " hidden)",
        name);
  }
  std::vector<double> weights;
  for (const auto& net : c.champion.network()) {
    if (net.has_hidden() && net.hidden() != shape.hidden) {
      throw InputError(file, field,
                       "network " + net.device() + " has " + std::to_string(net.hidden()) +
                           " hidden units, the experiment " + std::to_string(shape.hidden),
                       name);
    }
    weights.insert(weights.end(), net.weight().begin(), net.weight().end());
  }
  return weights;
}

void validate_experiment(const schema::Experiment& e, const RobotDescription& robot,
                         const std::string& file) {
  require_range(file, "generations", e.generations(), 1, 1000000);
  if (e.has_esp() && e.has_optimizer()) {
    throw InputError(file, "optimizer", "set beside the top-level esp block (use one of them)",
                     optimizer_name(e));
  }
  if (e.has_optimizer() &&
      e.optimizer().algorithm_case() == schema::OptimizerConfig::ALGORITHM_NOT_SET) {
    throw InputError(file, "optimizer", "needs one of esp, cosyne or cmaes", "{}");
  }
  const std::string opt = optimizer_name(e);
  // the block's fields are named as written: optimizer.esp.x, or esp.x for the top-level block
  const std::string block = e.has_optimizer() ? "optimizer." + opt + "." : "esp.";
  int largest_hidden = hidden_units(e);
  if (opt == "esp") {
    const auto& esp = esp_config(e);
    require_range(file, block + "hidden_units", esp.hidden_units(), 1, 64);
    require_range(file, block + "subpopulation_size", esp.subpopulation_size(), 4, 100000);
    if (esp.subpopulation_size() % 2 != 0) {
      throw InputError(file, block + "subpopulation_size", "must be even",
                       str(esp.subpopulation_size()));
    }
    require_range(file, block + "mutation_rate", esp.mutation_rate(), 0.0, 1.0);
    require_range(file, block + "stagnation", esp.stagnation(), 1, 1000000);
    require_range(file, block + "trials_per_neuron", esp.trials_per_neuron(), 1, 10000);
    require_range(file, block + "init_weight_range", esp.init_weight_range(), 1e-9, 1e6);
    require_range(file, block + "cauchy_scale", esp.cauchy_scale(), 1e-12, 1e6);
    require_range(file, block + "cauchy_bound", esp.cauchy_bound(), 1e-12, 1e9);
    if (esp.has_burst_scale())
      require_range(file, block + "burst_scale", esp.burst_scale(), 1e-12, 1e6);
    require_range(file, block + "burst_fraction", esp.burst_fraction(), 1e-9, 1.0);
    require_range(file, block + "max_hidden_units", esp.max_hidden_units(), esp.hidden_units(), 64);
    require_range(file, block + "lesion_threshold", esp.lesion_threshold(), 0.0, 1.0);
    require_range(file, block + "init_connections", esp.init_connections(), 0,
                  static_cast<int>(robot.devices.size()));
    require_range(file, block + "prune_rate", esp.prune_rate(), 0.0, 1.0);
    if (esp.adapt_size()) largest_hidden = esp.max_hidden_units();
  } else if (opt == "cosyne") {
    const auto& c = e.optimizer().cosyne();
    require_range(file, block + "hidden_units", c.hidden_units(), 1, 64);
    require_range(file, block + "population_size", c.population_size(), 4, 100000);
    require_range(file, block + "mutation_rate", c.mutation_rate(), 0.0, 1.0);
    require_range(file, block + "cauchy_scale", c.cauchy_scale(), 1e-12, 1e6);
    require_range(file, block + "cauchy_bound", c.cauchy_bound(), 1e-12, 1e9);
    require_range(file, block + "init_weight_range", c.init_weight_range(), 1e-9, 1e6);
    require_range(file, block + "parent_fraction", c.parent_fraction(), 1e-9, 1.0 / 3.0);
    if (c.parent_fraction() * c.population_size() < 1) {
      throw InputError(file, block + "parent_fraction",
                       "leaves no parent in a population of " + str(c.population_size()),
                       str(c.parent_fraction()));
    }
  } else {
    const auto& c = e.optimizer().cmaes();
    require_range(file, block + "hidden_units", c.hidden_units(), 1, 64);
    if (c.has_population()) require_range(file, block + "population", c.population(), 2, 100000);
    require_range(file, block + "initial_sigma", c.initial_sigma(), 1e-12, 1e6);
    require_range(file, block + "init_mean_range", c.init_mean_range(), 0.0, 1e6);
    require_range(file, block + "population_growth", c.population_growth(), 1.0, 100.0);
    require_range(file, block + "max_restarts", c.max_restarts(), 0, 100);
    if (c.has_restart_stagnation())
      require_range(file, block + "restart_stagnation", c.restart_stagnation(), 0, 1000000);
    if (c.per_network() && c.restarts()) {
      throw InputError(file, block + "restarts", "not with per_network (every instance keeps one population)",
                       "true");
    }
    NetworkShape s = network_shape(e, robot);
    if (c.has_initial_champion()) initial_champion_weights(e, robot, file);
    const long long n = static_cast<long long>(c.per_network() ? 1 : s.inputs) * s.weight_count();
    if (c.covariance() == schema::CmaesConfig::FULL &&
        n > optimizer::CmaesParams::kFullCovarianceMax) {
      throw InputError(file, block + "covariance",
                       "a full covariance of " + std::to_string(n) + " weights needs " +
                           std::to_string(n * n * 8 * 3 / 1000000) + " MB (use SEPARABLE or AUTO)",
                       "FULL");
    }
  }
  {
    // the largest network the run can make must fit one chromosome message
    NetworkShape largest = network_shape(e, robot);
    largest.hidden = largest_hidden;
    if (largest.weight_count() > kMaxChromosomeWeights) {
      const bool grows = opt == "esp" && esp_config(e).adapt_size();
      throw InputError(file, block + (grows ? "max_hidden_units" : "hidden_units"),
                       "networks of " + std::to_string(largest.weight_count()) +
                           " weights exceed the " + std::to_string(kMaxChromosomeWeights) +
                           " a chromosome message carries",
                       str(largest.hidden));
    }
  }
  require_range(file, "control_period_s", e.control_period_s(), kMinControlPeriod_s,
                kMaxControlPeriod_s);
  require_range(file, "substeps", e.substeps(), 1, kMaxSubsteps);
  require_range(file, "physics.solver_iterations", e.physics().solver_iterations(), 1,
                kMaxSolverIterations);
  require_range(file, "physics.solver_residual_threshold", e.physics().solver_residual_threshold(),
                0.0, kMaxSolverResidualThreshold);
  require_range(file, "physics.contact_erp", e.physics().contact_erp(), 0.0, 1.0);
  require_range(file, "physics.collision_margin_m", e.physics().collision_margin_m(), 0.0,
                kMaxCollisionMargin_m);
  require_range(file, "task.episode_s", e.task().episode_s(), 1e-3, 86400.0);
  require_episode_ticks(e, file, "task.episode_s");
  parse_engine(e.engine(), file, "engine");
  if (e.wiring() != "mesh" && e.wiring() != "relay") {
    throw InputError(file, "wiring", "must be mesh or relay", e.wiring());
  }
  bool known = false;
  for (const auto& name : tasks::task_names()) known = known || name == e.task().name();
  if (!known) {
    throw InputError(file, "task.name", "unknown task", e.task().name());
  }
  try {
    tasks::make_task(e.task().name(), robot.devices);
  } catch (const std::exception& error) {
    throw InputError(file, "task.name",
                     std::string("does not fit robot ") + robot.name + ": " + error.what(),
                     e.task().name());
  }
  const int rule_count = tasks::task_rule_count(e.task().name());
  uint32_t switched = 0;
  for (int i = 0; i < e.task().rule_switch_size(); ++i) {
    const auto& sw = e.task().rule_switch(i);
    const std::string field = "task.rule_switch[" + std::to_string(i) + "]";
    if (rule_count == 0) {
      throw InputError(file, field, "task " + e.task().name() + " has no rules to switch",
                       str(sw.rule()));
    }
    require_range(file, field + ".rule", sw.rule(), 1, rule_count);
    const uint32_t bit = 1u << (sw.rule() - 1);
    if (switched & bit)
      throw InputError(file, field + ".rule", "switched on twice", str(sw.rule()));
    switched |= bit;
    if (!sw.has_after_generations() && !sw.has_at_fitness()) {
      throw InputError(file, field, "needs after_generations or at_fitness", str(sw.rule()));
    }
    if (sw.has_after_generations()) {
      require_range(file, field + ".after_generations", sw.after_generations(), 1, 1000000);
    }
    if (sw.has_at_fitness() && !std::isfinite(sw.at_fitness())) {
      throw InputError(file, field + ".at_fitness", "must be finite", str(sw.at_fitness()));
    }
  }
  require_range(file, "task.contact_debounce_ticks", e.task().contact_debounce_ticks(), 1, 100);
  if (e.task().contact_debounce_ticks() != 1 && rule_count == 0) {
    throw InputError(file, "task.contact_debounce_ticks",
                     "task " + e.task().name() + " judges no contacts",
                     str(e.task().contact_debounce_ticks()));
  }
  require_range(file, "task.random_starts", e.task().random_starts(), 0, 1000);
  require_range(file, "task.start_clearance_m", e.task().start_clearance_m(), 0.0, 100.0);
  if (e.task().random_starts() > 0 && robot.spec.world().box_size() == 0) {
    throw InputError(
        file, "task.random_starts",
        "needs a world with boxes to bound the region (robot " + robot.name + " has none)",
        str(e.task().random_starts()));
  }
  for (int i = 0; i < e.task().start_size(); ++i) {
    const auto& s = e.task().start(i);
    const std::string field = "task.start[" + std::to_string(i) + "].pose";
    bool found = false;
    for (const auto& p : robot.spec.pose()) found = found || p.name() == s.pose();
    if (!found)
      throw InputError(file, field, "robot " + robot.name + " has no such pose", s.pose());
    const std::string at = "task.start[" + std::to_string(i) + "].";
    if (!std::isfinite(s.x_m())) throw InputError(file, at + "x_m", "must be finite", str(s.x_m()));
    if (!std::isfinite(s.y_m())) throw InputError(file, at + "y_m", "must be finite", str(s.y_m()));
    if (!std::isfinite(s.yaw_rad()))
      throw InputError(file, at + "yaw_rad", "must be finite", str(s.yaw_rad()));
  }
  if (e.task().has_start_schedule()) {
    const auto& sc = e.task().start_schedule();
    const std::string at = "task.start_schedule.";
    require_pose(file, at + "from_pose", robot, sc.from_pose());
    if (e.task().start_size() != 1 || e.task().random_starts() != 0) {
      throw InputError(
          file, at + "from_pose",
          "a schedule leads to the task's one start (task.start: exactly one, no random_starts)",
          sc.from_pose());
    }
    if (sc.from_pose() == e.task().start(0).pose()) {
      throw InputError(file, at + "from_pose", "is the task's start itself", sc.from_pose());
    }
    require_range(file, at + "stages", sc.stages(), 2, 100);
    if (!sc.has_advance_at_fitness()) {
      throw InputError(file, at + "advance_at_fitness", "must be set", "");
    }
    if (!std::isfinite(sc.advance_at_fitness())) {
      throw InputError(file, at + "advance_at_fitness", "must be finite",
                       str(sc.advance_at_fitness()));
    }
    require_range(file, at + "max_generations_per_stage", sc.max_generations_per_stage(), 0,
                  1000000);
    if (e.task().rule_switch_size() > 0) {
      throw InputError(file, at + "from_pose",
                       "set beside task.rule_switch (one kind of incremental evolution per run)",
                       sc.from_pose());
    }
  }
  if (e.task().has_shaping()) {
    const auto& sh = e.task().shaping();
    const std::string at = "task.shaping.";
    const bool lift_credit = sh.lift_credit_cap() > 0;
    require_range(file, at + "lift_credit_cap", sh.lift_credit_cap(), 0, 10000);
    if (lift_credit && e.task().name() != "walk") {
      throw InputError(file, at + "lift_credit_cap",
                       "needs task walk (the task that measures each paw's lifts), not " + e.task().name(),
                       std::to_string(sh.lift_credit_cap()));
    }
    if (lift_credit && !(sh.ihu_credit_weight() > 0)) {
      throw InputError(file, at + "lift_credit_cap", "needs ihu_credit_weight > 0 (it is a per-IHU credit)",
                       std::to_string(sh.lift_credit_cap()));
    }
    require_range(file, at + "soft_rules_weight", sh.soft_rules_weight(), 0.0, 1e6);
    if (sh.soft_rules_weight() > 0 && e.task().name() != "walk") {
      throw InputError(file, at + "soft_rules_weight",
                       "needs task walk (the task whose rules it measures as shares), not " + e.task().name(),
                       str(sh.soft_rules_weight()));
    }
    require_range(file, at + "swing_credit_cap", sh.swing_credit_cap(), 0, 10000);
    if (sh.swing_credit_cap() > 0 && !(sh.soft_rules_weight() > 0)) {
      throw InputError(file, at + "swing_credit_cap",
                       "needs soft_rules_weight > 0 (the whole episodes that measure each joint's swings)",
                       std::to_string(sh.swing_credit_cap()));
    }
    if (sh.swing_credit_cap() > 0 && !(sh.ihu_credit_weight() > 0)) {
      throw InputError(file, at + "swing_credit_cap", "needs ihu_credit_weight > 0 (it is a per-IHU credit)",
                       std::to_string(sh.swing_credit_cap()));
    }
    // the pose is what the closeness and the joint credits measure: needed unless neither counts
    const bool needs_pose = sh.weight() > 0 || (sh.ihu_credit_weight() > 0 && !lift_credit) || sh.has_pose();
    if (needs_pose) require_pose(file, at + "pose", robot, sh.pose());
    require_range(file, at + "weight", sh.weight(), lift_credit ? 0.0 : 1e-12, 1e6);
    require_range(file, at + "min_scale_rad", sh.min_scale_rad(), 1e-6, 1e3);
    require_range(file, at + "relay_weight", sh.relay_weight(), 0.0, 1e6);
    require_range(file, at + "fitness_weight", sh.fitness_weight(), 1e-12, 1e6);
    require_range(file, at + "survival_weight", sh.survival_weight(), 0.0, 1e6);
    require_range(file, at + "gait_weight", sh.gait_weight(), 0.0, 1e6);
    if (sh.gait_weight() > 0 && !lift_credit) {
      throw InputError(file, at + "gait_weight", "needs lift_credit_cap > 0 (the count it is capped at)",
                       str(sh.gait_weight()));
    }
    if (sh.lift_credit_counts() != schema::FitnessShaping::LIFTS && !lift_credit) {
      throw InputError(file, at + "lift_credit_counts", "needs lift_credit_cap > 0",
                       schema::FitnessShaping::LiftCount_Name(sh.lift_credit_counts()));
    }
    require_range(file, at + "ihu_credit_weight", sh.ihu_credit_weight(), 0.0, 1e6);
    require_range(file, at + "overshoot_scale_rad", sh.overshoot_scale_rad(), 0.0, 1e3);
    if (sh.overshoot_scale_rad() > 0 && sh.scale() != schema::FitnessShaping::START_DISTANCE) {
      throw InputError(file, at + "overshoot_scale_rad",
                       "needs scale: START_DISTANCE (past the pose means away from the start)",
                       str(sh.overshoot_scale_rad()));
    }
    const bool per_network = optimizer_name(e) == "cmaes" && e.optimizer().cmaes().per_network();
    if (sh.ihu_credit_weight() > 0 && optimizer_name(e) != "esp" && !per_network) {
      throw InputError(file, at + "ihu_credit_weight",
                       "needs ESP or cmaes.per_network (" + optimizer_label(optimizer_name(e)) +
                           " credits whole trials, not an IHU's part of one)",
                       str(sh.ihu_credit_weight()));
    }
    if (e.task().has_start_schedule()) {
      throw InputError(file, at + "pose",
                       "set beside task.start_schedule (one way of helping the search per run)",
                       sh.pose());
    }
    // Beside the paper's rule schedule, the credits that judge an episode under the rules that
    // are on (the task's weight, survival, lifts or steps, relays) are allowed; a pose's
    // closeness is a second target, and soft rules judge every rule whether on or not.
    if (e.task().rule_switch_size() > 0 && needs_pose) {
      throw InputError(file, at + "pose",
                       "set beside task.rule_switch (one way of helping the search per run; the "
                       "credits without a pose are allowed)",
                       sh.pose());
    }
    if (e.task().rule_switch_size() > 0 && sh.soft_rules_weight() > 0) {
      throw InputError(
          file, at + "soft_rules_weight",
          "set beside task.rule_switch (soft rules judge every rule, switched on or not)",
          str(sh.soft_rules_weight()));
    }
    if (needs_pose && fitness_shaping(e, robot)->joints.empty()) {
      throw InputError(file, at + "pose",
                       "no joint of the pose has a JOINT_ANGLE sensor on robot " + robot.name,
                       sh.pose());
    }
  }
  if (e.task().random_starts() > 0) {
    try {
      generation_starts(e, robot, 0);  // the first generation's starts exist
    } catch (const InputError&) {
      throw InputError(file, "task.start_clearance_m",
                       "no free start found in the world of robot " + robot.name,
                       str(e.task().start_clearance_m()));
    }
  }
}

schema::Experiment load_experiment(const std::filesystem::path& file,
                                   const std::filesystem::path& robots_root) {
  schema::Experiment e;
  parse_text_proto(file, e);
  if (e.robot().empty()) throw InputError(file.string(), "robot", "must be set", "");
  RobotDescription robot;
  try {
    robot = load_robot(robots_root, e.robot());
  } catch (const InputError& error) {
    throw InputError(file.string() + ": robot: " + error.what());
  }
  validate_experiment(e, robot, file.string());
  return e;
}

std::string optimizer_name(const schema::Experiment& e) {
  switch (e.optimizer().algorithm_case()) {
    case schema::OptimizerConfig::kCosyne:
      return "cosyne";
    case schema::OptimizerConfig::kCmaes:
      return "cmaes";
    default:
      return "esp";
  }
}

std::string optimizer_label(const std::string& name) {
  return name == "cosyne" ? "CoSyNE" : name == "cmaes" ? "CMA-ES" : "ESP";
}

const schema::EspConfig& esp_config(const schema::Experiment& e) {
  return e.optimizer().has_esp() ? e.optimizer().esp() : e.esp();
}

int hidden_units(const schema::Experiment& e) {
  switch (e.optimizer().algorithm_case()) {
    case schema::OptimizerConfig::kCosyne:
      return e.optimizer().cosyne().hidden_units();
    case schema::OptimizerConfig::kCmaes:
      return e.optimizer().cmaes().hidden_units();
    default:
      return esp_config(e).hidden_units();
  }
}

std::unique_ptr<optimizer::Optimizer> make_optimizer(const schema::Experiment& e,
                                                     const NetworkShape& shape,
                                                     const RobotDescription* robot) {
  // the head: every input, then the bias; only the inputs are connections
  const esp::NeuronLayout layout{shape.inputs + 1, shape.kind == NetworkKind::kRecurrent, 1,
                                 shape.inputs};
  const optimizer::Genome genome{shape.inputs, shape.hidden, layout};
  const std::string name = optimizer_name(e);
  if (name == "cosyne") {
    const auto& c = e.optimizer().cosyne();
    optimizer::CosyneParams p;
    p.population_size = c.population_size();
    p.mutation_rate = c.mutation_rate();
    p.cauchy_scale = c.cauchy_scale();
    p.cauchy_bound = c.cauchy_bound();
    p.init_weight_range = c.init_weight_range();
    p.parent_fraction = c.parent_fraction();
    p.fitness_permutation = c.permutation() == schema::CosyneConfig::FITNESS;
    p.mutate_population = c.mutate_population();
    return std::make_unique<optimizer::Cosyne>(p, genome, e.seed());
  }
  if (name == "cmaes") {
    const auto& c = e.optimizer().cmaes();
    optimizer::CmaesParams p;
    p.covariance = c.covariance() == schema::CmaesConfig::FULL
                       ? optimizer::CmaesParams::Covariance::kFull
                   : c.covariance() == schema::CmaesConfig::SEPARABLE
                       ? optimizer::CmaesParams::Covariance::kSeparable
                       : optimizer::CmaesParams::Covariance::kAuto;
    p.population = c.has_population() ? c.population() : 0;
    p.initial_sigma = c.initial_sigma();
    p.init_mean_range = c.init_mean_range();
    if (c.has_initial_champion()) {
      if (robot == nullptr)
        throw std::invalid_argument(
            "a warm start (optimizer.cmaes.initial_champion) needs the robot");
      p.initial_mean = initial_champion_weights(e, *robot, "experiment");
    }
    p.restarts = c.restarts();
    p.population_growth = c.population_growth();
    p.max_restarts = c.max_restarts();
    p.stagnation = !c.has_restart_stagnation()   ? 0
                   : c.restart_stagnation() == 0 ? -1
                                                 : c.restart_stagnation();
    if (c.per_network()) return std::make_unique<optimizer::CmaesPerNetwork>(p, genome, e.seed());
    return std::make_unique<optimizer::Cmaes>(p, genome, e.seed());
  }
  return std::make_unique<optimizer::EspOptimizer>(esp_params(e), shape.inputs, layout, e.seed());
}

esp::EspParams esp_params(const schema::Experiment& e) {
  const schema::EspConfig& c = esp_config(e);
  esp::EspParams p;
  p.hidden_units = c.hidden_units();
  p.subpopulation_size = c.subpopulation_size();
  p.mutation_rate = c.mutation_rate();
  p.stagnation = c.stagnation();
  p.trials_per_neuron = c.trials_per_neuron();
  p.init_weight_range = c.init_weight_range();
  p.cauchy_scale = c.cauchy_scale();
  p.cauchy_bound = c.cauchy_bound();
  p.burst_scale = c.has_burst_scale() ? c.burst_scale() : 0;
  p.burst_fraction = c.burst_fraction();
  p.adapt_size = c.adapt_size();
  p.lesion_threshold = c.lesion_threshold();
  p.max_hidden = c.max_hidden_units();
  p.best_credit = c.best_credit();
  p.queue_stagnation = c.queue_stagnation();
  p.phases = c.phases();
  p.init_connections = c.init_connections();
  p.prune_rate = c.prune_rate();
  return p;
}

NetworkShape network_shape(const schema::Experiment& e, const RobotDescription& robot) {
  NetworkShape s;
  s.kind = e.network().kind() == schema::NetworkConfig::RECURRENT ? NetworkKind::kRecurrent
                                                                  : NetworkKind::kFeedForward;
  s.inputs = static_cast<int>(robot.devices.size());
  s.hidden = hidden_units(e);
  return s;
}

uint32_t rules_on(const schema::Experiment& e, int fired) {
  const int count = tasks::task_rule_count(e.task().name());
  uint32_t rules = count == 0 ? 0 : (1u << count) - 1;
  for (int i = fired; i < e.task().rule_switch_size(); ++i)
    rules &= ~(1u << (e.task().rule_switch(i).rule() - 1));
  return rules;
}

bool rule_switch_due(const schema::Experiment& e, int fired, int generations_since, bool has_best,
                     double best_ever, std::string& why) {
  if (fired >= e.task().rule_switch_size()) return false;
  const auto& sw = e.task().rule_switch(fired);
  std::ostringstream s;
  if (sw.has_after_generations() && generations_since >= sw.after_generations()) {
    s << generations_since << " generations since "
      << (fired == 0 ? "the start" : "the previous switch");
  } else if (sw.has_at_fitness() && has_best && best_ever >= sw.at_fitness()) {
    s << "best fitness " << best_ever << " reached " << sw.at_fitness();
  } else {
    return false;
  }
  why = s.str();
  return true;
}

std::string rules_text(uint32_t rules) {
  std::string text;
  for (int r = 1; r <= 32; ++r) {
    if (!((rules >> (r - 1)) & 1u)) continue;
    if (!text.empty()) text += ',';
    text += std::to_string(r);
  }
  return text.empty() ? "none" : text;
}

uint32_t episode_ticks(const schema::Experiment& e) {
  return static_cast<uint32_t>(std::llround(e.task().episode_s() / e.control_period_s()));
}

void require_episode_ticks(const schema::Experiment& e, const std::string& file,
                           const std::string& field) {
  const double ticks = std::round(e.task().episode_s() / e.control_period_s());
  if (!(ticks >= 1)) {
    throw InputError(file, field, "shorter than one control period", str(e.task().episode_s()));
  }
  if (ticks > kMaxEpisodeTicks) {
    throw InputError(file, field,
                     "longer than " + std::to_string(kMaxEpisodeTicks) + " control periods",
                     str(e.task().episode_s()));
  }
}

PhysicsSettings physics_settings(const schema::Experiment& e) {
  PhysicsSettings p;
  p.solver_iterations = e.physics().solver_iterations();
  p.solver_residual_threshold = e.physics().solver_residual_threshold();
  p.contact_erp = e.physics().contact_erp();
  p.collision_margin_m = e.physics().collision_margin_m();
  return p;
}

namespace {

// An episode of the experiment from the robot's default pose.
EpisodeStart base_start(const schema::Experiment& e, const RobotDescription& robot) {
  EpisodeStart base;
  base.seed = e.seed();
  base.task = e.task().name();
  base.ticks = episode_ticks(e);
  base.control_period_s = e.control_period_s();
  base.substeps = e.substeps();
  base.physics = physics_settings(e);
  base.pose = robot.default_pose_name();
  base.rules = rules_on(e, 0);
  base.contact_debounce_ticks = static_cast<uint32_t>(e.task().contact_debounce_ticks());
  base.run_to_end = e.task().shaping().soft_rules_weight() > 0;
  return base;
}

}  // namespace

std::vector<EpisodeStart> episode_starts(const schema::Experiment& e,
                                         const RobotDescription& robot) {
  const EpisodeStart base = base_start(e, robot);
  std::vector<EpisodeStart> starts;
  for (const auto& s : e.task().start()) {
    EpisodeStart one = base;
    one.pose = s.pose();
    one.place = s.has_x_m() || s.has_y_m() || s.has_yaw_rad();
    if (one.place) {
      const auto& pose = robot.pose(s.pose());
      one.x_m = s.has_x_m() ? s.x_m() : pose.x_m();
      one.y_m = s.has_y_m() ? s.y_m() : pose.y_m();
      one.yaw_rad = s.has_yaw_rad() ? s.yaw_rad() : pose.yaw_rad();
    }
    starts.push_back(one);
  }
  if (starts.empty() && e.task().random_starts() == 0) starts.push_back(base);
  return starts;
}

int schedule_stages(const schema::Experiment& e) {
  return e.task().has_start_schedule() ? e.task().start_schedule().stages() : 1;
}

std::vector<EpisodeStart> stage_starts(const schema::Experiment& e, const RobotDescription& robot,
                                       int generation, int stage) {
  std::vector<EpisodeStart> starts = generation_starts(e, robot, generation);
  const int stages = schedule_stages(e);
  if (stage >= stages) return starts;
  // the one start (validated), from the easy pose blended toward it
  EpisodeStart& s = starts.at(0);
  s.blend_pose = s.pose;
  s.pose = e.task().start_schedule().from_pose();
  s.blend = static_cast<double>(stage) / stages;
  if (!s.place) {  // where the task's start stands, not where the easy pose does
    const auto& target = robot.pose(s.blend_pose);
    s.place = true;
    s.x_m = target.x_m();
    s.y_m = target.y_m();
    s.yaw_rad = target.yaw_rad();
  }
  return starts;
}

EpisodeStart default_episode(const schema::Experiment& e, const RobotDescription& robot) {
  const auto starts = episode_starts(e, robot);
  return starts.empty() ? base_start(e, robot) : starts.front();
}

namespace {

// Distance from (x, y) to a box's footprint (0 inside).
double distance_to_box(const schema::Box& b, double x, double y) {
  const double c = std::cos(b.yaw_rad()), s = std::sin(b.yaw_rad());
  const double dx = x - b.centre_m().x(), dy = y - b.centre_m().y();
  const double u = std::fabs(c * dx + s * dy) - b.size_m().x() / 2;
  const double v = std::fabs(-s * dx + c * dy) - b.size_m().y() / 2;
  return std::hypot(std::fmax(u, 0.0), std::fmax(v, 0.0));
}

}  // namespace

std::vector<EpisodeStart> generation_starts(const schema::Experiment& e,
                                            const RobotDescription& robot, int generation) {
  std::vector<EpisodeStart> starts = episode_starts(e, robot);
  const int count = e.task().random_starts();
  if (count == 0) return starts;
  // the region: the boxes' bounding box
  const auto& boxes = robot.spec.world().box();
  double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
  for (const auto& b : boxes) {
    const double c = std::fabs(std::cos(b.yaw_rad())), s = std::fabs(std::sin(b.yaw_rad()));
    const double hx = (c * b.size_m().x() + s * b.size_m().y()) / 2;
    const double hy = (s * b.size_m().x() + c * b.size_m().y()) / 2;
    lo_x = std::fmin(lo_x, b.centre_m().x() - hx);
    hi_x = std::fmax(hi_x, b.centre_m().x() + hx);
    lo_y = std::fmin(lo_y, b.centre_m().y() - hy);
    hi_y = std::fmax(hi_y, b.centre_m().y() + hy);
  }
  // a stream of its own per generation, apart from ESP's
  esp::Rng rng(e.seed() * 0x9e3779b97f4a7c15ull + static_cast<uint64_t>(generation) + 1);
  const double clearance = e.task().start_clearance_m();
  const EpisodeStart base = base_start(e, robot);
  for (int k = 0; k < count; ++k) {
    bool found = false;
    for (int attempt = 0; attempt < 100000 && !found; ++attempt) {
      const double x = rng.uniform(lo_x, hi_x), y = rng.uniform(lo_y, hi_y);
      const double yaw = rng.uniform(-3.14159265358979323846, 3.14159265358979323846);
      bool clear = true;
      // never inside a box, even with no clearance asked for
      for (const auto& b : boxes) {
        const double d = distance_to_box(b, x, y);
        clear = clear && d > 0 && d >= clearance;
      }
      if (!clear) continue;
      EpisodeStart s = base;
      s.place = true;
      s.x_m = x;
      s.y_m = y;
      s.yaw_rad = yaw;
      starts.push_back(s);
      found = true;
    }
    if (!found) {
      throw InputError("experiment", "task.start_clearance_m",
                       "no free start found in the world of robot " + robot.name, str(clearance));
    }
  }
  return starts;
}

double FitnessShaping::joint_term(const EpisodeResult& r, const Joint& j) const {
  const double angle = r.measurement(j.measurement, NAN);
  if (std::isnan(angle)) return NAN;
  const double off = angle - j.pose_rad;
  const bool past = j.overshoot_scale_rad > 0 && off != 0 &&
                    (j.start_side == 0 || (off > 0) != (j.start_side > 0));
  return std::fmax(lowest_term, 1.0 - std::fabs(off) / (past ? j.overshoot_scale_rad : j.scale_rad));
}

double FitnessShaping::gait(const EpisodeResult& r) const {
  if (!(gait_weight > 0) || gait_measurements.empty()) return 0.0;
  double least = gait_cap;
  for (const std::string& m : gait_measurements) least = std::fmin(least, r.measurement(m, 0));
  return gait_weight * std::fmax(0.0, least) / gait_cap;
}

double FitnessShaping::closeness(const EpisodeResult& r) const {
  double sum = 0;
  for (const Joint& j : joints) {
    const double term = joint_term(r, j);
    if (!std::isnan(term)) sum += term;
  }
  return joints.empty() ? 0.0 : sum / static_cast<double>(joints.size());
}

void FitnessShaping::add_ihu_credit(const EpisodeResult& r, std::span<double> credit) const {
  for (std::size_t i = 0; i < ihu_credit.size() && i < credit.size(); ++i) {
    const IhuCredit& c = ihu_credit[i];
    double part = 0;
    if (!c.lift_measurement.empty()) {
      part = std::fmin(r.measurement(c.lift_measurement, 0), c.lift_cap) / c.lift_cap;
      if (soft_rules_weight > 0) {
        for (const std::string& m : c.fault_measurements) part -= r.measurement(m, 0);
      } else {
        const double culprit = r.measurement("broken_device", -1);
        for (const int d : c.blame_devices) {
          if (culprit == d) part -= 1;
        }
      }
    } else if (c.joint >= 0) {
      const double term = joint_term(r, joints[static_cast<std::size_t>(c.joint)]);
      part = std::isnan(term) ? 0.0 : term;
    } else if (!c.relay_measurement.empty()) {
      part = 1.0 - r.measurement(c.relay_measurement, 1);
    }
    if (!c.swing_measurement.empty()) {
      part += std::fmin(r.measurement(c.swing_measurement, 0), c.swing_cap) / c.swing_cap;
    }
    credit[i] += ihu_credit_weight * part;
  }
}

namespace {

// The device index of the JOINT_ANGLE sensor on `joint` (the last one listed), -1 for none or
// an empty joint name.
int angle_sensor_of(const RobotDescription& robot, const std::string& joint) {
  int found = -1;
  for (std::size_t k = 0; k < robot.devices.size() && !joint.empty(); ++k) {
    const schema::Device& dev = robot.spec.device(static_cast<int>(k));
    if (dev.type() == schema::Device::JOINT_ANGLE && dev.joint() == joint) found = static_cast<int>(k);
  }
  return found;
}

}  // namespace

std::optional<FitnessShaping> fitness_shaping(const schema::Experiment& e,
                                              const RobotDescription& robot) {
  if (!e.task().has_shaping()) return std::nullopt;
  const schema::FitnessShaping& c = e.task().shaping();
  const bool from_start = c.scale() == schema::FitnessShaping::START_DISTANCE;
  FitnessShaping s;
  s.fitness_weight = c.fitness_weight();
  s.survival_weight = c.survival_weight();
  s.soft_rules_weight = c.soft_rules_weight();
  s.episode_s = e.task().episode_s();
  s.weight = c.weight();
  s.relay_weight = c.relay_weight();
  s.lowest_term = from_start ? -1.0 : 0.0;
  std::vector<std::string> joint_names;  // of s.joints
  const schema::Pose& start = robot.pose(default_episode(e, robot).pose);
  const google::protobuf::RepeatedPtrField<schema::JointValue> no_joints;
  for (const auto& j : c.has_pose() ? robot.pose(c.pose()).joint() : no_joints) {
    for (std::size_t i = 0; i < robot.devices.size(); ++i) {
      const DeviceInfo& d = robot.devices[i];
      if (d.type != schema::Device::JOINT_ANGLE ||
          robot.spec.device(static_cast<int>(i)).joint() != j.joint())
        continue;
      FitnessShaping::Joint joint{"final_" + d.name + "_rad", j.position_rad(), d.max - d.min};
      if (from_start) {
        joint.scale_rad = c.min_scale_rad();
        for (const auto& k : start.joint()) {
          if (k.joint() != j.joint()) continue;
          const double from = k.position_rad() - j.position_rad();
          joint.scale_rad = std::fmax(joint.scale_rad, std::fabs(from));
          if (std::fabs(from) > c.min_scale_rad()) joint.start_side = from > 0 ? 1 : -1;
        }
        joint.overshoot_scale_rad = c.overshoot_scale_rad();
      }
      s.joints.push_back(joint);
      joint_names.push_back(j.joint());
    }
  }
  const std::string counted = c.lift_credit_counts() == schema::FitnessShaping::STEPS ? "steps_" : "lifts_";
  if (c.gait_weight() > 0) {
    s.gait_weight = c.gait_weight();
    s.gait_cap = c.lift_credit_cap();
    for (const DeviceInfo& d : robot.devices) {
      if (d.role == schema::Device::FRONT_FOOT || d.role == schema::Device::HIND_FOOT)
        s.gait_measurements.push_back(counted + d.name);
    }
  }
  s.ihu_credit_weight = c.ihu_credit_weight();
  if (s.ihu_credit_weight > 0) {
    for (std::size_t i = 0; i < robot.devices.size(); ++i) {
      const DeviceInfo& d = robot.devices[i];
      FitnessShaping::IhuCredit credit;
      if (d.kind == DeviceKind::kSensor) {
        credit.relay_measurement = "relay_error_" + d.name;
      } else {
        const std::string& joint = robot.spec.device(static_cast<int>(i)).joint();
        const int paw = c.lift_credit_cap() > 0 && !joint.empty() ? contact_below_joint(robot, joint) : -1;
        if (paw >= 0) {
          credit.lift_measurement = counted + robot.devices[static_cast<std::size_t>(paw)].name;
          credit.lift_cap = c.lift_credit_cap();
          credit.blame_devices.push_back(paw);
          if (const int sensor = angle_sensor_of(robot, joint); sensor >= 0) credit.blame_devices.push_back(sensor);
          for (const int blamed : credit.blame_devices) {
            credit.fault_measurements.push_back(
                "fault_share_" + robot.devices[static_cast<std::size_t>(blamed)].name);
          }
        }
        for (std::size_t k = 0; k < joint_names.size() && paw < 0; ++k) {
          if (!joint.empty() && joint_names[k] == joint) credit.joint = static_cast<int>(k);
        }
        if (const int sensor = angle_sensor_of(robot, joint); c.swing_credit_cap() > 0 && sensor >= 0) {
          credit.swing_measurement = "swings_" + robot.devices[static_cast<std::size_t>(sensor)].name;
          credit.swing_cap = c.swing_credit_cap();
        }
      }
      s.ihu_credit.push_back(credit);
    }
  }
  return s;
}

}  // namespace ihu::evolver
