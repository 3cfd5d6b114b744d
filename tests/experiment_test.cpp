#include "evolver_node/experiment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "evolver_node/checkpoint.hpp"
#include "society/input_error.hpp"
#include "test_support.hpp"

namespace ihu::evolver {
namespace {

struct Loaded {
  RobotDescription robot = load_robot(testing::source_dir() / "robots", "two_wheeled");
  schema::Experiment experiment =
      load_experiment(testing::source_dir() / "experiments/two_wheeled_avoid.pbtxt",
                      testing::source_dir() / "robots");
};

TEST(ExperimentTest, DefaultsAreTheIssuesTableOne) {
  schema::Experiment e;
  EXPECT_EQ(e.esp().hidden_units(), 8);
  EXPECT_EQ(e.esp().subpopulation_size(), 40);
  EXPECT_DOUBLE_EQ(e.esp().mutation_rate(), 0.4);
  EXPECT_EQ(e.esp().stagnation(), 20);
  EXPECT_EQ(e.esp().trials_per_neuron(), 10);
}

TEST(ExperimentTest, EveryShippedExperimentLoads) {
  int loaded = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(testing::source_dir() / "experiments")) {
    if (entry.path().extension() != ".pbtxt") continue;
    EXPECT_NO_THROW(load_experiment(entry.path(), testing::source_dir() / "robots"))
        << entry.path();
    ++loaded;
  }
  EXPECT_GE(loaded, 7);
}

TEST(ExperimentTest, TicksAndShapeFollowTheConfig) {
  Loaded l;
  EXPECT_EQ(episode_ticks(l.experiment), 300u);  // 15 s at 50 ms
  const NetworkShape shape = network_shape(l.experiment, l.robot);
  EXPECT_EQ(shape.inputs, 4);
  EXPECT_EQ(shape.hidden, 8);
}

TEST(ExperimentTest, RandomStartsAreSeededPerGenerationAndClearOfBoxes) {
  Loaded l;
  l.experiment.mutable_task()->set_random_starts(20);
  const auto a = generation_starts(l.experiment, l.robot, 3);
  const auto b = generation_starts(l.experiment, l.robot, 3);
  const auto c = generation_starts(l.experiment, l.robot, 4);
  ASSERT_EQ(a.size(), 22u);  // two configured starts first
  EXPECT_EQ(a[0].pose, "start");
  EXPECT_EQ(a[1].pose, "start_b");
  bool differs = false;
  for (std::size_t i = 2; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x_m, b[i].x_m);
    EXPECT_EQ(a[i].yaw_rad, b[i].yaw_rad);
    differs = differs || a[i].x_m != c[i].x_m;
    EXPECT_TRUE(a[i].place);
    // inside the walls, and 0.1 m from every box
    EXPECT_LT(std::fabs(a[i].x_m), 0.5 - 0.1 + 1e-9);
    EXPECT_LT(std::fabs(a[i].y_m), 0.5 - 0.1 + 1e-9);
    for (const auto& box : l.robot.spec.world().box()) {
      const bool inside = std::fabs(a[i].x_m - box.centre_m().x()) < box.size_m().x() / 2 &&
                          std::fabs(a[i].y_m - box.centre_m().y()) < box.size_m().y() / 2;
      EXPECT_FALSE(inside) << box.name();
    }
  }
  EXPECT_TRUE(differs);

  // no clearance asked for: still never inside a box (the world's bounding box is the walls'
  // outer edge, so a draw inside a wall is likely among 200)
  l.experiment.mutable_task()->set_start_clearance_m(0);
  l.experiment.mutable_task()->set_random_starts(200);
  for (const EpisodeStart& s : generation_starts(l.experiment, l.robot, 0)) {
    if (!s.place) continue;
    for (const auto& box : l.robot.spec.world().box()) {
      const double cs = std::cos(box.yaw_rad()), sn = std::sin(box.yaw_rad());
      const double dx = s.x_m - box.centre_m().x(), dy = s.y_m - box.centre_m().y();
      const bool inside = std::fabs(cs * dx + sn * dy) < box.size_m().x() / 2 &&
                          std::fabs(-sn * dx + cs * dy) < box.size_m().y() / 2;
      EXPECT_FALSE(inside) << box.name() << " " << s.x_m << "," << s.y_m;
    }
  }
  // a clearance no start can keep: refused when the experiment is loaded, naming the file
  l.experiment.mutable_task()->set_start_clearance_m(0.6);
  try {
    validate_experiment(l.experiment, l.robot, "x.pbtxt");
    ADD_FAILURE() << "accepted a clearance no start can keep";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "x.pbtxt: task.start_clearance_m: no free start found in the world of robot "
              "two_wheeled (value '0.6')");
  }
}

