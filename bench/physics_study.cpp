// The convergence study of the Aibo's physics settings (issue 20, docs/performance.md "Physics
// settings"): for each setting, the cost of a control period and what the robot does under it,
// against the settings every experiment ran on before (16 substeps of 2 ms, 10 solver
// iterations, contact ERP 0.2, 0.5 mm margins).
//   physics_study [--variants NAME,...] [--list]
//       per variant: microseconds per 32 ms control period (the stand and the stand-up scripts
//       below, timed), the stand's trunk height after 20 s holding Sony's stand, the scripted
//       stand-up's final height and paws, the two scripted crawls of docs/walk.md on the
//       compliant-paw variant (distance, ticks until a rule broke), and the shipped Aibo
//       champions' fitness in-process; a markdown table on stdout, each row marked against
//       the tolerances of issue 20 (stand height within 1 mm; scripted outcomes unchanged:
//       same paws, heights within 3 mm, crawl distance within 10 % and the same rule-keeping)
//   physics_study --throughput [--variants old,new] [--episodes 40] [--rounds 3]
//       episodes per second on one core of the stand, stand-up and walk experiments
//       (experiments/aibo_stand.pbtxt, aibo_stand_up.pbtxt, aibo_walk.pbtxt), each under every
//       named variant's physics, in rounds that alternate the variants (this VM's speed
//       drifts); the teams are the first generation's trials of each experiment's optimiser,
//       evaluated through the in-process society and farm as the evolver does
//   physics_study --crawl-scan [--variants old,dt1,...]
//       the scripted crawls as an ensemble (crawl_scan below says why): crawl_bench --scan's
//       1,728 joint-ramp crawls on the rigid and compliant paws, per variant
//   physics_study --landscape [--variants old,dt4,...] [--episodes 40]
//       the fitness landscape the optimiser sees: the teams of --throughput, each evaluated
//       under every variant; mean and best fitness, Spearman's rank correlation with the first
//       variant, and the teams whose fitness stays within 1 % of it
//   physics_study --build-cost
//       microseconds to build an Aibo world, against an episode's stepping: whether reusing a
//       world between episodes could pay
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench/scripted_motion.hpp"
#include "evolver_node/champion.hpp"
#include "evolver_node/composer.hpp"
#include "evolver_node/experiment.hpp"
#include "evolver_node/farm.hpp"
#include "physics_node/robot_model.hpp"
#include "physics_node/world.hpp"
#include "society/inprocess_bus.hpp"
#include "society/command_line.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using ihu::PhysicsSettings;
using ihu::physics::WorldSettings;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Variant {
  std::string name;
  std::string what;
  int substeps = 16;
  PhysicsSettings engine;
};

Variant variant(std::string name, std::string what, int substeps, int iterations, double residual = 0,
                double erp = 0.2, double margin_m = 0.0005) {
  Variant v{std::move(name), std::move(what), substeps, {}};
  v.engine.solver_iterations = iterations;
  v.engine.solver_residual_threshold = residual;
  v.engine.contact_erp = erp;
  v.engine.collision_margin_m = margin_m;
  return v;
}

