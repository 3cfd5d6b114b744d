#include "tasks/posture.hpp"

#include <gtest/gtest.h>

#include "robot.pb.h"

namespace ihu::tasks {
namespace {

std::vector<DeviceInfo> legged() {
  std::vector<DeviceInfo> d(3);
  d[0] = {"j", DeviceKind::kActuator, schema::Device::JOINT_POSITION, -1, 1, 0, 0.05};
  d[1] = {"paw_a", DeviceKind::kSensor, schema::Device::CONTACT, 0, 1, 1, 0};
  d[2] = {"paw_b", DeviceKind::kSensor, schema::Device::CONTACT, 0, 1, 1, 0};
  return d;
}

TickRecord tick(double z, int command, double paw_a, double paw_b) {
  TickRecord r;
  r.z_m = z;
  r.commands = {command, 0, 0};
  r.devices = {0, paw_a, paw_b};
  return r;
}

TEST(PostureTest, StandIsFinalHeightOverMovementsPlusOne) {
  auto stand = make_task(kStand, legged());
  stand->on_tick(tick(0.10, 1, 1, 1));
  stand->on_tick(tick(0.12, 0, 1, 1));
  stand->on_tick(tick(0.14, -1, 1, 1));
  EXPECT_DOUBLE_EQ(stand->finish().fitness, 0.14 / 3);
  auto still = make_task(kStand, legged());
  still->on_tick(tick(0.15, 0, 1, 1));
  EXPECT_DOUBLE_EQ(still->finish().fitness, 0.15);  // no movement: the full height
}

TEST(PostureTest, StandUpIsPawsDownTimesFinalHeight) {
  auto task = make_task(kStandUp, legged());
  task->on_tick(tick(0.05, 1, 0, 0));
  task->on_tick(tick(0.14, 0, 1, 0));
  const TaskOutcome out = task->finish();
  EXPECT_DOUBLE_EQ(out.fitness, 1 * 0.14);
  ASSERT_EQ(out.measurements.size(), 1u);
  EXPECT_EQ(out.measurements[0].value, 1);
  auto no_feet = legged();
  no_feet.resize(1);
  EXPECT_THROW(make_task(kStandUp, no_feet), std::invalid_argument);
}

}  // namespace
}  // namespace ihu::tasks