TEST(ExperimentTest, OutOfRangeFieldsAreNamed) {
  Loaded l;
  l.experiment.mutable_esp()->set_subpopulation_size(7);
  try {
    validate_experiment(l.experiment, l.robot, "x.pbtxt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("esp.subpopulation_size"), std::string::npos) << e.what();
  }
  Loaded m;
  m.experiment.mutable_task()->set_name("juggling");
  EXPECT_THROW(validate_experiment(m.experiment, m.robot, "x.pbtxt"), InputError);
}

TEST(ExperimentTest, RuleSwitchesTurnTheWalkRulesOnInTheirOrder) {
  const auto robots = testing::source_dir() / "robots";
  const schema::Experiment e = load_experiment(testing::source_dir() / "experiments/aibo_walk.pbtxt", robots);
  ASSERT_EQ(e.task().rule_switch_size(), 3);
  EXPECT_EQ(rules_on(e, 0), 0b0001u);  // rule 1 from the start
  EXPECT_EQ(rules_on(e, 1), 0b0011u);
  EXPECT_EQ(rules_on(e, 3), 0b1111u);
  EXPECT_EQ(rules_text(rules_on(e, 2)), "1,2,3");
  EXPECT_EQ(rules_text(0), "none");
  EXPECT_EQ(episode_starts(e, load_robot(robots, "aibo_ers7")).front().rules, 1u);
  // after_generations counts from the previous switch; at_fitness on the best-ever
  std::string why;
  EXPECT_FALSE(rule_switch_due(e, 0, 4, true, 1.0, why));
  EXPECT_TRUE(rule_switch_due(e, 0, 5, true, 0.0, why));
  EXPECT_EQ(why, "5 generations since the start");
  EXPECT_FALSE(rule_switch_due(e, 3, 100, true, 1.0, why));  // none left
  schema::Experiment f = e;
  f.mutable_task()->mutable_rule_switch(1)->clear_after_generations();
  f.mutable_task()->mutable_rule_switch(1)->set_at_fitness(0.02);
  EXPECT_FALSE(rule_switch_due(f, 1, 50, true, 0.0199, why));
  EXPECT_FALSE(rule_switch_due(f, 1, 50, false, 0.5, why));  // no best yet
  EXPECT_TRUE(rule_switch_due(f, 1, 1, true, 0.02, why));
  EXPECT_EQ(why, "best fitness 0.02 reached 0.02");
  // a task without rules: nothing on, nothing to switch
  EXPECT_EQ(rules_on(Loaded{}.experiment, 0), 0u);
}

TEST(ExperimentTest, NetworksLargerThanAChromosomeMessageAreRefused) {
  const auto robots = testing::source_dir() / "robots";
  RobotDescription big = load_robot(robots, "aibo_ers7");
  while (big.devices.size() < 64) big.devices.push_back(big.devices.back());  // 64 inputs
  schema::Experiment e =
      load_experiment(testing::source_dir() / "experiments/aibo_walk.pbtxt", robots);
  e.mutable_esp()->set_max_hidden_units(64);  // recurrent: 64 x (64 + 1 + 64 + 1) = 8320 weights
  try {
    validate_experiment(e, big, "x.pbtxt");
    ADD_FAILURE() << "accepted networks of 8320 weights";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              "x.pbtxt: esp.max_hidden_units: networks of 8320 weights exceed the 8192 a "
              "chromosome message "
              "carries (value '64')");
  }
  e.mutable_esp()->set_max_hidden_units(62);  // 62 x 128 = 7936
  EXPECT_NO_THROW(validate_experiment(e, big, "x.pbtxt"));
}