// Every setting of the study: the step length, the solver's iterations and early stop, the
// contact ERP, the collision margins, and the combinations of the ones that pass.
std::vector<Variant> all_variants() {
  return {
      variant("old", "2 ms, 10 iterations (the settings before issue 20)", 16, 10),
      variant("dt1", "1 ms steps", 32, 10),
      variant("dt4", "4 ms steps", 8, 10),
      variant("dt8", "8 ms steps", 4, 10),
      variant("dt16", "16 ms steps", 2, 10),
      variant("it20", "20 iterations", 16, 20),
      variant("it5", "5 iterations", 16, 5),
      variant("it3", "3 iterations", 16, 3),
      variant("res1e-8", "iterations stop at residual 1e-8", 16, 10, 1e-8),
      variant("res1e-6", "iterations stop at residual 1e-6", 16, 10, 1e-6),
      variant("erp0.1", "contact ERP 0.1", 16, 10, 0, 0.1),
      variant("erp0.4", "contact ERP 0.4", 16, 10, 0, 0.4),
      variant("margin0", "no margins", 16, 10, 0, 0.2, 0),
      variant("margin1mm", "1 mm margins", 16, 10, 0, 0.2, 0.001),
      variant("margin4mm", "4 mm margins", 16, 10, 0, 0.2, 0.004),
      variant("dt4_it5", "4 ms steps, 5 iterations", 8, 5),
      variant("dt4_it3", "4 ms steps, 3 iterations", 8, 3),
      variant("dt4_res1e-6", "4 ms steps, iterations stop at residual 1e-6", 8, 10, 1e-6),
      variant("dt8_it5", "8 ms steps, 5 iterations", 4, 5),
      variant("dt4.6", "4.57 ms steps (7 per tick)", 7, 10),
      variant("dt5.3", "5.33 ms steps (6 per tick)", 6, 10),
      variant("dt4_it8", "4 ms steps, 8 iterations", 8, 8),
      variant("dt4_it7", "4 ms steps, 7 iterations", 8, 7),
      variant("dt8_it3", "8 ms steps, 3 iterations", 4, 3),
  };
}

