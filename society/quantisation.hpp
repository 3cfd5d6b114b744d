#pragma once
// The paper's quantisation: a sensor reading (and a sensor IHU's output) is rounded to the
// device's resolution; an actuator IHU's output becomes one of three commands.
// Network-side values are normalised to [0, 1] over the device range.

#include <cmath>

#include "society/robot_description.hpp"

namespace ihu {

// Number of quantisation steps of a sensor over its range (levels = steps + 1).
inline int sensor_steps(const DeviceInfo& device) {
  const double steps = std::round((device.max - device.min) / device.resolution);
  return steps < 1 ? 1 : static_cast<int>(steps);
}

// Raw reading in device units -> quantised, normalised value in [0, 1].
inline double quantise_sensor(const DeviceInfo& device, double raw) {
  const double clamped = std::fmin(std::fmax(raw, device.min), device.max);
  const double steps = sensor_steps(device);
  return std::round((clamped - device.min) / (device.max - device.min) * steps) / steps;
}

// A sensor IHU's network output in [0, 1] -> the same levels as its sensor.
inline double quantise_sensor_output(const DeviceInfo& device, double output) {
  const double steps = sensor_steps(device);
  return std::round(std::fmin(std::fmax(output, 0.0), 1.0) * steps) / steps;
}

// The three actuator commands, and the level an actuator IHU reports for each.
enum class Command : int { kStepDown = -1, kHold = 0, kStepUp = 1 };

inline Command actuator_command(double output) {
  if (output < 1.0 / 3.0) return Command::kStepDown;
  if (output > 2.0 / 3.0) return Command::kStepUp;
  return Command::kHold;
}

inline double command_level(Command c) { return 0.5 * (static_cast<int>(c) + 1); }

// Level (0, 0.5, 1) as published -> command.
inline Command command_of_level(double level) {
  if (level < 0.25) return Command::kStepDown;
  if (level > 0.75) return Command::kStepUp;
  return Command::kHold;
}

// What an IHU publishes for its raw network output.
inline double quantise_output(const DeviceInfo& device, double output) {
  return device.kind == DeviceKind::kActuator ? command_level(actuator_command(output))
                                              : quantise_sensor_output(device, output);
}

}  // namespace ihu
