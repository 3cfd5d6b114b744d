#pragma once
// The evolver's subcommands, callable from main() and from tests.

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

namespace ihu::evolver {

struct EvolveOptions {
  std::filesystem::path config;
  std::filesystem::path run_dir;
  std::filesystem::path resume;      // continue this run directory from its checkpoint
  std::filesystem::path checkpoint;  // with resume: this checkpoint file instead of the newest
  bool inprocess = false;
  int workers = 1;                  // in-process: societies composed on this many threads
  std::size_t societies = 1;        // DDS: societies to wait for before the first generation
  int domain = 0;
  std::string pool = "default";     // DDS: the pool of societies to use
  std::string secure;               // DDS-Security directory (empty: none)
  std::optional<uint64_t> seed;     // overrides the config's
  std::optional<int> generations;   // overrides the config's
};

struct EvaluateOptions {
  std::filesystem::path champion;
  bool inprocess = false;
  std::string wiring;               // in-process wiring; empty: the champion's experiment's
  std::string engine;               // in-process engine, bullet or mujoco; empty: the experiment's
  int domain = 0;
  std::string pool = "default";
  std::string secure;  // DDS-Security directory (empty: none)
  std::optional<uint64_t> seed;
  std::string start;                // "x,y,yaw" in m, m, rad
  std::string pose;                 // a named pose of the robot
  std::optional<double> duration_s;
  std::optional<int> substeps;      // physics substeps per control period (benchmarks)
  std::filesystem::path trajectory_csv;
  std::filesystem::path trajectory_svg;  // top view of the world and the path
  std::string rules;                // tasks with rules: "1,2,..." or "none"; empty: the champion's
  std::filesystem::path gait_csv;   // gait analysis (records every device's reading per tick)
  std::filesystem::path gait_svg;
  // every tick as MCAP (evolver_node/recording.hpp); over DDS the episode is replayed
  // in-process for it and must give the same trajectory digest
  std::filesystem::path record;
};

// Both return the process exit code; they throw InputError for bad input.
int run_evolve(const EvolveOptions& options, std::ostream& out);
int run_evaluate(const EvaluateOptions& options, std::ostream& out);

}  // namespace ihu::evolver
