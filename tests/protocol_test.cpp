// The tick protocol on the in-process bus with the real physics bridge: samples of another
// society, another evaluation or an old tick are dropped and counted, never used.

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>

#include "evolver_node/champion.hpp"
#include "evolver_node/composer.hpp"
#include "evolver_node/esp/rng.hpp"
#include "evolver_node/experiment.hpp"
#include "evolver_node/farm.hpp"
#include "test_support.hpp"

namespace ihu {
namespace {

struct Fixture {
  RobotDescription robot = load_robot(testing::source_dir() / "robots", "two_wheeled");
  evolver::EvaluationRequest request;

  Fixture() {
    const schema::Experiment e = evolver::load_experiment(
        testing::source_dir() / "experiments/two_wheeled_avoid.pbtxt", testing::source_dir() / "robots");
    const NetworkShape shape = evolver::network_shape(e, robot);
    esp::Rng rng(9);
    request.kind = shape.kind;
    request.hidden.assign(robot.devices.size(), shape.hidden);
    for (std::size_t d = 0; d < robot.devices.size(); ++d) {
      std::vector<double> w;
      for (int i = 0; i < shape.weight_count(); ++i) w.push_back(rng.uniform(-6, 6));
      request.weights.push_back(w);
    }
    request.episode = evolver::default_episode(e, robot);
    request.episode.ticks = 60;
  }
};

EpisodeResult run_once(const Fixture& f, Wiring wiring, bool inject) {
  InProcessBus bus;
  evolver::InProcessSociety society(bus, f.robot, wiring, 0);
  // a rogue on society 0's partition: at tick 10 it sends samples that must be dropped
  EndpointSpec spec;
  spec.name = "rogue";
  spec.society = 0;
  spec.hears = {Topic::kFrame};
  spec.says = {Topic::kFrame, Topic::kOutput};
  std::unique_ptr<Endpoint> rogue;
  rogue = bus.open(spec, [&](const Message& m) {
    const auto& frame = std::get<SensorFrame>(m);
    if (!inject || frame.tick != 10) return;
    SensorFrame foreign = frame;
    foreign.society = 7;                       // another society
    rogue->send(foreign);
    SensorFrame other_evaluation = frame;
    other_evaluation.evaluation += 1;          // another evaluation
    rogue->send(other_evaluation);
    SensorFrame old_tick = frame;
    old_tick.tick = 3;                         // an old tick
    rogue->send(old_tick);
    rogue->send(IhuOutput{0, frame.evaluation, 2, 3, 1.0});   // old tick, to the bridge
    rogue->send(IhuOutput{7, frame.evaluation, 10, 3, 1.0});  // another society
  });
  rogue->start();
  evolver::Farm farm(bus, {f.robot.name});
  farm.wait_for_societies(1);
  EpisodeResult r = farm.run({f.request}).front();
  if (inject) {
    uint64_t foreign = 0, stale = 0;
    for (const auto& u : society.units()) {
      foreign += u->counters().foreign;
      stale += u->counters().stale;
      EXPECT_EQ(u->counters().ticks, 60u);
    }
    const std::size_t n = society.units().size();
    const bool mesh = wiring == Wiring::kMesh;
    // the society-7 frame at every IHU (and in the mesh the society-7 output too)
    EXPECT_EQ(foreign, mesh ? 2 * n : n);
    // the other-evaluation and old-tick frames at every IHU (and in the mesh the old output,
    // at every IHU but the one it claims to come from)
    EXPECT_EQ(stale, mesh ? 2 * n + n - 1 : 2 * n);
    EXPECT_EQ(society.driver().ignored_samples(), 2u);
  }
  return r;
}

TEST(ProtocolTest, ForeignStaleAndOldSamplesAreCountedNeverUsed) {
  Fixture f;
  for (Wiring w : {Wiring::kRelay, Wiring::kMesh}) {
    const EpisodeResult clean = run_once(f, w, false);
    const EpisodeResult disturbed = run_once(f, w, true);
    EXPECT_EQ(clean.ignored_samples, 0u);
    EXPECT_EQ(disturbed.ignored_samples, 2u);
    EXPECT_EQ(disturbed.fitness, clean.fitness);
    EXPECT_EQ(disturbed.trajectory, clean.trajectory);
    EXPECT_EQ(disturbed.trajectory_digest, clean.trajectory_digest);
  }
}

// A damaged or stray request is refused by the bridge (a failed result) before it acts on it:
// it neither allocates a huge trajectory nor wedges in a huge step.
TEST(ProtocolTest, AnEpisodeRequestBeyondTheLimitsIsAnsweredAsFailedAndTheBridgeGoesOn) {
  Fixture f;
  InProcessBus bus;
  evolver::InProcessSociety society(bus, f.robot, Wiring::kRelay, 0);
  evolver::Farm farm(bus, {f.robot.name});
  farm.wait_for_societies(1);
  struct Bad {
    const char* what;
    std::function<void(EpisodeStart&)> damage;
  };
  const Bad bad[] = {
      {"ticks", [](EpisodeStart& s) { s.ticks = 4294967295u; }},  // 137 GB of trajectory
      {"substeps", [](EpisodeStart& s) { s.substeps = 2000000000; }},
      {"solver iterations", [](EpisodeStart& s) { s.physics.solver_iterations = 0; }},
      {"solver residual threshold",
       [](EpisodeStart& s) { s.physics.solver_residual_threshold = std::numeric_limits<double>::quiet_NaN(); }},
      {"contact ERP", [](EpisodeStart& s) { s.physics.contact_erp = 1.5; }},
      {"collision margin", [](EpisodeStart& s) { s.physics.collision_margin_m = -0.001; }},
      {"pose blend", [](EpisodeStart& s) { s.blend = std::numeric_limits<double>::infinity(); }},
      {"control period",
       [](EpisodeStart& s) { s.control_period_s = std::numeric_limits<double>::infinity(); }},
      {"start position", [](EpisodeStart& s) {
         s.place = true;
         s.x_m = std::numeric_limits<double>::quiet_NaN();
       }}};
  for (const Bad& b : bad) {
    evolver::EvaluationRequest request = f.request;
    b.damage(request.episode);
    try {
      farm.run({request});
      ADD_FAILURE() << b.what << ": the bridge ran it";
    } catch (const std::runtime_error& e) {  // the farm reports a failed episode so
      EXPECT_NE(std::string(e.what()).find("episode failed: episode " + std::string(b.what)),
                std::string::npos)
          << e.what();
    }
  }
  const EpisodeResult good = farm.run({f.request}).front();
  EXPECT_TRUE(good.ok) << good.error;
  EXPECT_EQ(good.ticks, 60u);
}

// The episode's physics settings reach the bridge's world: the same settings give the same
// trajectory, other solver settings another.
TEST(ProtocolTest, TheEpisodesPhysicsSettingsReachTheWorld) {
  Fixture f;
  InProcessBus bus;
  evolver::InProcessSociety society(bus, f.robot, Wiring::kRelay, 0);
  evolver::Farm farm(bus, {f.robot.name});
  farm.wait_for_societies(1);
  evolver::EvaluationRequest fewer = f.request;
  fewer.episode.physics.solver_iterations = 2;
  fewer.episode.physics.contact_erp = 0.8;
  const auto results = farm.run({f.request, fewer, f.request, fewer});
  ASSERT_EQ(results.size(), 4u);
  EXPECT_EQ(results[0].trajectory_digest, results[2].trajectory_digest);
  EXPECT_EQ(results[1].trajectory_digest, results[3].trajectory_digest);
  EXPECT_NE(results[0].trajectory_digest, results[1].trajectory_digest);
}

TEST(ProtocolTest, AChromosomeOfTheWrongShapeIsRejected) {
  Fixture f;
  InProcessBus bus;
  evolver::InProcessSociety society(bus, f.robot, Wiring::kRelay, 0);
  EndpointSpec spec{"evolver", 0, {}, {Topic::kChromosome}, "", ""};
  auto endpoint = bus.open(spec, [](const Message&) {});
  endpoint->start();
  ChromosomePush push{0, 5, 1, NetworkKind::kFeedForward, 8, std::vector<double>(47, 0.0)};
  endpoint->send(push);
  bus.spin_until([] { return false; }, std::chrono::milliseconds(0));
  EXPECT_EQ(society.units()[1]->counters().rejected, 1u);
  EXPECT_EQ(society.units()[1]->evaluation(), 0u);
  // more hidden units than ESP makes, and a kind that does not exist: rejected before any
  // weight count is computed from them
  endpoint->send(
      ChromosomePush{0, 6, 1, NetworkKind::kRecurrent, 65535, std::vector<double>(48, 0.0)});
  endpoint->send(
      ChromosomePush{0, 7, 1, static_cast<NetworkKind>(7), 8, std::vector<double>(48, 0.0)});
  bus.spin_until([] { return false; }, std::chrono::milliseconds(0));
  EXPECT_EQ(society.units()[1]->counters().rejected, 3u);
  EXPECT_EQ(society.units()[1]->evaluation(), 0u);
}

}  // namespace
}  // namespace ihu

