// ROS 2 naming (physics_node --ros2, dds/ros2_state.hpp): a plain Fast DDS subscriber that uses
// exactly ROS 2's names (the rt/ topics, the -typeros2 type names, no partition, ROS 2's
// default QoS) hears a running Aibo society's joint states and trunk pose, tick by tick, and
// the last of each is the episode's end.

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <regex>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "tests/test_support.hpp"

namespace ihu {
namespace {
namespace fdds = eprosima::fastdds::dds;

// every sample of one topic; the last one kept
template <class T>
class Collector : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    T sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      last_ = sample;
      ++count_;
    }
  }
  int count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }
  T last() {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_;
  }

 private:
  std::mutex mutex_;
  int count_ = 0;
  T last_;
};

TEST(Ros2NamingTest, APlainSubscriberWithRos2NamesHearsTheSocietysJointStatesAndTrunkPose) {
  testing::ScratchDir dir("ihu_ros2");
  const int domain = testing::private_domain();

  // the subscriber: nothing of the society's own code, only ROS 2's names; on the society's
  // transports (loopback and shared memory: the test's traffic stays on this machine)
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  ASSERT_EQ(factory->load_XML_profiles_file((testing::source_dir() / "dds/ihu_profiles.xml").string()),
            ReturnCode_t::RETCODE_OK);
  fdds::DomainParticipantQos qos;
  ASSERT_EQ(factory->get_participant_qos_from_profile("ihu_participant", qos), ReturnCode_t::RETCODE_OK);
  fdds::DomainParticipant* participant = factory->create_participant(domain, qos);
  ASSERT_NE(participant, nullptr);
  fdds::TypeSupport joint_type(new sensor_msgs::msg::JointStatePubSubType());
  fdds::TypeSupport pose_type(new geometry_msgs::msg::PoseStampedPubSubType());
  EXPECT_EQ(joint_type.get_type_name(), "sensor_msgs::msg::dds_::JointState_");
  EXPECT_EQ(pose_type.get_type_name(), "geometry_msgs::msg::dds_::PoseStamped_");
  joint_type.register_type(participant);
  pose_type.register_type(participant);
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);  // no partition
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  rq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  rq.history().depth = 10;
  Collector<sensor_msgs::msg::JointState> joints;
  Collector<geometry_msgs::msg::PoseStamped> poses;
  fdds::Topic* joint_topic = participant->create_topic("rt/joint_states", joint_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Topic* pose_topic = participant->create_topic("rt/trunk_pose", pose_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(subscriber->create_datareader(joint_topic, rq, &joints), nullptr);
  ASSERT_NE(subscriber->create_datareader(pose_topic, rq, &poses), nullptr);

  // a society with --ros2, and one episode of the stand-up champion over DDS
  testing::Child society({(testing::source_dir() / "launch_scripts/society.sh").string(), "--robot", "aibo_ers7",
                          "--society", "0", "--domain", std::to_string(domain), "--pool", "ros2", "--ros2",
                          "--run-dir", (dir / "run").string()},
                         dir / "society.log");
  ASSERT_TRUE(testing::wait_for_society(dir / "run", 31)) << testing::read_text(dir / "society.log");
  std::string out;
  ASSERT_EQ(testing::run_command({(testing::bin_dir() / "evolver_node").string(), "evaluate", "--champion",
                                  (testing::source_dir() / "robots/aibo_ers7/champions/stand_up_cmaes_per_ihu_seed1.pbtxt").string(),
                                  "--domain", std::to_string(domain), "--pool", "ros2", "--trajectory-csv",
                                  (dir / "trajectory.csv").string()},
                                 out, std::chrono::milliseconds(120000)),
            0)
      << out;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while ((joints.count() < 156 || poses.count() < 156) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  society.stop();
  std::printf("ROS 2 names: %d joint states and %d trunk poses heard for 156 ticks\n", joints.count(), poses.count());
  // reliable, and the reader keeps up: every tick (a few may be overwritten in the writer's
  // keep-last-10 history under load, which ROS 2's default QoS allows)
  EXPECT_GE(joints.count(), 140);
  EXPECT_LE(joints.count(), 156);
  EXPECT_GE(poses.count(), 140);

  // the last of each is the episode's end: the trajectory's last row, the final joint angles
  std::istringstream csv(testing::read_text(dir / "trajectory.csv"));
  std::string row, last_row;
  while (std::getline(csv, row)) last_row = row;
  std::vector<double> v;
  std::istringstream cells(last_row);
  for (std::string c; std::getline(cells, c, ',');) v.push_back(std::stod(c));
  ASSERT_EQ(v.size(), 5u) << last_row;
  const geometry_msgs::msg::PoseStamped pose = poses.last();
  EXPECT_EQ(pose.header().frame_id(), "world");
  EXPECT_EQ(pose.pose().position().x(), v[1]);
  EXPECT_EQ(pose.pose().position().y(), v[2]);
  EXPECT_EQ(pose.pose().position().z(), v[3]);
  EXPECT_EQ(pose.header().stamp().sec(), 4);  // 156 ticks of 32 ms: 4.992 s
  EXPECT_EQ(pose.header().stamp().nanosec(), 992000000u);
  const sensor_msgs::msg::JointState js = joints.last();
  ASSERT_EQ(js.name().size(), 12u);
  ASSERT_EQ(js.position().size(), 12u);
  EXPECT_EQ(js.name()[0], "lf_j1");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex(R"("final_lf_j1_angle_rad":([-0-9.eE+]+))"))) << out;
  EXPECT_EQ(js.position()[0], std::stod(m[1].str()));

  participant->delete_contained_entities();
  factory->delete_participant(participant);
}

}  // namespace
}  // namespace ihu
