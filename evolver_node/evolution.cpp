#include "evolver_node/evolution.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "evolver_node/champion.hpp"
#include "evolver_node/experiment.hpp"
#include "evolver_node/svg_plot.hpp"
#include "society/exact_text.hpp"
#include "society/input_error.hpp"
#include "society/text_proto.hpp"

namespace ihu::evolver {
void write_fitness_plot(const std::filesystem::path& file, const std::string& robot,
                        const std::vector<esp::GenerationStats>& history) {
  PlotSeries best{"best of generation", "#1f77b4", {}};
  PlotSeries mean{"mean of generation", "#999999", {}};
  PlotSeries ever{"best so far", "#d62728", {}};
  for (const auto& g : history) {
    best.y.push_back(g.best);
    mean.y.push_back(g.mean);
    ever.y.push_back(g.best_ever);
  }
  write_file_atomically(file, line_plot_svg("ESP on " + robot, "generation", "fitness", {best, mean, ever}));
}

std::vector<esp::GenerationStats> read_generations_csv(const std::filesystem::path& file) {
  std::istringstream in(read_file(file));
  std::string line;
  std::getline(in, line);  // header
  std::vector<esp::GenerationStats> history;
  for (int row = 2; std::getline(in, line); ++row) {
    esp::GenerationStats g;
    int burst = 0;
    if (std::sscanf(line.c_str(), "%d,%lf,%lf,%lf,%d", &g.generation, &g.best, &g.mean, &g.best_ever, &burst) != 5) {
      throw InputError(file.string(), "line " + std::to_string(row), "not generation,best,mean,best_ever,burst", line);
    }
    g.burst = burst != 0;
    history.push_back(g);
  }
  return history;
}

EvolutionSummary evolve(const schema::Experiment& experiment, const RobotDescription& robot,
                        Evaluator& evaluator, const EvolutionOptions& options) {
  using Clock = std::chrono::steady_clock;
  const NetworkShape shape = network_shape(experiment, robot);
  std::vector<EpisodeStart> starts = generation_starts(experiment, robot, 0);
  esp::Esp esp(esp_params(experiment), shape.inputs, shape.neuron_genes(), experiment.seed());

  std::filesystem::create_directories(options.run_dir);
  EvolutionSummary summary;
  summary.champion_file = options.run_dir / "champion.pbtxt";
  std::ofstream csv(options.run_dir / "generations.csv");
  csv << "generation,best,mean,best_ever,burst\n";
  std::ofstream timing(options.run_dir / "timing.csv");
  timing << "generation,wall_s,evaluations,evaluations_per_s\n";
  std::ostream& out = *options.progress;
  out << "evolve: robot " << robot.name << ", seed " << experiment.seed() << ", "
      << shape.inputs << " networks x " << shape.hidden << " hidden = "
      << shape.inputs * shape.hidden << " subpopulations of " << esp.params().subpopulation_size
      << ", " << esp.trials().size() << " trials x " << starts.size() << " episode(s) of "
      << episode_ticks(experiment) << " ticks per generation" << std::endl;

  const auto t0 = Clock::now();
  for (int g = 0; g < experiment.generations(); ++g) {
    const auto tg = Clock::now();
    starts = generation_starts(experiment, robot, g);
    // every trial, once per start
    const auto& trials = esp.trials();
    std::vector<EvaluationRequest> requests;
    requests.reserve(trials.size() * starts.size());
    for (const esp::Team& team : trials) {
      EvaluationRequest r;
      r.kind = shape.kind;
      r.hidden = shape.hidden;
      for (int net = 0; net < shape.inputs; ++net) r.weights.push_back(esp.network_weights(team, net));
      for (const EpisodeStart& s : starts) {
        r.episode = s;
        requests.push_back(r);
      }
    }
    const std::vector<EpisodeResult> results = evaluator.evaluate(requests);
    std::vector<double> fitness(trials.size(), 0.0);
    for (std::size_t i = 0; i < results.size(); ++i) fitness[i / starts.size()] += results[i].fitness;
    for (double& f : fitness) f /= static_cast<double>(starts.size());

    // ESP decides what counts as a new best; the champion file follows it
    const bool had_best = esp.has_best();
    const double best_before = esp.best_fitness();
    const esp::GenerationStats stats = esp.tell(fitness);
    const bool improved = !had_best || esp.best_fitness() > best_before;
    summary.history.push_back(stats);
    summary.evaluations += results.size();
    if (improved) {
      summary.best_generation = g + 1;
      write_text_proto(summary.champion_file,
                       make_champion(experiment, robot, shape, esp.best_networks(), esp.best_fitness(), g + 1));
    }
    const double wall_g = std::chrono::duration<double>(Clock::now() - tg).count();
    const double episodes = static_cast<double>(results.size());
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    csv << g + 1 << "," << exact_text(stats.best) << "," << exact_text(stats.mean) << "," << exact_text(stats.best_ever)
        << "," << (stats.burst ? 1 : 0) << "\n";
    csv.flush();
    timing << g + 1 << "," << wall_g << "," << results.size() << "," << episodes / wall_g << "\n";
    timing.flush();
    write_fitness_plot(options.run_dir / "fitness.svg", robot.name, summary.history);
    // fitness to 4 significant digits: tasks differ by orders of magnitude (stand ~1e-5)
    out << "gen " << std::setw(4) << g + 1 << "/" << experiment.generations() << std::setprecision(4)
        << "  best " << stats.best << "  mean " << stats.mean << "  best-ever " << stats.best_ever
        << std::fixed << std::setprecision(1) << "  evals/s " << episodes / wall_g << "  elapsed "
        << elapsed << " s" << (stats.burst ? "  (burst)" : "") << std::defaultfloat << std::endl;
    summary.generations = g + 1;
    if (experiment.has_target_fitness() && stats.best_ever >= experiment.target_fitness()) {
      out << "evolve: target fitness " << experiment.target_fitness() << " reached" << std::endl;
      break;
    }
  }
  summary.best_fitness = esp.best_fitness();
  summary.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return summary;
}

}  // namespace ihu::evolver
