// One episode of a fixed champion and seed gives bit-identical fitness and trajectory
// in-process (relay and mesh wirings) and over real Fast DDS processes (4 ihu_node + 1
// physics_node, mesh and relay).

#include <gtest/gtest.h>

#include "evolver_node/champion.hpp"
#include "evolver_node/esp/rng.hpp"
#include "evolver_node/experiment.hpp"
#include "society/text_proto.hpp"
#include "test_support.hpp"

namespace ihu {
namespace {

using testing::Child;
using testing::ScratchDir;

// A champion with seeded random weights, and a 10 s episode.
std::filesystem::path write_random_champion(const ScratchDir& dir, uint64_t seed) {
  const auto robots = testing::source_dir() / "robots";
  schema::Experiment e =
      evolver::load_experiment(testing::source_dir() / "experiments/two_wheeled_avoid.pbtxt", robots);
  e.mutable_task()->set_episode_s(10);
  const RobotDescription robot = load_robot(robots, e.robot());
  const NetworkShape shape = evolver::network_shape(e, robot);
  esp::Rng rng(seed);
  std::vector<std::vector<double>> networks(robot.devices.size());
  for (auto& w : networks) {
    for (int i = 0; i < shape.weight_count(); ++i) w.push_back(rng.uniform(-6, 6));
  }
  const auto file = dir / ("champion_" + std::to_string(seed) + ".pbtxt");
  write_text_proto(file, evolver::make_champion(e, robot, shape, networks, 0, 0));
  return file;
}

// The JSON line of `evolver_node evaluate`, minus the "mode" field that names the transport.
std::string without_mode(std::string json) {
  const auto a = json.find("\"mode\":");
  const auto b = json.find(',', a);
  return json.erase(a, b - a + 1);
}

struct Episode {
  std::string json;
  std::string trajectory;
};

Episode evaluate(const std::filesystem::path& champion, const ScratchDir& dir, const std::string& name,
                 const std::vector<std::string>& extra, int domain) {
  const auto csv = dir / (name + ".csv");
  std::vector<std::string> argv = {(testing::bin_dir() / "evolver_node").string(), "evaluate",
                                   "--champion", champion.string(), "--domain",
                                   std::to_string(domain), "--trajectory-csv", csv.string(),
                                   "--start", "-0.2,0.3,-0.5"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  std::string out;
  EXPECT_EQ(testing::run_command(argv, out), 0) << out;
  const auto line = out.substr(out.find('{'));
  return {without_mode(line.substr(0, line.find('\n'))), testing::read_text(csv)};
}

// A society of real processes: the bridge and one ihu_node per device.
std::vector<std::unique_ptr<Child>> start_society(const ScratchDir& dir, const std::string& wiring,
                                                  int domain) {
  std::vector<std::unique_ptr<Child>> children;
  const std::string d = std::to_string(domain);
  children.push_back(std::make_unique<Child>(
      std::vector<std::string>{(testing::bin_dir() / "physics_node").string(), "--robot", "two_wheeled",
                               "--society", "0", "--wiring", wiring, "--domain", d},
      dir / ("bridge_" + wiring + ".log")));
  for (const char* device : {"left_ir", "right_ir", "left_wheel", "right_wheel"}) {
    children.push_back(std::make_unique<Child>(
        std::vector<std::string>{(testing::bin_dir() / "ihu_node").string(), "--robot", "two_wheeled",
                                 "--device", device, "--society", "0", "--wiring", wiring, "--domain", d},
        dir / ("ihu_" + wiring + "_" + device + ".log")));
  }
  return children;
}

TEST(SocietyEquivalenceTest, InProcessMeshAndRelayAgreeBitForBit) {
  ScratchDir dir("ihu_equivalence");
  const auto champion = write_random_champion(dir, 42);
  const int domain = testing::private_domain();

  const Episode reference = evaluate(champion, dir, "inprocess_relay", {"--inprocess", "--wiring", "relay"}, domain);
  // a champion that does not move would make every comparison trivially equal
  const auto distance_at = reference.json.find("\"distance_m\":");
  ASSERT_NE(distance_at, std::string::npos) << reference.json;
  EXPECT_GT(std::stod(reference.json.substr(distance_at + 13)), 0.05) << reference.json;

  const Episode inprocess_mesh = evaluate(champion, dir, "inprocess_mesh", {"--inprocess", "--wiring", "mesh"}, domain);
  EXPECT_EQ(inprocess_mesh.json, reference.json);
  EXPECT_EQ(inprocess_mesh.trajectory, reference.trajectory);

  for (const std::string wiring : {"relay", "mesh"}) {
    auto society = start_society(dir, wiring, domain);
    const Episode dds = evaluate(champion, dir, "dds_" + wiring, {}, domain);
    EXPECT_EQ(dds.json, reference.json) << wiring;
    EXPECT_EQ(dds.trajectory, reference.trajectory) << wiring;
    for (auto& child : society) EXPECT_EQ(child->stop(), 0) << wiring << " child " << child->pid();
  }
}

}  // namespace
}  // namespace ihu
