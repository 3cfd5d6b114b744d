#include "dds/ros2_state.hpp"

#include <cmath>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace ihu::dds {
namespace fdds = eprosima::fastdds::dds;

struct Ros2StatePublisher::Impl {
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::DataWriter* joints = nullptr;
  fdds::DataWriter* trunk = nullptr;
  // per joint with an angle sensor: its URDF name and the sensor's device index
  std::vector<std::string> joint_names;
  std::vector<std::size_t> joint_devices;
  sensor_msgs::msg::JointState joint_state;
  geometry_msgs::msg::PoseStamped pose;

  ~Impl() {
    if (participant == nullptr) return;
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
};

Ros2StatePublisher::Ros2StatePublisher(const DdsFabric& fabric, int domain, const RobotDescription& robot)
    : impl_(std::make_unique<Impl>()) {
  for (std::size_t i = 0; i < robot.devices.size(); ++i) {
    const schema::Device& d = robot.spec.device(static_cast<int>(i));
    if (d.type() != schema::Device::JOINT_ANGLE) continue;
    impl_->joint_names.push_back(d.joint());
    impl_->joint_devices.push_back(i);
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(fabric.participant_profile(), qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("--ros2: no participant profile '" + fabric.participant_profile() + "'");
  qos.name("ihu_bridge_" + robot.name);
  // what rmw_fastrtps puts there: ROS 2 tools read the participant as a ROS 2 context
  const std::string enclave = "enclave=/;";
  qos.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(enclave.begin(), enclave.end()));
  impl_->participant = factory->create_participant(static_cast<fdds::DomainId_t>(domain), qos);
  if (impl_->participant == nullptr)
    throw std::runtime_error("--ros2: cannot create a DDS participant on domain " + std::to_string(domain));
  fdds::TypeSupport joint_type(new sensor_msgs::msg::JointStatePubSubType());
  fdds::TypeSupport pose_type(new geometry_msgs::msg::PoseStampedPubSubType());
  joint_type.register_type(impl_->participant);
  pose_type.register_type(impl_->participant);
  // no partition: the default publisher QoS
  impl_->publisher = impl_->participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  wq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  wq.history().depth = 10;
  const auto writer = [&](const char* topic_name, const fdds::TypeSupport& type) {
    fdds::Topic* topic = impl_->participant->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::DataWriter* w = topic ? impl_->publisher->create_datawriter(topic, wq) : nullptr;
    if (w == nullptr) throw std::runtime_error(std::string("--ros2: cannot write ") + topic_name);
    return w;
  };
  impl_->joints = writer(kRos2JointStatesTopic, joint_type);
  impl_->trunk = writer(kRos2TrunkPoseTopic, pose_type);
  impl_->joint_state.name(impl_->joint_names);
  impl_->joint_state.position(std::vector<double>(impl_->joint_names.size(), 0.0));
  impl_->pose.header().frame_id("world");
}

Ros2StatePublisher::~Ros2StatePublisher() = default;

void Ros2StatePublisher::publish(const TickRecord& r) {
  const auto ns = static_cast<int64_t>(std::llround(r.time_s * 1e9));
  const auto sec = static_cast<int32_t>(ns / 1000000000);
  const auto nanosec = static_cast<uint32_t>(ns % 1000000000);
  sensor_msgs::msg::JointState& js = impl_->joint_state;
  js.header().stamp().sec(sec);
  js.header().stamp().nanosec(nanosec);
  for (std::size_t j = 0; j < impl_->joint_devices.size(); ++j) {
    const std::size_t d = impl_->joint_devices[j];
    js.position()[j] = d < r.devices.size() ? r.devices[d] : NAN;
  }
  impl_->joints->write(&js);

  geometry_msgs::msg::PoseStamped& p = impl_->pose;
  p.header().stamp().sec(sec);
  p.header().stamp().nanosec(nanosec);
  p.pose().position().x(r.x_m);
  p.pose().position().y(r.y_m);
  p.pose().position().z(r.z_m);
  // ZYX Euler (the record's) to a quaternion
  const double cr = std::cos(r.roll_rad / 2), sr = std::sin(r.roll_rad / 2);
  const double cp = std::cos(r.pitch_rad / 2), sp = std::sin(r.pitch_rad / 2);
  const double cy = std::cos(r.yaw_rad / 2), sy = std::sin(r.yaw_rad / 2);
  p.pose().orientation().w(cr * cp * cy + sr * sp * sy);
  p.pose().orientation().x(sr * cp * cy - cr * sp * sy);
  p.pose().orientation().y(cr * sp * cy + sr * cp * sy);
  p.pose().orientation().z(cr * cp * sy - sr * sp * cy);
  impl_->trunk->write(&p);
  ++published_;
}

}  // namespace ihu::dds