const Variant& find_variant(const std::vector<Variant>& all, const std::string& name) {
  for (const Variant& v : all) {
    if (v.name == name) return v;
  }
  throw std::invalid_argument("--variants: unknown variant '" + name + "' (see --list)");
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

WorldSettings settings_of(const Variant& v) { return WorldSettings{0.032, v.substeps, v.engine}; }

struct Champion {
  std::string file;
  ihu::evolver::LoadedChampion loaded;
};

struct Outcome {
  double us_per_period = 0;   // the stand and stand-up scripts, timed together
  double stand_z_m = 0;       // after 20 s holding Sony's stand
  double stand_up_z_m = 0;    // the scripted stand-up's end
  std::array<int, 4> stand_up_paws{};
  ihu::scripted::CrawlOutcome crawl_raw, crawl_debounced;
  std::vector<double> champion_fitness;
};

std::vector<double> champion_fitness(const std::vector<Champion>& champions, const Variant& v) {
  std::vector<double> out;
  for (const Champion& c : champions) {
    ihu::schema::Experiment experiment = c.loaded.champion.experiment();
    ihu::EpisodeStart episode = ihu::evolver::default_episode(experiment, c.loaded.robot);
    episode.substeps = v.substeps;  // every Aibo champion runs 32 ms ticks
    episode.physics = v.engine;
    if (c.loaded.champion.has_rules()) episode.rules = c.loaded.champion.rules();
    ihu::InProcessBus bus;
    ihu::evolver::InProcessSociety society(bus, c.loaded.robot,
                                           ihu::parse_wiring(experiment.wiring(), "wiring"), 0);
    ihu::evolver::Farm farm(bus, ihu::evolver::FarmOptions{c.loaded.robot.name});
    farm.wait_for_societies(1);
    const auto results = farm.run({ihu::evolver::champion_request(c.loaded, episode)});
    out.push_back(results.at(0).fitness);
  }
  return out;
}

Outcome measure(const Variant& v, const ihu::RobotDescription& rigid, const std::shared_ptr<const ihu::physics::RobotModel>& rigid_model,
                const ihu::RobotDescription& soft, const std::shared_ptr<const ihu::physics::RobotModel>& soft_model,
                const std::vector<Champion>& champions) {
  const WorldSettings settings = settings_of(v);
  Outcome o;
  const auto t0 = Clock::now();
  {
    ihu::physics::World world = ihu::scripted::stand_world(rigid, rigid_model, settings);
    const std::vector<int> hold(rigid.devices.size(), 0);
    while (world.time_s() < 20.0 - 1e-9) {
      world.command(hold);
      world.step();
    }
    o.stand_z_m = world.base().z_m;
  }
  const ihu::scripted::StandUpOutcome up = ihu::scripted::scripted_stand_up(rigid, rigid_model, settings);
  o.us_per_period = seconds_since(t0) * 1e6 / (625 + 313);
  o.stand_up_z_m = up.base.z_m;
  o.stand_up_paws = up.paws;
  o.crawl_raw = ihu::scripted::run_crawl(soft, soft_model, ihu::scripted::raw_switch_crawl(), 20, settings);
  o.crawl_debounced = ihu::scripted::run_crawl(soft, soft_model, ihu::scripted::debounced_crawl(), 20, settings);
  o.champion_fitness = champion_fitness(champions, v);
  return o;
}

std::string paws_text(const std::array<int, 4>& p) {
  return std::to_string(p[0]) + std::to_string(p[1]) + std::to_string(p[2]) + std::to_string(p[3]);
}

std::string crawl_text(const ihu::scripted::CrawlOutcome& c) {
  char text[96];
  std::snprintf(text, sizeof text, "%.1f mm, %s", 1e3 * c.forward_m,
                c.broken ? ("rule " + std::to_string(c.broken->rule) + " at " + std::to_string(c.broken->tick)).c_str()
                         : "kept");
  return text;
}

// issue 20's tolerances against the old settings
std::string verdict(const Outcome& o, const Outcome& old) {
  std::vector<std::string> missed;
  if (std::abs(o.stand_z_m - old.stand_z_m) > 0.001) missed.push_back("stand");
  if (o.stand_up_paws != old.stand_up_paws || std::abs(o.stand_up_z_m - old.stand_up_z_m) > 0.003) {
    missed.push_back("stand-up");
  }
  const auto crawl_ok = [](const ihu::scripted::CrawlOutcome& c, const ihu::scripted::CrawlOutcome& ref) {
    return c.broken.has_value() == ref.broken.has_value() &&
           std::abs(c.forward_m - ref.forward_m) <= 0.1 * std::abs(ref.forward_m);
  };
  if (!crawl_ok(o.crawl_raw, old.crawl_raw)) missed.push_back("raw crawl");
  if (!crawl_ok(o.crawl_debounced, old.crawl_debounced)) missed.push_back("debounced crawl");
  if (missed.empty()) return "**passes**";
  std::string text = "misses:";
  for (const auto& m : missed) text += " " + m;
  return text;
}

int study(const std::vector<Variant>& variants) {
  const auto root = ihu::default_robots_root();
  const ihu::RobotDescription rigid = ihu::load_robot(root, "aibo_ers7");
  const ihu::RobotDescription soft = ihu::load_robot(root, "aibo_ers7_soft_paws");
  const auto rigid_model = ihu::physics::build_robot_model(rigid);
  const auto soft_model = ihu::physics::build_robot_model(soft);
  std::vector<Champion> champions;
  for (const char* file : {"aibo_ers7/champions/stand_seed1.pbtxt", "aibo_ers7/champions/stand_up_seed3.pbtxt",
                           "aibo_ers7/champions/walk_seed1.pbtxt",
                           "aibo_ers7_soft_paws/champions/walk_small_burst_seed1.pbtxt"}) {
    champions.push_back({std::filesystem::path(file).filename().stem().string(),
                         ihu::evolver::load_champion(root / file, root)});
  }
  std::printf("| setting | substeps | iterations | residual | ERP | margin mm | us per period | speed-up | stand z after 20 s (mm) | "
              "scripted stand-up: z (mm), paws | raw-switch crawl | debounced crawl |");
  for (const Champion& c : champions) std::printf(" %s fitness |", c.file.c_str());
  std::printf(" verdict |\n|---|---|---|---|---|---|---|---|---|---|---|---|");
  for (std::size_t i = 0; i < champions.size(); ++i) std::printf("---|");
  std::printf("---|\n");
  std::fflush(stdout);
  std::optional<Outcome> old;
  for (const Variant& v : variants) {
    const Outcome o = measure(v, rigid, rigid_model, soft, soft_model, champions);
    if (!old) old = o;
    std::printf("| %s (%s) | %d | %d | %g | %g | %g | %.0f | %.2fx | %.2f | %.2f, %s | %s | %s |", v.name.c_str(), v.what.c_str(),
                v.substeps, v.engine.solver_iterations, v.engine.solver_residual_threshold, v.engine.contact_erp,
                1e3 * v.engine.collision_margin_m, o.us_per_period, old->us_per_period / o.us_per_period,
                1e3 * o.stand_z_m, 1e3 * o.stand_up_z_m, paws_text(o.stand_up_paws).c_str(),
                crawl_text(o.crawl_raw).c_str(), crawl_text(o.crawl_debounced).c_str());
    for (double f : o.champion_fitness) std::printf(" %.5f |", f);
    std::printf(" %s |\n", verdict(o, *old).c_str());
    std::fflush(stdout);
  }
  std::printf("\n(first row: the reference of the verdicts; paws lf rf lh rh; crawl: forward distance in 20 s "
              "and the first broken rule's number and tick, or kept)\n");
  return 0;
}

struct Workload {
  std::string name;
  ihu::schema::Experiment experiment;
  ihu::RobotDescription robot;
  std::vector<ihu::evolver::EvaluationRequest> requests;
};

// The named experiments (experiments/NAME.pbtxt), each with `episodes` teams: its optimiser's first
// generation's trials (seeded), from the experiment's start.
std::vector<Workload> make_workloads(int episodes, const std::vector<std::string>& names) {
  const auto root = ihu::default_robots_root();
  const std::filesystem::path experiments = root.parent_path() / "experiments";
  std::vector<Workload> workloads;
  for (const std::string& name : names) {
    Workload w;
    w.name = name;
    w.experiment = ihu::evolver::load_experiment(experiments / (name + ".pbtxt"), root);
    w.robot = ihu::load_robot(root, w.experiment.robot());
    const ihu::NetworkShape shape = ihu::evolver::network_shape(w.experiment, w.robot);
    const auto opt = ihu::evolver::make_optimizer(w.experiment, shape);
    const std::vector<ihu::EpisodeStart> starts = ihu::evolver::generation_starts(w.experiment, w.robot, 0);
    for (int t = 0; t < opt->trial_count() && static_cast<int>(w.requests.size()) < episodes; ++t) {
      ihu::evolver::EvaluationRequest r;
      r.kind = shape.kind;
      for (int net = 0; net < shape.inputs; ++net) {
        r.hidden.push_back(opt->trial_hidden(t, net));
        r.weights.push_back(opt->trial_weights(t, net));
      }
      r.episode = starts.at(0);
      r.episode.rules = ihu::evolver::rules_on(w.experiment, 0);
      w.requests.push_back(r);
    }
    workloads.push_back(std::move(w));
  }
  return workloads;
}

// Runs every request of `w` under `v`'s physics in one in-process society.
std::vector<ihu::EpisodeResult> run_workload(const Workload& w, const Variant& v) {
  ihu::InProcessBus bus;
  ihu::evolver::InProcessSociety society(bus, w.robot, ihu::parse_wiring(w.experiment.wiring(), "wiring"), 0);
  ihu::evolver::Farm farm(bus, ihu::evolver::FarmOptions{w.robot.name});
  farm.wait_for_societies(1);
  std::vector<ihu::evolver::EvaluationRequest> requests = w.requests;
  for (auto& r : requests) {
    r.episode.substeps = v.substeps;
    r.episode.physics = v.engine;
  }
  return farm.run(requests);
}

// Spearman's rank correlation of two equally long samples (ties get their mean rank).
double rank_correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const auto ranks = [](const std::vector<double>& x) {
    std::vector<std::size_t> order(x.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return x[i] < x[j]; });
    std::vector<double> r(x.size());
    for (std::size_t i = 0; i < order.size();) {
      std::size_t j = i;
      while (j + 1 < order.size() && x[order[j + 1]] == x[order[i]]) ++j;
      for (std::size_t k = i; k <= j; ++k) r[order[k]] = 0.5 * static_cast<double>(i + j);
      i = j + 1;
    }
    return r;
  };
  const std::vector<double> ra = ranks(a), rb = ranks(b);
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    ma += ra[i] / n;
    mb += rb[i] / n;
  }
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - ma) * (rb[i] - mb);
    saa += (ra[i] - ma) * (ra[i] - ma);
    sbb += (rb[i] - mb) * (rb[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 1.0;
}

// The fitness landscape the optimiser sees: the same teams' fitness under every variant,
// against the first: mean, rank correlation, and the share within 1 % (or 1e-4) of it.
int landscape(const std::vector<Variant>& variants, int episodes, const std::vector<std::string>& names) {
  const std::vector<Workload> workloads = make_workloads(episodes, names);
  std::printf("| experiment | setting | mean fitness | best | rank correlation with %s | teams within 1 %% of %s |\n"
              "|---|---|---|---|---|---|\n",
              variants.front().name.c_str(), variants.front().name.c_str());
  std::fflush(stdout);
  for (const Workload& w : workloads) {
    std::vector<double> reference;
    for (const Variant& v : variants) {
      std::vector<double> fitness;
      for (const auto& r : run_workload(w, v)) fitness.push_back(r.fitness);
      if (reference.empty()) reference = fitness;
      double mean = 0;
      int close = 0;
      for (std::size_t i = 0; i < fitness.size(); ++i) {
        mean += fitness[i] / static_cast<double>(fitness.size());
        close += std::abs(fitness[i] - reference[i]) <= std::max(0.01 * std::abs(reference[i]), 1e-4) ? 1 : 0;
      }
      std::printf("| %s | %s | %.5f | %.5f | %.3f | %d of %zu |\n", w.name.c_str(), v.name.c_str(), mean,
                  *std::max_element(fitness.begin(), fitness.end()), rank_correlation(reference, fitness), close,
                  fitness.size());
      std::fflush(stdout);
    }
  }
  return 0;
}

// Episodes per second on one core: the first generation's trials of each experiment under
// each variant, alternating in rounds.
int throughput(const std::vector<Variant>& variants, int episodes, int rounds, const std::vector<std::string>& names) {
  std::vector<Workload> workloads = make_workloads(episodes, names);
  // seconds per workload and variant, summed over the rounds
  std::map<std::pair<std::string, std::string>, std::vector<double>> rate;
  for (int round = 0; round < rounds; ++round) {
    for (const Workload& w : workloads) {
      for (std::size_t k = 0; k < variants.size(); ++k) {
        // alternate which variant goes first
        const Variant& v = variants[(k + static_cast<std::size_t>(round)) % variants.size()];
        const auto t0 = Clock::now();
        const auto results = run_workload(w, v);
        rate[{w.name, v.name}].push_back(static_cast<double>(results.size()) / seconds_since(t0));
      }
    }
  }
  const auto median = [](std::vector<double> x) {
    std::sort(x.begin(), x.end());
    return x.size() % 2 ? x[x.size() / 2] : 0.5 * (x[x.size() / 2 - 1] + x[x.size() / 2]);
  };
  std::printf("episodes per second on one core (median of %d rounds of %d episodes each; min-max)\n\n| experiment | ticks |",
              rounds, episodes);
  for (const Variant& v : variants) std::printf(" %s |", v.name.c_str());
  std::printf(" %s / %s |\n|---|---|", variants.back().name.c_str(), variants.front().name.c_str());
  for (std::size_t i = 0; i <= variants.size(); ++i) std::printf("---|");
  std::printf("\n");
  for (const Workload& w : workloads) {
    std::printf("| %s | %u |", w.name.c_str(), ihu::evolver::episode_ticks(w.experiment));
    for (const Variant& v : variants) {
      const auto& x = rate[{w.name, v.name}];
      std::printf(" %.2f (%.2f-%.2f) |", median(x), *std::min_element(x.begin(), x.end()),
                  *std::max_element(x.begin(), x.end()));
    }
    std::printf(" %.2fx |\n", median(rate[{w.name, variants.back().name}]) / median(rate[{w.name, variants.front().name}]));
  }
  return 0;
}

// The scripted crawls are chaotic: a change in the last digits of the physics moves the tick a
// paw switch opens by a tick, and a 20 s episode judged every tick amplifies that into another
// outcome (docs/walk.md). One crawl's outcome is then no measure of a setting; the scan's
// ensemble is. Per variant and ensemble (the joint-ramp scan of crawl_bench, 1,728 crawls):
// how many kept every rule, when the others broke one, how far they went, and how many
// crawls' outcomes equal the first variant's to the tick.
int crawl_scan(const std::vector<Variant>& variants) {
  const auto root = ihu::default_robots_root();
  struct Ensemble {
    std::string name;
    ihu::RobotDescription robot;
    std::shared_ptr<const ihu::physics::RobotModel> model;
    int debounce = 1;
  };
  std::vector<Ensemble> ensembles;
  for (const auto& [robot, debounce] : {std::pair{"aibo_ers7", 1}, std::pair{"aibo_ers7_soft_paws", 1},
                                        std::pair{"aibo_ers7_soft_paws", 2}}) {
    Ensemble e;
    e.robot = ihu::load_robot(root, robot);
    e.model = ihu::physics::build_robot_model(e.robot);
    e.debounce = debounce;
    e.name = std::string(robot) + (debounce > 1 ? ", paw switches debounced over 2 ticks" : ", raw paw switches");
    ensembles.push_back(std::move(e));
  }
  std::printf("| crawls | setting | us per period | kept every rule | broke rule 3 / 4 | median s to the break | "
              "mean forward mm/s | same outcome as %s |\n|---|---|---|---|---|---|---|---|\n",
              variants.front().name.c_str());
  std::fflush(stdout);
  for (const Ensemble& e : ensembles) {
    ihu::scripted::Crawl base;
    base.paw_debounce_ticks = e.debounce;
    const std::vector<ihu::scripted::Crawl> grid = ihu::scripted::joint_ramp_scan(base);
    std::vector<ihu::scripted::CrawlOutcome> reference;
    for (const Variant& v : variants) {
      const WorldSettings settings = settings_of(v);
      std::vector<ihu::scripted::CrawlOutcome> outcomes;
      const auto t0 = Clock::now();
      double ticks = 0;
      for (const auto& c : grid) {
        outcomes.push_back(ihu::scripted::run_crawl(e.robot, e.model, c, 20, settings));
        ticks += std::round(outcomes.back().seconds / 0.032);
      }
      const double us = seconds_since(t0) * 1e6 / ticks;
      if (reference.empty()) reference = outcomes;
      int kept = 0, rule3 = 0, rule4 = 0, same = 0;
      std::vector<double> broke_s;
      double speed = 0;
      for (std::size_t i = 0; i < outcomes.size(); ++i) {
        const auto& o = outcomes[i];
        const auto& r = reference[i];
        if (!o.broken) {
          ++kept;
        } else {
          broke_s.push_back(o.seconds);
          rule3 += o.broken->rule == 3;
          rule4 += o.broken->rule == 4;
        }
        speed += o.forward_m / o.seconds;
        const bool same_break = o.broken.has_value() == r.broken.has_value() &&
                                (!o.broken || (o.broken->rule == r.broken->rule && o.broken->tick == r.broken->tick));
        same += same_break ? 1 : 0;
      }
      std::sort(broke_s.begin(), broke_s.end());
      std::printf("| %s | %s | %.0f | %d | %d / %d | %.2f | %.2f | %d of %zu |\n", e.name.c_str(), v.name.c_str(), us,
                  kept, rule3, rule4, broke_s.empty() ? 0.0 : broke_s[broke_s.size() / 2],
                  1e3 * speed / static_cast<double>(outcomes.size()), same, outcomes.size());
      std::fflush(stdout);
    }
  }
  return 0;
}

int build_cost(const std::vector<Variant>& variants) {
  const auto root = ihu::default_robots_root();
  const ihu::RobotDescription robot = ihu::load_robot(root, "aibo_ers7");
  const auto model = ihu::physics::build_robot_model(robot);
  ihu::physics::Placement placement;
  placement.pose = &robot.pose("lying");
  for (const Variant& v : variants) {
    const int builds = 500;
    auto t0 = Clock::now();
    for (int i = 0; i < builds; ++i) {
      ihu::physics::World world(model, placement, settings_of(v));
    }
    const double build_us = seconds_since(t0) * 1e6 / builds;
    t0 = Clock::now();
    const int episodes = 5;
    const std::vector<int> hold(robot.devices.size(), 0);
    for (int e = 0; e < episodes; ++e) {
      ihu::physics::World world(model, placement, settings_of(v));
      for (int t = 0; t < 156; ++t) {
        world.command(hold);
        world.step();
      }
    }
    const double episode_us = seconds_since(t0) * 1e6 / episodes;
    std::printf("%s: building a world %.0f us; a 156-tick stand-up episode (lying, holding) %.0f us: the build is %.2f %%\n",
                v.name.c_str(), build_us, episode_us, 100 * build_us / episode_us);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"Convergence study of the Aibo's physics settings (docs/performance.md)"};
  ihu::add_version_flag(cli);
  std::string names;
  bool list = false, run_throughput = false, run_build_cost = false, run_crawl_scan = false, run_landscape = false;
  int episodes = 40, rounds = 3;
  std::string experiment_names = "aibo_stand,aibo_stand_up,aibo_walk";
  cli.add_option("--variants", names, "comma-separated variant names (default: all; --throughput: old,new)");
  cli.add_flag("--list", list, "list the variants");
  cli.add_flag("--throughput", run_throughput, "episodes per second per core of the stand, stand-up and walk");
  cli.add_option("--episodes", episodes, "--throughput, --landscape: episodes per experiment (and variant and round)")->check(CLI::Range(1, 400));
  cli.add_option("--rounds", rounds, "--throughput: rounds")->check(CLI::Range(1, 100));
  cli.add_option("--experiments", experiment_names,
                 "--throughput, --landscape: experiments/NAME.pbtxt, comma-separated (default: the stand, stand-up and walk)");
  cli.add_flag("--build-cost", run_build_cost, "the cost of building a world against an episode's");
  cli.add_flag("--landscape", run_landscape, "the same teams' fitness under every variant, against the first");
  cli.add_flag("--crawl-scan", run_crawl_scan, "the scripted crawls' ensemble (crawl_bench --scan) per variant");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& bad) {
    return ihu::command_line_exit(cli, bad);
  }
  try {
    std::vector<Variant> all = all_variants();
    all.push_back(variant("new", "the adopted settings (experiments/aibo_*.pbtxt)", 8, 10));
    if (list) {
      for (const Variant& v : all) std::printf("%-12s %s\n", v.name.c_str(), v.what.c_str());
      return 0;
    }
    std::vector<Variant> chosen;
    if (names.empty()) {
      if (run_throughput || run_build_cost || run_landscape) {
        chosen = {find_variant(all, "old"), find_variant(all, "new")};
      } else {
        chosen.assign(all.begin(), all.end() - 1);
      }
    } else {
      for (const std::string& n : split(names)) chosen.push_back(find_variant(all, n));
    }
    const std::vector<std::string> experiments = split(experiment_names);
    if (run_throughput) return throughput(chosen, episodes, rounds, experiments);
    if (run_build_cost) return build_cost(chosen);
    if (run_crawl_scan) return crawl_scan(chosen);
    if (run_landscape) return landscape(chosen, episodes, experiments);
    return study(chosen);
  } catch (const std::exception& e) {
    std::cerr << "physics_study: " << e.what() << std::endl;
    return 2;
  }
}
