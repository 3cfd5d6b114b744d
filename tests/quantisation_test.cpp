#include "society/quantisation.hpp"

#include <gtest/gtest.h>

namespace ihu {
namespace {

DeviceInfo joint_sensor() {
  DeviceInfo d;
  d.kind = DeviceKind::kSensor;
  d.min = -1.0;
  d.max = 1.0;
  d.resolution = 0.5;  // 4 steps, 5 levels
  return d;
}

TEST(QuantisationTest, SensorReadingsRoundToTheResolution) {
  const DeviceInfo d = joint_sensor();
  EXPECT_EQ(sensor_steps(d), 4);
  EXPECT_DOUBLE_EQ(quantise_sensor(d, -1.0), 0.0);
  EXPECT_DOUBLE_EQ(quantise_sensor(d, -0.3), 0.25);   // rounds to -0.5
  EXPECT_DOUBLE_EQ(quantise_sensor(d, 0.2), 0.5);     // rounds to 0
  EXPECT_DOUBLE_EQ(quantise_sensor(d, 0.8), 1.0);     // rounds to 1
  EXPECT_DOUBLE_EQ(quantise_sensor(d, 7.0), 1.0);     // clamped
  EXPECT_DOUBLE_EQ(quantise_sensor(d, -7.0), 0.0);
}

TEST(QuantisationTest, SensorOutputsUseTheSameLevels) {
  const DeviceInfo d = joint_sensor();
  EXPECT_DOUBLE_EQ(quantise_output(d, 0.13), 0.25);
  EXPECT_DOUBLE_EQ(quantise_output(d, 0.12), 0.0);
  EXPECT_DOUBLE_EQ(quantise_output(d, 0.99), 1.0);
}

TEST(QuantisationTest, OneDegreeResolutionHasOneLevelPerDegree) {
  DeviceInfo d = joint_sensor();
  d.min = -2.0;
  d.max = 2.0;
  d.resolution = 3.14159265358979323846 / 180;
  EXPECT_EQ(sensor_steps(d), 229);  // 4 rad / 1 degree = 229.18 -> 229
}

TEST(QuantisationTest, ActuatorOutputsBecomeThreeCommands) {
  DeviceInfo d;
  d.kind = DeviceKind::kActuator;
  EXPECT_EQ(actuator_command(0.1), Command::kStepDown);
  EXPECT_EQ(actuator_command(0.5), Command::kHold);
  EXPECT_EQ(actuator_command(0.9), Command::kStepUp);
  EXPECT_DOUBLE_EQ(quantise_output(d, 0.1), 0.0);
  EXPECT_DOUBLE_EQ(quantise_output(d, 0.5), 0.5);
  EXPECT_DOUBLE_EQ(quantise_output(d, 0.9), 1.0);
  // the published level maps back to the command it came from
  for (double o : {0.05, 0.4, 0.6, 0.95}) {
    EXPECT_EQ(command_of_level(quantise_output(d, o)), actuator_command(o));
  }
}

}  // namespace
}  // namespace ihu
