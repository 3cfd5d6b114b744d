#pragma once
// A robot as the society sees it: robots/NAME/robot.pbtxt (devices, poses, world) plus the
// URDF text it names. Loading validates everything and throws InputError naming the file,
// field and value; nothing downstream needs to re-check.

#include <filesystem>
#include <string>
#include <vector>

#include "robot.pb.h"

namespace ihu {

enum class DeviceKind : int { kSensor = 1, kActuator = 2 };

// One IHU's device, as the manifest carries it.
struct DeviceInfo {
  std::string name;
  DeviceKind kind = DeviceKind::kSensor;
  int type = 0;              // schema::Device::Type
  double min = 0;            // device units
  double max = 1;
  double resolution = 0;     // sensors: quantisation step
  double command_step = 0;   // actuators: target change per command
  int role = 0;              // schema::Device::Role
};

struct RobotDescription {
  std::string name;
  std::filesystem::path directory;   // robots/NAME
  std::filesystem::path spec_file;   // robots/NAME/robot.pbtxt
  std::filesystem::path urdf_file;
  std::string urdf_xml;
  schema::Robot spec;                // validated
  std::vector<DeviceInfo> devices;   // in spec order = IHU index order

  // Index of the named device, or -1.
  int device_index(const std::string& name) const;
  // spec.default_pose, else the first pose.
  const std::string& default_pose_name() const {
    return spec.has_default_pose() ? spec.default_pose() : spec.pose(0).name();
  }
  // The named pose; throws InputError if absent.
  const schema::Pose& pose(const std::string& name) const;
};

// The device index of the CONTACT sensor on a link below URDF joint `joint` (the paw at the end
// of the leg the joint moves), or -1 if none is or the joint is unknown; the first such sensor
// in device order if several are.
int contact_below_joint(const RobotDescription& robot, const std::string& joint);

// The largest change of device `index`'s target in one tick: its command step, no more than
// the robot's safety.max_step_rad.
double max_target_step(const RobotDescription& robot, std::size_t index);

// The folder robots/NAME under `robots_root`; throws InputError for an unknown robot.
std::filesystem::path robot_directory(const std::filesystem::path& robots_root,
                                      const std::string& name);

// Loads and validates robots_root/NAME/robot.pbtxt and its URDF (checked with urdfdom).
RobotDescription load_robot(const std::filesystem::path& robots_root, const std::string& name);

// Default robots root: $IHU_ROBOTS_DIR, else <source dir>/robots baked in at build time.
std::filesystem::path default_robots_root();

}  // namespace ihu
