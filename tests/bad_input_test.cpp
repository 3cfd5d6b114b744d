// Bad input gets one clear line naming the file, field and value, and exit code 2, from the
// real executables.

#include <gtest/gtest.h>

#include "test_support.hpp"
#include "tiny_experiment.hpp"

namespace ihu {
namespace {

using testing::ScratchDir;
using testing::write_text;

struct Outcome {
  int code;
  std::string output;
};

Outcome run(const std::string& binary, std::vector<std::string> args,
            const std::vector<std::string>& env = {}) {
  args.insert(args.begin(), (testing::bin_dir() / binary).string());
  Outcome o;
  o.code = testing::run_command(args, o.output, std::chrono::milliseconds(30000), env);
  return o;
}

// Exit code 2 and exactly one line of output that contains every `needle`.
void expect_one_clear_line(const Outcome& o, const std::vector<std::string>& needles) {
  EXPECT_EQ(o.code, 2) << o.output;
  std::string line = o.output;
  while (!line.empty() && line.back() == '\n') line.pop_back();
  EXPECT_EQ(line.find('\n'), std::string::npos) << "more than one line:\n" << o.output;
  for (const auto& n : needles)
    EXPECT_NE(line.find(n), std::string::npos) << n << " not in: " << line;
}

std::string config_text() {
  return testing::read_text(testing::source_dir() / "experiments/two_wheeled_avoid.pbtxt");
}

// Every binary says which build it is (--version: the project's version and commit), and
// every launcher what it takes (--help), each with exit 0.
TEST(BadInputTest, EveryBinaryHasVersionAndEveryLauncherHelp) {
  for (const char* binary : {"evolver_node", "physics_node", "ihu_node", "servo_bridge_node", "servo_emulator",
                             "emergency_stop", "physics_bench", "pole_bench", "crawl_bench", "clone_society",
                             "regulator_probe", "physics_study", "burst_bench"}) {
    const Outcome o = run(binary, {"--version"});
    EXPECT_EQ(o.code, 0) << binary << ": " << o.output;
    EXPECT_EQ(o.output.rfind("ihu_society 0.", 0), 0u) << binary << ": " << o.output;
  }
  for (const char* launcher : {"run.sh", "evolve.sh", "society.sh", "aibo_experiments.sh", "park_runs.sh", "build.sh",
                               "test.sh", "bootstrap.sh"}) {
    std::string out;
    const int code = testing::run_command({(testing::source_dir() / "launch_scripts" / launcher).string(), "--help"}, out);
    EXPECT_EQ(code, 0) << launcher << ": " << out;
    EXPECT_NE(out.find(launcher), std::string::npos) << launcher << " does not name itself: " << out;
  }
}

TEST(BadInputTest, UnknownRobot) {
  expect_one_clear_line(run("physics_node", {"--robot", "no_such_robot", "--society", "0"}),
                        {"robot", "no_such_robot"});
}

TEST(BadInputTest, UnknownDevice) {
  expect_one_clear_line(
      run("ihu_node", {"--robot", "two_wheeled", "--device", "tail", "--society", "0"}),
      {"robot.pbtxt", "device", "tail"});
}

TEST(BadInputTest, MalformedUrdfAndDeviceFile) {
  ScratchDir dir("ihu_bad_robot");
  const std::string spec =
      testing::read_text(testing::source_dir() / "robots/two_wheeled/robot.pbtxt");
  std::string renamed = spec;
  renamed.replace(renamed.find("name: \"two_wheeled\""), 19, "name: \"broken\"");
  write_text(dir / "broken/robot.pbtxt", renamed);
  write_text(dir / "broken/robot.urdf", "<robot name='broken'><link name='base_link'>");
  const std::string env = "IHU_ROBOTS_DIR=" + dir.path().string();
  expect_one_clear_line(run("physics_node", {"--robot", "broken"}, {env}),
                        {"broken/robot.urdf", "malformed URDF", "robot.urdf"});

  write_text(dir / "broken/robot.urdf",
             testing::read_text(testing::source_dir() / "robots/two_wheeled/robot.urdf"));
  std::string bad = renamed;
  bad.replace(bad.find("resolution: 0.05"), 16, "resolution: -1");
  write_text(dir / "broken/robot.pbtxt", bad);
  expect_one_clear_line(run("physics_node", {"--robot", "broken"}, {env}),
                        {"broken/robot.pbtxt", "device[0].resolution", "'-1'"});

  write_text(dir / "broken/robot.pbtxt", renamed + "\nwheels: 3\n");
  expect_one_clear_line(run("physics_node", {"--robot", "broken"}, {env}),
                        {"broken/robot.pbtxt:", "wheels"});
}

// Numbers that are not numbers (nan, inf) or out of their range, in every file a robot is
// made of: one line naming the file, the field and the value, in the binaries that load it.
TEST(BadInputTest, NonFiniteAndNegativeNumbersInRobotFilesAndUrdfsAreRefused) {
  ScratchDir dir("ihu_nonfinite_robot");
  const std::string spec = [] {
    std::string s = testing::read_text(testing::source_dir() / "robots/two_wheeled/robot.pbtxt");
    s.replace(s.find("name: \"two_wheeled\""), 19, "name: \"broken\"");
    return s;
  }();
  const std::string urdf = testing::read_text(testing::source_dir() / "robots/two_wheeled/robot.urdf");
  const std::string env = "IHU_ROBOTS_DIR=" + dir.path().string();
  const auto refused = [&](const std::string& robot_text, const std::string& urdf_text,
                           const std::vector<std::string>& needles) {
    write_text(dir / "broken/robot.pbtxt", robot_text);
    write_text(dir / "broken/robot.urdf", urdf_text);
    for (const char* binary : {"physics_node", "ihu_node"}) {
      std::vector<std::string> args{"--robot", "broken", "--society", "0"};
      if (std::string(binary) == "ihu_node") args = {"--robot", "broken", "--device", "left_wheel", "--society", "0"};
      expect_one_clear_line(run(binary, args, {env}), needles);
    }
  };
  const auto with = [](std::string text, const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  refused(with(spec, "z_m: 0.010", "z_m: nan"), urdf,
          {"broken/robot.pbtxt", "pose[0].z_m", "must be a finite number", "'nan'"});
  refused(with(spec, "max_effort: 0.005", "max_effort: inf"), urdf,
          {"broken/robot.pbtxt", "].max_effort", "'inf'"});
  // urdfdom's own parser calls "nan" not a float (and would go on without the link's mass), and
  // an "inf" in a vector no double; the other checks are the project's
  refused(spec, with(urdf, "<mass value=\"0.060\"/>", "<mass value=\"nan\"/>"),
          {"broken/robot.urdf", "malformed URDF", "mass [nan] is not a float"});
  refused(spec, with(urdf, "<mass value=\"0.060\"/>", "<mass value=\"-0.06\"/>"),
          {"broken/robot.urdf", "link[base_link].inertial.mass", "must not be negative", "'-0.06'"});
  refused(spec, with(urdf, "ixx=\"1.58e-05\"", "ixx=\"-1.58e-05\""),
          {"broken/robot.urdf", "link[base_link].inertial.inertia.ixx", "must not be negative"});
  refused(spec, with(urdf, "<origin xyz=\"0 0 0.008\"/>", "<origin xyz=\"0 inf 0.008\"/>"),
          {"broken/robot.urdf", "malformed URDF", "[inf]"});
  refused(spec, with(urdf, "radius=\"0.0275\"", "radius=\"-0.0275\""),
          {"broken/robot.urdf", "link[base_link].collision[0].geometry.cylinder.radius"});
}

TEST(BadInputTest, ConfigWithUnknownFieldOrValueOutOfRange) {
  ScratchDir dir("ihu_bad_config");
  // the shipped config with `from` replaced by `to` (`to` appended if `from` is empty),
  // refused with one line holding `needles`
  auto refused = [&](const std::string& name, const std::string& from, const std::string& to,
                     const std::vector<std::string>& needles) {
    std::string text = config_text();
    if (from.empty()) {
      text += to;
    } else {
      text.replace(text.find(from), from.size(), to);
    }
    write_text(dir / name, text);
    expect_one_clear_line(
        run("evolver_node", {"evolve", "--inprocess", "--config", (dir / name).string(),
                             "--run-dir", (dir / "run").string()}),
        needles);
  };
  refused("unknown.pbtxt", "", "\npopulation: 12\n", {"unknown.pbtxt:", "population"});
  refused("range.pbtxt", "mutation_rate: 0.4", "mutation_rate: 1.5",
          {"range.pbtxt", "esp.mutation_rate", "'1.5'"});
  refused("burst.pbtxt", "mutation_rate: 0.4", "mutation_rate: 0.4 burst_fraction: 0",
          {"burst.pbtxt", "esp.burst_fraction", "'0'"});
  refused("pose.pbtxt", "pose: \"start\"", "pose: \"moon\"",
          {"pose.pbtxt", "task.start[0].pose", "'moon'"});
  refused("hidden.pbtxt", "mutation_rate: 0.4", "mutation_rate: 0.4 max_hidden_units: 4",
          {"hidden.pbtxt", "esp.max_hidden_units", "'4'"});
  refused("lesion.pbtxt", "mutation_rate: 0.4", "mutation_rate: 0.4 lesion_threshold: nan",
          {"lesion.pbtxt", "esp.lesion_threshold", "nan"});
  refused("start.pbtxt", "pose: \"start\"", "pose: \"start\" x_m: inf",
          {"start.pbtxt", "task.start[0].x_m", "inf"});
  refused("long.pbtxt", "episode_s: 15", "episode_s: 86400",  // 1,728,000 ticks of 50 ms
          {"long.pbtxt", "task.episode_s", "longer than 1000000 control periods"});
}

TEST(BadInputTest, ChampionWhoseShapeDoesNotMatchTheRobot) {
  ScratchDir dir("ihu_bad_champion");
  // evolve one tiny generation to get a well-formed champion, then damage it
  testing::write_tiny_experiment(dir / "tiny.pbtxt", 1, 4, 1, 1.0);
  const Outcome evolved =
      run("evolver_node", {"evolve", "--inprocess", "--config", (dir / "tiny.pbtxt").string(),
                           "--run-dir", (dir / "run").string()});
  ASSERT_EQ(evolved.code, 0) << evolved.output;
  std::string champion = testing::read_text(dir / "run/champion.pbtxt");
  // drop the last weight of the second network
  const auto second = champion.find("network {", champion.find("network {") + 1);
  const auto end = champion.find('}', second);
  const auto last_weight = champion.rfind("weight:", end);
  champion.erase(last_weight, champion.find('\n', last_weight) - last_weight + 1);
  write_text(dir / "short.pbtxt", champion);
  expect_one_clear_line(run("evolver_node", {"evaluate", "--inprocess", "--champion",
                                             (dir / "short.pbtxt").string()}),
                        {"short.pbtxt", "network[1].weight", "expected 48 weights", "'47'"});

  // a weight that is not a number
  std::string nan_weight = testing::read_text(dir / "run/champion.pbtxt");
  const auto weight = nan_weight.find("weight:", nan_weight.find("network {"));
  nan_weight.replace(weight, nan_weight.find('\n', weight) - weight, "weight: nan");
  write_text(dir / "nan.pbtxt", nan_weight);
  expect_one_clear_line(run("evolver_node", {"evaluate", "--inprocess", "--champion",
                                             (dir / "nan.pbtxt").string()}),
                        {"nan.pbtxt", "network[0].weight[0]", "must be a finite number", "'nan'"});

  expect_one_clear_line(
      run("evolver_node", {"evaluate", "--inprocess", "--champion",
                           (dir / "run/champion.pbtxt").string(), "--start", "1,2"}),
      {"--start", "'1,2'"});
  // an engine there is none of, and one for a DDS evaluation (whose society has its own)
  expect_one_clear_line(run("evolver_node", {"evaluate", "--inprocess", "--champion",
                                             (dir / "run/champion.pbtxt").string(), "--engine", "ode"}),
                        {"command line", "--engine", "must be bullet or mujoco", "'ode'"});
  expect_one_clear_line(run("evolver_node", {"evaluate", "--champion", (dir / "run/champion.pbtxt").string(),
                                             "--engine", "mujoco"}),
                        {"command line", "--engine", "needs --inprocess"});
  expect_one_clear_line(run("physics_node", {"--robot", "two_wheeled", "--engine", "ode"}),
                        {"command line", "--engine", "'ode'"});
  // an episode too long to keep in memory, or shorter than a tick
  for (const char* duration : {"1e300", "inf", "2e8", "0.001"}) {
    expect_one_clear_line(
        run("evolver_node", {"evaluate", "--inprocess", "--champion",
                             (dir / "run/champion.pbtxt").string(), "--duration-s", duration}),
        {"command line", "--duration-s"});
  }
}

TEST(BadInputTest, ProfileFileWithoutAProfileTheNodeNeeds) {
  ScratchDir dir("ihu_bad_profiles");
  std::string xml = testing::read_text(testing::source_dir() / "dds/ihu_profiles.xml");
  const auto from = xml.find("<data_reader profile_name=\"ihu_frame_reader\">");
  ASSERT_NE(from, std::string::npos);
  const std::string end = "</data_reader>";
  xml.erase(from, xml.find(end, from) + end.size() - from);
  write_text(dir / "profiles.xml", xml);
  expect_one_clear_line(
      run("ihu_node",
          {"--robot", "two_wheeled", "--device", "left_ir", "--society", "0", "--domain", "93"},
          {"IHU_DDS_PROFILES=" + (dir / "profiles.xml").string()}),
      {"profiles.xml", "profile", "'ihu_frame_reader'"});
}

TEST(BadInputTest, CommandLineTheParserRefusesIsBadInputToo) {
  // status 2, as any bad input (the launchers do not restart what refused its input)
  EXPECT_EQ(run("evolver_node", {"evolve", "--generations", "abc"}).code, 2);
  EXPECT_EQ(run("ihu_node", {"--no-such-option"}).code, 2);
  EXPECT_EQ(run("physics_node", {"--no-such-option"}).code, 2);
  EXPECT_EQ(run("evolver_node", {"--help"}).code, 0);
  // one line each, and a negative seed, count or id is refused rather than wrapped to 2^64 - 1
  const std::string config = (testing::source_dir() / "experiments/two_wheeled_avoid.pbtxt").string();
  expect_one_clear_line(run("evolver_node", {"evolve", "--generations", "abc"}), {"command line: ", "--generations"});
  expect_one_clear_line(run("evolver_node", {"evolve", "--inprocess", "--config", config, "--run-dir", "/nonexistent/x",
                                             "--seed", "-1"}),
                        {"--seed", "'-1'"});
  expect_one_clear_line(run("evolver_node", {"evolve", "--config", config, "--run-dir", "/nonexistent/x", "--societies",
                                             "-1"}),
                        {"--societies"});
  expect_one_clear_line(run("physics_node", {"--society", "-1"}), {"--society", "'-1'"});
  expect_one_clear_line(run("pole_bench", {"--seed", "-3"}), {"--seed", "'-3'"});
  // a DDS domain Fast DDS cannot open, from the flag or the environment: one line, exit 2
  expect_one_clear_line(run("evolver_node", {"evolve", "--config", config, "--run-dir", "/nonexistent/x", "--domain",
                                             "999"}),
                        {"--domain", "[0, 232]", "'999'"});
  expect_one_clear_line(run("physics_node", {"--robot", "two_wheeled"}, {"IHU_DOMAIN=abc"}),
                        {"IHU_DOMAIN", "'abc'"});
}

// Issue 19: `physics_bench --rounds 0` took the median of no rounds and crashed (SIGSEGV).
TEST(BadInputTest, PhysicsBenchRefusesCountsOfZero) {
  const std::string champion =
      (testing::source_dir() / "robots/two_wheeled/champions/avoid_seed2.pbtxt").string();
  for (const std::string flag : {"--rounds", "--episodes"}) {
    const Outcome o = run("physics_bench", {"--champion", champion, flag, "0"});
    EXPECT_EQ(o.code, 2) << o.output;
    EXPECT_NE(o.output.find(flag), std::string::npos) << o.output;
  }
  EXPECT_EQ(run("physics_bench", {"--substeps", "0"}).code, 2);
}

// pole_bench: an ESP subpopulation it cannot breed (3: not even) and an export directory it
// cannot make (under a regular file) are one line and exit 2 (both aborted once: issue 19)
TEST(BadInputTest, PoleBenchRefusesAnOddSubpopulationAndAnExportDirItCannotMake) {
  const Outcome odd =
      run("pole_bench", {"--task", "dpv", "--subpopulation-size", "3", "--runs", "1"});
  EXPECT_EQ(odd.code, 2) << odd.output;
  EXPECT_NE(odd.output.find("subpopulation size must be even and >= 4, got 3"), std::string::npos)
      << odd.output;
  testing::ScratchDir dir("ihu_pole_export");
  const auto file = dir / "a_file";
  testing::write_text(file, "not a directory\n");
  const Outcome bad = run(
      "pole_bench", {"--task", "one_full", "--runs", "1", "--export-dir", (file / "sub").string()});
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--export-dir: cannot be created"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace ihu

namespace ihu {
namespace {

// Conflicting flags (issue 19, item 3): a DDS flag beside --inprocess, or an in-process flag
// without it, would be ignored; each is refused with one line before anything runs.
TEST(BadInputTest, ConflictingFlagsAreRefused) {
  ScratchDir dir("ihu_conflicts");
  const auto config = testing::write_tiny_experiment(dir / "tiny.pbtxt", 2, 4, 1, 0.5);
  const std::string champion = (testing::source_dir() / "robots/two_wheeled/champions/avoid_seed2.pbtxt").string();
  const std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> cases = {
      {{"evolve", "--inprocess", "--societies", "2"}, {"--societies", "--inprocess"}},
      {{"evolve", "--inprocess", "--domain", "3"}, {"--domain", "--inprocess"}},
      {{"evolve", "--inprocess", "--pool", "p"}, {"--pool", "--inprocess"}},
      {{"evolve", "--workers", "2"}, {"--workers", "--inprocess"}},
      {{"evaluate", "--champion", champion, "--wiring", "mesh"}, {"--wiring", "--inprocess"}},
      {{"evaluate", "--champion", champion, "--inprocess", "--pool", "p"}, {"--pool", "--inprocess"}},
  };
  for (const auto& [args, words] : cases) {
    std::vector<std::string> argv = args;
    if (args.front() == "evolve") {
      argv.insert(argv.end(), {std::string("--config"), config.string(), std::string("--run-dir"), (dir / "run").string()});
    }
    const Outcome o = run("evolver_node", argv);
    expect_one_clear_line(o, words);
    EXPECT_FALSE(std::filesystem::exists(dir / "run"));
  }
}

// Nothing half-written (issue 19, item 2): a refused evolve writes nothing, a refused resume
// leaves its run as it was, and evaluate finds an output it cannot write before the episode.
TEST(BadInputTest, RefusedRunsAndResumesWriteNothing) {
  ScratchDir dir("ihu_half_written");
  const auto config = testing::write_tiny_experiment(dir / "tiny.pbtxt", 2, 4, 1, 0.5);
  const auto fresh = dir / "fresh";
  Outcome o = run("evolver_node", {"evolve", "--inprocess", "--workers", "0", "--config",
                                   config.string(), "--run-dir", fresh.string()});
  expect_one_clear_line(o, {"--workers", "'0'"});
  EXPECT_FALSE(std::filesystem::exists(fresh)) << "a refused new run made its directory";

  const auto ran = dir / "ran";
  o = run("evolver_node",
          {"evolve", "--inprocess", "--config", config.string(), "--run-dir", ran.string()});
  ASSERT_EQ(o.code, 0) << o.output;
  const std::string before = testing::read_text(ran / "experiment.pbtxt");
  const std::string csv = testing::read_text(ran / "generations.csv");
  // fewer generations than the run has done, and no workers: refused, the run as it was
  o = run("evolver_node",
          {"evolve", "--inprocess", "--resume", ran.string(), "--generations", "1"});
  expect_one_clear_line(o, {"checkpoint.pb", "generation", "'2'"});
  o = run("evolver_node", {"evolve", "--inprocess", "--workers", "0", "--resume", ran.string(),
                           "--generations", "3"});
  expect_one_clear_line(o, {"--workers"});
  // another run's checkpoint (another seed) given to this one
  const auto other = dir / "other";
  o = run("evolver_node", {"evolve", "--inprocess", "--config", config.string(), "--run-dir",
                           other.string(), "--seed", "9", "--generations", "1"});
  ASSERT_EQ(o.code, 0) << o.output;
  o = run("evolver_node", {"evolve", "--inprocess", "--resume", ran.string(), "--checkpoint",
                           (other / "checkpoint.pb").string(), "--generations", "3"});
  expect_one_clear_line(o, {"experiment", "is not the run's own", "seed 9"});
  EXPECT_EQ(testing::read_text(ran / "experiment.pbtxt"), before);
  EXPECT_EQ(testing::read_text(ran / "generations.csv"), csv);

  // evaluate: an output path that is a directory is refused before the episode, no .tmp left
  const auto svg_dir = dir / "svg_is_a_directory";
  std::filesystem::create_directories(svg_dir);
  o = run("evolver_node",
          {"evaluate", "--inprocess", "--champion", (ran / "champion.pbtxt").string(),
           "--trajectory-svg", svg_dir.string()});
  expect_one_clear_line(o, {"--trajectory-svg", "is a directory"});
  EXPECT_FALSE(std::filesystem::exists(svg_dir.string() + ".tmp"));
  o = run("evolver_node",
          {"evaluate", "--inprocess", "--champion", (ran / "champion.pbtxt").string(), "--gait-csv",
           (dir / "no_such_dir" / "gait.csv").string()});
  expect_one_clear_line(o, {"--gait-csv", "its directory does not exist"});
}

}  // namespace
}  // namespace ihu
