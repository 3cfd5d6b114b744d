#include "tasks/obstacle_avoidance.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "robot.pb.h"
#include "tasks/task.hpp"

namespace ihu::tasks {
namespace {

std::vector<DeviceInfo> wheeled() {
  std::vector<DeviceInfo> d(4);
  d[0] = {"left_ir", DeviceKind::kSensor, schema::Device::PROXIMITY, 0, 1, 0.05, 0};
  d[1] = {"right_ir", DeviceKind::kSensor, schema::Device::PROXIMITY, 0, 1, 0.05, 0};
  d[2] = {"left_wheel", DeviceKind::kActuator, schema::Device::JOINT_VELOCITY, -10, 10, 0, 10};
  d[3] = {"right_wheel", DeviceKind::kActuator, schema::Device::JOINT_VELOCITY, -10, 10, 0, 10};
  return d;
}

TickRecord tick(double left_ir, double right_ir, double left, double right, bool touched = false) {
  TickRecord r;
  r.devices = {left_ir, right_ir, left, right};
  r.touched_obstacle = touched;
  return r;
}

TEST(ObstacleAvoidanceTest, PhiRewardsFastStraightAndClear) {
  EXPECT_DOUBLE_EQ(ObstacleAvoidance::phi(10, 10, 10, 0), 1.0);
  EXPECT_DOUBLE_EQ(ObstacleAvoidance::phi(-10, -10, 10, 0), 0.0);   // reversing is blind
  EXPECT_DOUBLE_EQ(ObstacleAvoidance::phi(-10, 0, 10, 0), 0.0);
  EXPECT_DOUBLE_EQ(ObstacleAvoidance::phi(10, -10, 10, 0), 0.0);    // spinning in place
  EXPECT_DOUBLE_EQ(ObstacleAvoidance::phi(0, 0, 10, 0), 0.0);       // standing still
  EXPECT_DOUBLE_EQ(ObstacleAvoidance::phi(10, 0, 10, 0), 0.5 * (1 - std::sqrt(0.5)));
  EXPECT_DOUBLE_EQ(ObstacleAvoidance::phi(10, 10, 10, 0.25), 0.75);
}

TEST(ObstacleAvoidanceTest, FitnessIsTheMeanOverTicksAndATouchReadsAsOne) {
  auto task = make_task(kObstacleAvoidance, wheeled());
  task->on_tick(tick(0, 0, 10, 10));           // 1
  task->on_tick(tick(0.5, 0.2, 10, 10));       // 0.5: the highest reading counts
  task->on_tick(tick(0, 0, 10, 10, true));     // 0: touching
  task->on_tick(tick(0, 0, 10, 0));            // 0.5 * (1 - sqrt(0.5))
  EXPECT_DOUBLE_EQ(task->finish().fitness, (1 + 0.5 + 0 + 0.5 * (1 - std::sqrt(0.5))) / 4);
}

TEST(ObstacleAvoidanceTest, NeedsTwoWheelsAndAProximitySensor) {
  auto devices = wheeled();
  devices.pop_back();
  EXPECT_THROW(make_task(kObstacleAvoidance, devices), std::invalid_argument);
  EXPECT_THROW(make_task("juggling", wheeled()), std::invalid_argument);
  // the normalisation needs one speed range, symmetric: one wheel or both off it
  for (auto [min, max] : {std::pair{-10.0, 12.0}, std::pair{0.0, 10.0}}) {
    auto asymmetric = wheeled();
    asymmetric[3].min = min;
    asymmetric[3].max = max;
    EXPECT_THROW(make_task(kObstacleAvoidance, asymmetric), std::invalid_argument)
        << min << " " << max;
    asymmetric[2].min = min;
    asymmetric[2].max = max;
    EXPECT_THROW(make_task(kObstacleAvoidance, asymmetric), std::invalid_argument)
        << "both " << min << " " << max;
  }
}

}  // namespace
}  // namespace ihu::tasks