TEST(ExperimentTest, BadRuleSwitchesAreNamed) {
  const auto robots = testing::source_dir() / "robots";
  const RobotDescription aibo = load_robot(robots, "aibo_ers7");
  const schema::Experiment walk = load_experiment(testing::source_dir() / "experiments/aibo_walk.pbtxt", robots);
  const auto message = [&](const schema::Experiment& e, const RobotDescription& robot) {
    try {
      validate_experiment(e, robot, "x.pbtxt");
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  schema::Experiment e = walk;
  e.mutable_task()->mutable_rule_switch(2)->set_rule(5);
  EXPECT_NE(message(e, aibo).find("task.rule_switch[2].rule"), std::string::npos) << message(e, aibo);
  e = walk;
  e.mutable_task()->mutable_rule_switch(2)->set_rule(2);
  EXPECT_NE(message(e, aibo).find("switched on twice"), std::string::npos) << message(e, aibo);
  e = walk;
  e.mutable_task()->mutable_rule_switch(0)->clear_after_generations();
  EXPECT_NE(message(e, aibo).find("needs after_generations or at_fitness"), std::string::npos) << message(e, aibo);
  e = walk;
  e.mutable_task()->mutable_rule_switch(0)->set_after_generations(0);
  EXPECT_NE(message(e, aibo).find("task.rule_switch[0].after_generations"), std::string::npos);
  Loaded l;
  l.experiment.mutable_task()->add_rule_switch()->set_rule(1);
  EXPECT_NE(message(l.experiment, l.robot).find("has no rules to switch"), std::string::npos)
      << message(l.experiment, l.robot);
  // the contact debounce: 1..100 ticks, and only for a task that judges contacts
  e = walk;
  e.mutable_task()->set_contact_debounce_ticks(0);
  EXPECT_NE(message(e, aibo).find("task.contact_debounce_ticks"), std::string::npos)
      << message(e, aibo);
  e.mutable_task()->set_contact_debounce_ticks(2);
  EXPECT_EQ(message(e, aibo), "accepted");
  EXPECT_EQ(episode_starts(e, aibo).at(0).contact_debounce_ticks, 2u);
  EXPECT_EQ(episode_starts(walk, aibo).at(0).contact_debounce_ticks, 1u);
  Loaded still;
  still.experiment.mutable_task()->set_contact_debounce_ticks(2);
  EXPECT_NE(message(still.experiment, still.robot).find("judges no contacts"), std::string::npos)
      << message(still.experiment, still.robot);
  // the walk on a robot without gait roles
  Loaded two;
  schema::Experiment w = two.experiment;
  w.mutable_task()->set_name("walk");
  EXPECT_NE(message(w, two.robot).find("walk needs devices with role SWING_ANGLE"), std::string::npos)
      << message(w, two.robot);
}

TEST(ExperimentTest, CheckpointsKeepTheEspPhases) {
  esp::EspParams p;
  p.hidden_units = 3;
  p.subpopulation_size = 12;
  p.stagnation = 2;
  p.phases = true;
  esp::Esp e(p, 1, esp::NeuronLayout{3, true, 1}, 4);
  for (int g = 0; g < 9; ++g) e.tell(std::vector<double>(e.trials().size(), e.lesion_generation() ? 0.5 : 1.0));
  const esp::EspState before = e.state();
  ASSERT_TRUE(before.has_centre);
  ASSERT_FALSE(before.phase_neurons.empty());
  schema::Checkpoint c;
  store_esp_state(before, c);
  const esp::EspState after = load_esp_state(c);
  EXPECT_EQ(after.phase_has_best, before.phase_has_best);
  EXPECT_EQ(after.phase_best_fitness, before.phase_best_fitness);
  EXPECT_EQ(after.phase_gain, before.phase_gain);
  EXPECT_EQ(after.has_centre, before.has_centre);
  EXPECT_EQ(after.phase_neurons, before.phase_neurons);
  EXPECT_EQ(after.centre_neurons, before.centre_neurons);
  // a run without phases writes none of it
  schema::Checkpoint plain;
  store_esp_state(esp::Esp(esp::EspParams{}, 1, 3, 4).state(), plain);
  EXPECT_FALSE(plain.has_phase_has_best());
  EXPECT_EQ(plain.centre_neuron_size(), 0);
}

}  // namespace
}  // namespace ihu::evolver
