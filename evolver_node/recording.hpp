#pragma once
// An episode's recording (evolver_node evaluate --record FILE.mcap; docs/recordings.md): every
// tick of a simulated episode as MCAP, JSON messages under Foxglove's published schemas where
// one fits, so Foxglove or Lichtblick shows a 3-D scene and plots with no set-up:
//   /tf            foxglove.FrameTransforms  every link's URDF frame in "world"
//   /scene         foxglove.SceneUpdate      once: the collision shapes, locked to their links,
//                                            and the floor and world boxes
//   /trunk_pose    foxglove.PoseInFrame      the base link's full 6-DoF pose
//   /base          ihu.BaseState             the same as x, y, z, roll, pitch, yaw (plots)
//   /joints        ihu.JointStates           per actuated joint: angle and target, rad or m
//   /contacts      ihu.Contacts              per contact switch: down or not
//   /accelerometer ihu.Accelerometer         per axis, m/s^2
//   /ihu_outputs   ihu.IhuOutputs            every IHU's output of the tick, in [0, 1]
//   /devices       ihu.DeviceReadings        every device's raw reading, device units
// Message times are the simulation's: tick t (from 0) at (t + 1) control periods, in ns. The
// file's metadata "episode" holds the robot, task, seed, ticks, control period and champion,
// "result" the episode's fitness, trajectory digest and measurements.
//
// The recorder is fed by a BridgeDriver's tick observer and its bridge's link_poses(); it
// builds the scene from the physics model, so only simulated bridges record.

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "evolver_node/mcap_writer.hpp"
#include "society/bridge.hpp"
#include "society/robot_description.hpp"

namespace ihu::physics {
class RobotModel;
}

namespace ihu::evolver {

class EpisodeRecorder {
 public:
  // Opens FILE.tmp (InputError naming --record if it cannot) and writes the schemas, channels,
  // the episode's metadata and the scene.
  EpisodeRecorder(const std::filesystem::path& file, const RobotDescription& robot,
                  const EpisodeStart& episode, const std::map<std::string, std::string>& about);
  ~EpisodeRecorder();

  // After each tick: what the bridge observed, the IHUs' outputs, every link's pose.
  void on_tick(const TickRecord& record, const std::vector<double>& outputs,
               const std::vector<LinkPose>& links);
  // Writes the result's metadata and closes the file into place (ticks recorded: ticks()).
  void finish(const EpisodeResult& result);
  uint32_t ticks() const { return ticks_; }

 private:
  void write_scene(uint64_t time_ns);

  const RobotDescription& robot_;
  std::shared_ptr<const physics::RobotModel> model_;
  double period_s_;
  McapWriter writer_;
  uint16_t tf_, scene_, trunk_, base_, joints_, contacts_, accelerometer_, outputs_, devices_;
  // per actuated joint: its actuator's and (if any) its angle sensor's device index
  struct JointDevices {
    std::string joint;
    int actuator = -1, sensor = -1;
  };
  std::vector<JointDevices> joints_of_;
  std::vector<int> contact_devices_, accelerometer_devices_;
  uint32_t ticks_ = 0;
};

}  // namespace ihu::evolver
