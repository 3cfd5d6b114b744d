// One episode of a fixed champion and seed gives bit-identical fitness and trajectory
// in-process (relay and mesh wirings) and over real Fast DDS processes (one physics_node and
// one ihu_node per device, mesh and relay): the two-wheeled robot (4 + 1 processes) and the
// Aibo ERS-7 (31 + 1).

#include <gtest/gtest.h>

#include "evolver_node/champion.hpp"
#include "evolver_node/esp/rng.hpp"
#include "evolver_node/experiment.hpp"
#include "society/text_proto.hpp"
#include "test_support.hpp"

#include <algorithm>
#include <functional>

namespace ihu {
namespace {

using testing::Child;
using testing::ScratchDir;

// A champion with seeded random weights for the experiment's robot, and a short episode.
std::filesystem::path write_random_champion(const ScratchDir& dir, const std::string& config,
                                            double episode_s, uint64_t seed) {
  const auto robots = testing::source_dir() / "robots";
  schema::Experiment e = evolver::load_experiment(testing::source_dir() / "experiments" / config, robots);
  e.mutable_task()->set_episode_s(episode_s);
  const RobotDescription robot = load_robot(robots, e.robot());
  const NetworkShape shape = evolver::network_shape(e, robot);
  esp::Rng rng(seed);
  std::vector<std::vector<double>> networks(robot.devices.size());
  for (auto& w : networks) {
    for (int i = 0; i < shape.weight_count(); ++i) w.push_back(rng.uniform(-6, 6));
  }
  const auto file = dir / ("champion_" + std::to_string(seed) + ".pbtxt");
  write_text_proto(file, evolver::make_champion(e, robot, shape, networks, {}, 0, 0));
  return file;
}

// The JSON line of `evolver_node evaluate`, minus what describes the transport rather than
// the episode: "mode", and "ignored_samples" (repeats after a stall on a loaded machine are
// dropped and counted; they never change the result).
std::string without_mode(std::string json) {
  for (const char* field : {"\"mode\":", "\"ignored_samples\":"}) {
    const auto a = json.find(field);
    const auto b = json.find(',', a);
    json.erase(a, b - a + 1);
  }
  return json;
}

struct Episode {
  std::string json;
  std::string trajectory;
  std::string gait;  // with record: the gait analysis CSV (every device's reading travelled)
};

Episode evaluate(const std::filesystem::path& champion, const ScratchDir& dir, const std::string& name,
                 const std::vector<std::string>& extra, int domain) {
  const auto csv = dir / (name + ".csv");
  std::vector<std::string> argv = {(testing::bin_dir() / "evolver_node").string(), "evaluate",
                                   "--champion", champion.string(), "--trajectory-csv", csv.string()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  // the domain is a DDS flag: refused beside --inprocess
  if (std::find(extra.begin(), extra.end(), "--inprocess") == extra.end())
    argv.insert(argv.end(), {"--domain", std::to_string(domain)});
  const auto gait = dir / (name + "_gait.csv");
  const bool record = std::find(extra.begin(), extra.end(), "--rules") != extra.end();
  if (record) argv.insert(argv.end(), {"--gait-csv", gait.string()});
  std::string out;
  EXPECT_EQ(testing::run_command(argv, out), 0) << out;
  const auto line = out.substr(out.find('{'));
  return {without_mode(line.substr(0, line.find('\n'))), testing::read_text(csv),
          record ? testing::read_text(gait) : std::string()};
}

// A society of real processes: the bridge and one ihu_node per device of the robot.
std::vector<std::unique_ptr<Child>> start_society(const ScratchDir& dir, const std::string& robot,
                                                  const std::string& wiring, int domain) {
  std::vector<std::unique_ptr<Child>> children;
  const std::string d = std::to_string(domain);
  children.push_back(std::make_unique<Child>(
      std::vector<std::string>{(testing::bin_dir() / "physics_node").string(), "--robot", robot,
                               "--society", "0", "--wiring", wiring, "--domain", d},
      dir / ("bridge_" + wiring + ".log")));
  for (const DeviceInfo& device : load_robot(testing::source_dir() / "robots", robot).devices) {
    children.push_back(std::make_unique<Child>(
        std::vector<std::string>{(testing::bin_dir() / "ihu_node").string(), "--robot", robot,
                                 "--device", device.name, "--society", "0", "--wiring", wiring, "--domain", d},
        dir / ("ihu_" + wiring + "_" + device.name + ".log")));
  }
  return children;
}

double measurement_in(const std::string& json, const std::string& name) {
  const auto at = json.find("\"" + name + "\":");
  return at == std::string::npos ? -1 : std::stod(json.substr(at + name.size() + 3));
}

// Every transport agrees with the in-process relay; `moved` guards against a champion that
// sits still (which would make the comparison trivially equal).
void expect_all_wirings_agree(const std::string& robot, const std::filesystem::path& champion,
                              const ScratchDir& dir, const std::vector<std::string>& start,
                              const std::function<void(const std::string&)>& moved) {
  const int domain = testing::private_domain();
  auto with = [&](std::vector<std::string> args) {
    args.insert(args.end(), start.begin(), start.end());
    return args;
  };
  const Episode reference = evaluate(champion, dir, "inprocess_relay", with({"--inprocess", "--wiring", "relay"}), domain);
  moved(reference.json);
  const Episode inprocess_mesh = evaluate(champion, dir, "inprocess_mesh", with({"--inprocess", "--wiring", "mesh"}), domain);
  EXPECT_EQ(inprocess_mesh.json, reference.json);
  EXPECT_EQ(inprocess_mesh.trajectory, reference.trajectory);
  EXPECT_EQ(inprocess_mesh.gait, reference.gait);
  for (const std::string wiring : {"relay", "mesh"}) {
    auto society = start_society(dir, robot, wiring, domain);
    const Episode dds = evaluate(champion, dir, "dds_" + wiring, with({}), domain);
    EXPECT_EQ(dds.json, reference.json) << wiring;
    EXPECT_EQ(dds.trajectory, reference.trajectory) << wiring;
    EXPECT_EQ(dds.gait, reference.gait) << wiring;
    for (auto& child : society) EXPECT_EQ(child->stop(), 0) << wiring << " child " << child->pid();
  }
}

TEST(SocietyEquivalenceTest, TwoWheeledInProcessMeshAndRelayAgreeBitForBit) {
  ScratchDir dir("ihu_equivalence");
  const auto champion = write_random_champion(dir, "two_wheeled_avoid.pbtxt", 10, 42);
  expect_all_wirings_agree("two_wheeled", champion, dir, {"--start", "-0.2,0.3,-0.5"},
                           [](const std::string& json) { EXPECT_GT(measurement_in(json, "distance_m"), 0.05) << json; });
}

TEST(SocietyEquivalenceTest, AiboThirtyThreeProcessesAgreeBitForBit) {
  ScratchDir dir("ihu_equivalence_aibo");
  const auto champion = write_random_champion(dir, "aibo_stand.pbtxt", 1, 7);
  expect_all_wirings_agree("aibo_ers7", champion, dir, {},
                           [](const std::string& json) { EXPECT_GT(measurement_in(json, "movements"), 10) << json; });
}

// Recurrent IHUs and the walk task: rules 1 and 2 on (a random society breaks one within a
// second, so the episode ends early at the same tick everywhere), every device's reading per
// tick recorded for the gait analysis over DDS as in-process.
TEST(SocietyEquivalenceTest, AiboRecurrentWalkAndItsGaitRecordAgreeOverEveryWiring) {
  ScratchDir dir("ihu_equivalence_walk");
  const auto champion = write_random_champion(dir, "aibo_walk.pbtxt", 2, 11);
  expect_all_wirings_agree("aibo_ers7", champion, dir, {"--rules", "1,2"}, [](const std::string& json) {
    EXPECT_GT(measurement_in(json, "movements"), 10) << json;
    EXPECT_GT(measurement_in(json, "broken_rule"), 0) << json;
    EXPECT_NE(json.find("\"rules\":\"1,2\""), std::string::npos) << json;
  });
}

// The walk's soft rules (docs/walk.md "Soft rules"): the episode runs to its end past a broken
// rule (EpisodeStart.run_to_end travels to the bridge over DDS too) and reports the rules as
// shares, the same on every wiring.
TEST(SocietyEquivalenceTest, AiboSoftRuleWalkRunsPastItsBrokenRuleOverEveryWiring) {
  ScratchDir dir("ihu_equivalence_soft_walk");
  const auto champion = write_random_champion(dir, "aibo_walk_cmaes_per_ihu_soft_rules.pbtxt", 1, 13);
  expect_all_wirings_agree("aibo_ers7_soft_paws_interpolated", champion, dir, {}, [](const std::string& json) {
    EXPECT_GT(measurement_in(json, "movements"), 10) << json;
    EXPECT_GT(measurement_in(json, "broken_rule"), 0) << json;
    EXPECT_LT(measurement_in(json, "broken_tick"), 30) << json;
    EXPECT_NE(json.find("\"ticks\":31,"), std::string::npos) << json;  // 1 s of 32 ms ticks, every one run
    EXPECT_EQ(measurement_in(json, "fitness"), 0) << json;                 // the task: a rule broke
    EXPECT_GE(measurement_in(json, "walk_soft_fitness"), 0) << json;
    EXPECT_GE(measurement_in(json, "fault_share_lf_j1_angle"), 0) << json;
  });
}

}  // namespace
}  // namespace ihu