namespace ihu {
namespace {

// Runs one episode by hand (no farm), losing the samples `drop` picks; when the bus falls
// idle the bridge's stall timer fires, as the physics node's loop would fire it.
EpisodeResult run_lossy(const Fixture& f, Wiring wiring,
                        std::function<bool(const Message&, const std::string&)> drop,
                        uint64_t* resent_frames) {
  InProcessBus bus;
  evolver::InProcessSociety society(bus, f.robot, wiring, 0);
  std::optional<EpisodeResult> result;
  EndpointSpec spec{
      "evolver", 0, {Topic::kEpisodeResult}, {Topic::kChromosome, Topic::kEpisodeStart}, "", ""};
  auto evolver = bus.open(spec, [&](const Message& m) { result = std::get<EpisodeResult>(m); });
  evolver->start();
  bus.spin_until([] { return false; }, std::chrono::milliseconds(0));  // start-up
  bus.set_drop(std::move(drop));
  for (std::size_t d = 0; d < f.request.weights.size(); ++d) {
    evolver->send(ChromosomePush{0, 77, static_cast<uint16_t>(d), f.request.kind, f.request.hidden[d],
                                 f.request.weights[d]});
  }
  EpisodeStart start = f.request.episode;
  start.evaluation = 77;
  evolver->send(start);
  auto clock = std::chrono::steady_clock::now();
  for (int stalls = 0; !result && stalls < 100; ++stalls) {
    bus.spin_until([&] { return result.has_value(); }, std::chrono::milliseconds(0));
    clock += std::chrono::seconds(1);
    society.driver().on_idle(clock);
  }
  *resent_frames = society.driver().resent_frames();
  EXPECT_TRUE(result.has_value());
  return result.value_or(EpisodeResult{});
}

TEST(ProtocolTest, LostSamplesAreRecoveredByRepeatingTheTick) {
  Fixture f;
  for (Wiring w : {Wiring::kRelay, Wiring::kMesh}) {
    uint64_t resent = 0;
    const EpisodeResult clean = run_lossy(f, w, nullptr, &resent);
    EXPECT_EQ(resent, 0u);
    // lose: an output to the bridge, a frame to one IHU, and (mesh) an output to one peer
    // (only the first copy: a repeat gets through)
    int lost = 0;
    std::set<int> done;
    const EpisodeResult lossy = run_lossy(
        f, w,
        [&](const Message& m, const std::string& to) {
          const auto* o = std::get_if<IhuOutput>(&m);
          const auto* fr = std::get_if<SensorFrame>(&m);
          int which = 0;
          if (o && o->tick == 7 && o->device == 2 && to.rfind("bridge", 0) == 0) which = 1;
          if (fr && fr->tick == 12 && to == "ihu:right_ir") which = 2;
          if (o && o->tick == 20 && o->device == 0 && to == "ihu:right_wheel") which = 3;
          if (which == 0 || !done.insert(which).second) return false;
          ++lost;
          return true;
        },
        &resent);
    EXPECT_EQ(lost, w == Wiring::kMesh ? 3 : 2);
    EXPECT_EQ(resent, static_cast<uint64_t>(lost));
    EXPECT_EQ(lossy.fitness, clean.fitness);
    EXPECT_EQ(lossy.trajectory, clean.trajectory);
    EXPECT_EQ(lossy.trajectory_digest, clean.trajectory_digest);
  }
}

}  // namespace
}  // namespace ihu
