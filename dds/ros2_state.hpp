#pragma once
// ROS 2 naming (physics_node --ros2, society.sh --ros2): a bridge also publishes the robot's
// state under ROS 2's conventions, so ROS 2 tools (ros2 topic echo, RViz, PlotJuggler) see a
// running society with no bridge of their own:
//   rt/joint_states  sensor_msgs/msg/JointState   every joint with an angle sensor: its angle
//                                                 after the tick (rad), in device order
//   rt/trunk_pose    geometry_msgs/msg/PoseStamped the base link in frame "world"
// after every tick, stamped with the bridge's episode time at the tick's end (simulated time
// for a simulation: a ROS 2 node reading it should run on that clock). ROS 2's names throughout: the
// "rt/" topic prefix, the types' DDS names from fastddsgen -typeros2
// (sensor_msgs::msg::dds_::JointState_), no partition, and ROS 2's default QoS (reliable,
// volatile, keep last 10). The participant is its own, in the society's domain and on the
// society's transports (its fabric's participant profile: loopback and shared memory, or the
// LAN's), with ROS 2's "enclave=/;" user data; the society's topics (idl/society.idl) are
// unchanged.

#include <memory>
#include <string>
#include <vector>

#include "dds/dds_fabric.hpp"
#include "society/bridge.hpp"
#include "society/robot_description.hpp"

namespace ihu::dds {

inline constexpr const char* kRos2JointStatesTopic = "rt/joint_states";
inline constexpr const char* kRos2TrunkPoseTopic = "rt/trunk_pose";

class Ros2StatePublisher {
 public:
  // `fabric`: the society's, whose XML profiles are loaded. Throws std::runtime_error if the
  // participant or a writer cannot be made.
  Ros2StatePublisher(const DdsFabric& fabric, int domain, const RobotDescription& robot);
  ~Ros2StatePublisher();
  Ros2StatePublisher(const Ros2StatePublisher&) = delete;
  Ros2StatePublisher& operator=(const Ros2StatePublisher&) = delete;

  // After a tick: what the bridge observed.
  void publish(const TickRecord& record);
  uint64_t published() const { return published_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  uint64_t published_ = 0;
};

}  // namespace ihu::dds
