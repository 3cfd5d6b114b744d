#include "society/robot_description.hpp"

#include <gtest/gtest.h>

#include <tuple>

#include "society/input_error.hpp"
#include "society/messages.hpp"
#include "test_support.hpp"

namespace ihu {
namespace {

using testing::ScratchDir;
using testing::write_text;

const char* kUrdf = R"(<?xml version="1.0"?>
<robot name="tiny">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="arm"><inertial><mass value="0.1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><sphere radius="0.02"/></geometry></collision></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
)";

const char* kSpec = R"(name: "tiny"
urdf: "robot.urdf"
device { name: "angle" kind: SENSOR type: JOINT_ANGLE joint: "shoulder" min: -1 max: 1 resolution: 0.1 }
device { name: "motor" kind: ACTUATOR type: JOINT_POSITION joint: "shoulder" min: -1 max: 1 command_step: 0.05 }
pose { name: "rest" z_m: 0.05 }
)";

// Message of the InputError that loading `spec` (and `urdf`) raises; "" if none.
std::string load_error(const std::string& spec, const std::string& urdf = kUrdf) {
  ScratchDir dir("ihu_robot");
  write_text(dir / "tiny/robot.pbtxt", spec);
  write_text(dir / "tiny/robot.urdf", urdf);
  try {
    load_robot(dir.path(), "tiny");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotDescriptionTest, LoadsTheTwoWheeledRobot) {
  const RobotDescription robot = load_robot(testing::source_dir() / "robots", "two_wheeled");
  ASSERT_EQ(robot.devices.size(), 4u);
  EXPECT_EQ(robot.devices[0].name, "left_ir");
  EXPECT_EQ(robot.devices[0].kind, DeviceKind::kSensor);
  EXPECT_EQ(robot.devices[3].name, "right_wheel");
  EXPECT_EQ(robot.devices[3].kind, DeviceKind::kActuator);
  EXPECT_EQ(robot.device_index("left_wheel"), 2);
  EXPECT_EQ(robot.device_index("nothing"), -1);
  EXPECT_EQ(robot.default_pose_name(), "start");
  EXPECT_NO_THROW(robot.pose("elsewhere"));
  EXPECT_THROW(robot.pose("nowhere"), InputError);
}

TEST(RobotDescriptionTest, ASmallValidRobotLoads) { EXPECT_EQ(load_error(kSpec), ""); }

TEST(RobotDescriptionTest, UnknownRobotIsNamed) {
  try {
    load_robot(testing::source_dir() / "robots", "no_such_robot");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_robot"), std::string::npos) << e.what();
  }
}

TEST(RobotDescriptionTest, MalformedUrdfNamesTheFile) {
  const std::string e = load_error(kSpec, "<robot name='tiny'><link name='base'>");
  EXPECT_NE(e.find("robot.urdf"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed URDF"), std::string::npos) << e;
}

// Issue 19: joints in a cycle made the physics model builder recurse until SIGSEGV.
TEST(RobotDescriptionTest, JointsInACycleAreRefusedNamingTheJoint) {
  std::string cyclic = kUrdf;
  cyclic.insert(cyclic.find("</robot>"), R"(  <link name="forearm"><inertial><mass value="0.1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="elbow" type="revolute"><parent link="arm"/><child link="forearm"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="wrist" type="revolute"><parent link="forearm"/><child link="arm"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
)");
  const std::string e = load_error(kSpec, cyclic);
  EXPECT_NE(e.find("robot.urdf"), std::string::npos) << e;
  EXPECT_NE(e.find("the joints must form a tree"), std::string::npos) << e;
  EXPECT_NE(e.find("'arm'"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST(RobotDescriptionTest, UnknownFieldGivesFileLineAndField) {
  const std::string e = load_error(std::string(kSpec) + "colour: \"red\"\n");
  EXPECT_NE(e.find("robot.pbtxt:6:"), std::string::npos) << e;
  EXPECT_NE(e.find("colour"), std::string::npos) << e;
}

TEST(RobotDescriptionTest, OutOfRangeValuesNameFieldAndValue) {
  std::string spec = kSpec;
  spec.replace(spec.find("resolution: 0.1"), 15, "resolution: 5");
  std::string e = load_error(spec);
  EXPECT_NE(e.find("device[0].resolution"), std::string::npos) << e;
  EXPECT_NE(e.find("'5'"), std::string::npos) << e;

  spec = kSpec;
  spec.replace(spec.find("joint: \"shoulder\""), 17, "joint: \"elbow\"");
  e = load_error(spec);
  EXPECT_NE(e.find("device[0].joint"), std::string::npos) << e;
  EXPECT_NE(e.find("'elbow'"), std::string::npos) << e;

  spec = kSpec;
  spec.replace(spec.find("type: JOINT_POSITION"), 20, "type: JOINT_ANGLE");
  e = load_error(spec);
  EXPECT_NE(e.find("device[1].type"), std::string::npos) << e;

  // what the wire and the quantisation cannot carry: long names, infinite ranges, more
  // steps than an int
  const struct {
    const char* from;
    const char* to;
    const char* field;
  } refusals[] = {
      {"name: \"angle\"", "name: \"angle_of_the_shoulder_joint_in_radians\"", "device[0].name"},
      {"min: -1 max: 1 resolution: 0.1", "min: -inf max: 1 resolution: 0.1", "device[0].min"},
      {"min: -1 max: 1 resolution: 0.1", "min: -1 max: 1 resolution: 1e-9",
       "device[0].resolution"}};
  for (const auto& r : refusals) {
    spec = kSpec;
    spec.replace(spec.find(r.from), std::string(r.from).size(), r.to);
    e = load_error(spec);
    EXPECT_NE(e.find(r.field), std::string::npos) << r.to << ": " << e;
  }
}

TEST(RobotDescriptionTest, DuplicateDeviceNamesAreRefused) {
  std::string spec = kSpec;
  spec.replace(spec.find("name: \"motor\""), 13, "name: \"angle\"");
  const std::string e = load_error(spec);
  EXPECT_NE(e.find("device[1].name"), std::string::npos) << e;
  EXPECT_NE(e.find("duplicate"), std::string::npos) << e;
}

TEST(RobotDescriptionTest, NoMoreMeasuredSensorsThanAResultCarriesMeasurementsFor) {
  // a JOINT_ANGLE sensor is up to 4 measurements of an episode result (its relay error, final
  // angle, the walk's fault share and swings), beside kFixedMeasurements: 58 fit in 256
  const auto with_angles = [](int n) {
    std::string spec = kSpec;
    for (int i = 1; i < n; ++i) {
      spec += "device { name: \"angle" + std::to_string(i) +
              "\" kind: SENSOR type: JOINT_ANGLE joint: \"shoulder\" min: -1 max: 1 resolution: "
              "0.1 }\n";
    }
    return spec;
  };
  const int most = static_cast<int>((kMaxMeasurements - kFixedMeasurements) / 4);
  EXPECT_EQ(most, 58);
  EXPECT_EQ(load_error(with_angles(most)), "");
  const std::string e = load_error(with_angles(most + 1));
  EXPECT_NE(e.find("device"), std::string::npos) << e;
  EXPECT_NE(e.find("(260 of at most 256)"), std::string::npos) << e;
  EXPECT_NE(e.find("'60 devices'"), std::string::npos) << e;  // 59 angles and the motor
}

TEST(RobotDescriptionTest, CompliantContactsNeedBothPositiveFigures) {
  const std::string base = std::string(kSpec);
  EXPECT_EQ(
      load_error(base + "link_contact { link: \"arm\" stiffness_n_m: 6250 damping_n_s_m: 800 }\n"),
      "");
  std::string e = load_error(base + "link_contact { link: \"arm\" stiffness_n_m: 6250 }\n");
  EXPECT_NE(e.find("link_contact[0].damping_n_s_m"), std::string::npos) << e;
  EXPECT_NE(e.find("'arm'"), std::string::npos) << e;
  e = load_error(base + "link_contact { link: \"arm\" stiffness_n_m: -1 damping_n_s_m: 800 }\n");
  EXPECT_NE(e.find("link_contact[0].stiffness_n_m"), std::string::npos) << e;
  EXPECT_NE(e.find("'-1'"), std::string::npos) << e;
  e = load_error(base + "link_contact { link: \"arm\" stiffness_n_m: 6250 damping_n_s_m: 0 }\n");
  EXPECT_NE(e.find("link_contact[0].damping_n_s_m"), std::string::npos) << e;
  e = load_error(base + "link_contact { link: \"arm\" friction: -0.5 }\n");
  EXPECT_NE(e.find("link_contact[0].friction"), std::string::npos) << e;
  EXPECT_NE(e.find("'-0.5'"), std::string::npos) << e;
}

TEST(RobotDescriptionTest, TheModelFidelityOptionsAreCheckedAndNamed) {
  const std::string base = std::string(kSpec);
  EXPECT_EQ(load_error(base + "servo_model { interpolate_targets: true }\ncontact_switch { normal_force_threshold_n: 1 }\n"),
            "");
  std::string e = load_error(base + "contact_switch { normal_force_threshold_n: -1 }\n");
  EXPECT_NE(e.find("contact_switch.normal_force_threshold_n"), std::string::npos) << e;
  EXPECT_NE(e.find("'-1'"), std::string::npos) << e;
  e = load_error(base + "contact_switch { normal_force_threshold_n: nan }\n");
  EXPECT_NE(e.find("contact_switch.normal_force_threshold_n"), std::string::npos) << e;
}

TEST(RobotDescriptionTest, TheSafetyLimitsAreCheckedAndNamed) {
  const std::string base = std::string(kSpec);
  EXPECT_EQ(load_error(base + "safety { watchdog_hold_ticks: 2 watchdog_torque_off_ticks: 5 max_step_rad: 0.1 }\n"), "");
  for (const auto& [text, field, value] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"safety { watchdog_hold_ticks: 0 }", "safety.watchdog_hold_ticks", "'0'"},
           {"safety { watchdog_torque_off_ticks: -3 }", "safety.watchdog_torque_off_ticks", "'-3'"},
           {"safety { max_step_rad: 0 }", "safety.max_step_rad", "'0'"},
           {"safety { max_step_rad: inf }", "safety.max_step_rad", "'inf'"}}) {
    const std::string e = load_error(base + text + "\n");
    EXPECT_NE(e.find(field), std::string::npos) << e;
    EXPECT_NE(e.find(value), std::string::npos) << e;
  }
}

// A variant folder: the base's spec and URDF, this file merged over it.
TEST(RobotDescriptionTest, AVariantExtendsItsBase) {
  ScratchDir dir("ihu_robot");
  write_text(dir / "tiny/robot.pbtxt", kSpec);
  write_text(dir / "tiny/robot.urdf", kUrdf);
  write_text(dir / "tiny_soft/robot.pbtxt",
             "name: \"tiny_soft\"\nbase: \"tiny\"\n"
             "link_contact { link: \"arm\" stiffness_n_m: 6250 damping_n_s_m: 800 }\n"
             "pose { name: \"high\" z_m: 0.2 }\n");
  const RobotDescription robot = load_robot(dir.path(), "tiny_soft");
  EXPECT_EQ(robot.name, "tiny_soft");
  EXPECT_EQ(robot.devices.size(), 2u);
  EXPECT_EQ(robot.urdf_file, dir / "tiny/robot.urdf");
  ASSERT_EQ(robot.spec.link_contact_size(), 1);
  EXPECT_EQ(robot.spec.link_contact(0).stiffness_n_m(), 6250);
  EXPECT_EQ(robot.spec.pose_size(), 2);
  EXPECT_FALSE(robot.spec.has_base());

  write_text(dir / "tiny_softer/robot.pbtxt", "name: \"tiny_softer\"\nbase: \"tiny_soft\"\n");
  std::string e;
  try {
    load_robot(dir.path(), "tiny_softer");
  } catch (const InputError& x) {
    e = x.what();
  }
  EXPECT_NE(e.find("tiny_soft/robot.pbtxt"), std::string::npos) << e;
  EXPECT_NE(e.find("base"), std::string::npos) << e;
  EXPECT_NE(e.find("one level only"), std::string::npos) << e;

  write_text(dir / "tiny_lost/robot.pbtxt", "name: \"tiny_lost\"\nbase: \"nothere\"\n");
  e.clear();
  try {
    load_robot(dir.path(), "tiny_lost");
  } catch (const InputError& x) {
    e = x.what();
  }
  EXPECT_NE(e.find("'nothere'"), std::string::npos) << e;
}

}  // namespace
}  // namespace ihu
