// What an ESP burst does to a team on a task whose fitness falls off a cliff (the walk: one
// broken gait rule zeroes it). A burst (delta coding) makes every neuron the best team's
// neuron plus Cauchy noise on every weight; this takes a champion, draws `teams` such
// perturbed copies of it per noise scale and evaluates each on the champion's own episode
// (under its rules), in-process:
//   burst_bench --champion FILE [--scales 0.3,0.1,0.03,0.01] [--teams 20] [--seed 1]
//               [--fraction 1]   (each weight perturbed with this probability; 1: every one)
// Per scale: how many perturbed teams still score > 0, their mean fitness, and the median tick
// of the first broken rule among those that broke one.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "evolver_node/champion.hpp"
#include "evolver_node/composer.hpp"
#include "evolver_node/esp/rng.hpp"
#include "evolver_node/experiment.hpp"
#include "evolver_node/farm.hpp"
#include "society/inprocess_bus.hpp"
#include "society/input_error.hpp"
#include "society/command_line.hpp"

int main(int argc, char** argv) {
  CLI::App cli{"Survival of a champion under burst noise"};
  ihu::add_version_flag(cli);
  std::string file, scales_text = "0.3,0.1,0.03,0.01";
  int teams = 20;
  uint64_t seed = 1;
  double bound = 10, fraction = 1;
  cli.add_option("--champion", file, "champion file")->required();
  cli.add_option("--scales", scales_text, "Cauchy scales, comma-separated");
  cli.add_option("--teams", teams, "perturbed teams per scale");
  cli.add_option("--seed", seed, "noise seed")->check(ihu::kNonNegativeInteger);
  cli.add_option("--bound", bound, "|noise| above this is redrawn (ESP's cauchy_bound)");
  cli.add_option("--fraction", fraction,
                 "probability that a weight is perturbed (1: all, as a burst)");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& bad) {
    return ihu::command_line_exit(cli, bad);
  }
  if (!(fraction > 0 && fraction <= 1)) {
    std::cerr << "burst_bench: --fraction: must be in (0, 1] (value '" << fraction << "')\n";
    return 2;
  }
  std::vector<double> scales;
  {
    std::stringstream in(scales_text);
    std::string item;
    while (std::getline(in, item, ',')) {
      char* end = nullptr;
      const double v = std::strtod(item.c_str(), &end);
      if (item.empty() || *end != '\0' || !(v > 0)) {
        std::cerr << "burst_bench: --scales: not a positive number (value '" << item << "')\n";
        return 2;
      }
      scales.push_back(v);
    }
  }
  if (teams < 1) {
    std::cerr << "burst_bench: --teams: must be >= 1 (value '" << teams << "')\n";
    return 2;
  }
  const ihu::evolver::LoadedChampion champion =
      ihu::evolver::load_champion(file, ihu::default_robots_root());
  const auto& experiment = champion.champion.experiment();
  auto starts = ihu::evolver::generation_starts(experiment, champion.robot,
                                                champion.champion.generation() - 1);
  ihu::EpisodeStart episode = starts.front();
  if (champion.champion.has_rules()) episode.rules = champion.champion.rules();

  ihu::InProcessBus bus;
  ihu::evolver::InProcessSociety society(bus, champion.robot,
                                         ihu::parse_wiring(experiment.wiring(), "wiring"), 0);
  ihu::evolver::Farm farm(bus, ihu::evolver::FarmOptions{champion.robot.name});
  farm.wait_for_societies(1);
  const double unperturbed =
      farm.run({ihu::evolver::champion_request(champion, episode)}).front().fitness;
  std::printf("champion %s: fitness %.6g on its episode (recorded %.6g), %d networks\n",
              file.c_str(), unperturbed, champion.champion.fitness(),
              champion.champion.network_size());
  ihu::esp::Rng rng(seed);
  for (double scale : scales) {
    std::vector<ihu::evolver::EvaluationRequest> requests;
    for (int t = 0; t < teams; ++t) {
      ihu::evolver::LoadedChampion noisy = champion;
      for (auto& net : *noisy.champion.mutable_network()) {
        for (double& w : *net.mutable_weight()) {
          if (fraction >= 1 || rng.uniform() < fraction) w += rng.cauchy(scale, bound);
        }
      }
      requests.push_back(ihu::evolver::champion_request(noisy, episode));
    }
    const auto results = farm.run(requests);
    int alive = 0;
    double sum = 0;
    std::vector<double> break_ticks;
    for (const auto& r : results) {
      alive += r.fitness > 0 ? 1 : 0;
      sum += r.fitness;
      if (r.measurement("broken_rule", 0) > 0)
        break_ticks.push_back(r.measurement("broken_tick", 0));
    }
    std::sort(break_ticks.begin(), break_ticks.end());
    std::printf("scale %g, fraction %g: %d of %d perturbed teams score > 0, mean fitness %.6g",
                scale, fraction, alive, teams, sum / teams);
    if (!break_ticks.empty()) {
      std::printf(", %zu broke a rule (median tick %g)", break_ticks.size(),
                  break_ticks[break_ticks.size() / 2]);
    }
    std::printf("\n");
  }
  return 0;
}
