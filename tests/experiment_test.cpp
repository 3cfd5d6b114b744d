#include "evolver_node/experiment.hpp"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace ihu::evolver
