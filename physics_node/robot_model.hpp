#pragma once
// A robot flattened for Bullet's Featherstone multibody: URDF links in depth-first order (the
// root first, every parent before its children), their joints expressed in centre-of-mass
// frames, collision primitives, and the devices resolved to link indices. Plain values only:
// every World builds its own Bullet objects from this, so one model serves many worlds on
// many threads.

#include <string>
#include <vector>

#include <LinearMath/btQuaternion.h>
#include <LinearMath/btTransform.h>
#include <LinearMath/btVector3.h>

#include "society/bridge.hpp"
#include "society/robot_description.hpp"

namespace ihu::physics {

enum class JointKind { kFixed, kRevolute, kPrismatic };
enum class ShapeKind { kBox, kCylinder, kSphere };

// One URDF collision primitive.
struct ShapeModel {
  ShapeKind kind = ShapeKind::kBox;
  // box: half extents; cylinder (along local z): radius, radius, half length; sphere: radius x3
  btVector3 half_extents_m{0, 0, 0};
  btTransform in_com = btTransform::getIdentity();  // shape frame in the link's com frame
};

// One URDF link and the joint to its parent, in Bullet's terms. A link's Bullet frame is its
// centre-of-mass frame along the principal axes of inertia ("com frame").
struct LinkModel {
  std::string name;
  int parent = -1;                      // index into RobotModel::links(); -1 for the root
  std::string joint_name;               // empty for the root
  JointKind joint = JointKind::kFixed;  // the root is a floating base
  double mass_kg = 0;
  btVector3 inertia_kg_m2{0, 0, 0};                    // principal moments, com frame
  btTransform com_in_link = btTransform::getIdentity();  // com frame in the URDF link frame
  // joint geometry, as btMultiBody::setupRevolute wants it (at joint position 0)
  btQuaternion rot_parent_to_this = btQuaternion::getIdentity();
  btVector3 axis_in_com{0, 0, 1};        // unit joint axis, this link's com frame
  btVector3 parent_com_to_pivot_m{0, 0, 0};  // parent com frame
  btVector3 pivot_to_com_m{0, 0, 0};         // this com frame
  bool limited = false;  // revolute or prismatic with lower < upper
  double lower = 0;      // rad or m
  double upper = 0;
  std::vector<ShapeModel> shapes;  // none: the link does not collide
  double friction = 1.0;           // Bullet multiplies it with the other body's friction
  double contact_stiffness_n_m = 0;  // > 0: a compliant contact (with contact_damping_n_s_m)
  double contact_damping_n_s_m = 0;
};

// One device of robot.spec, resolved.
struct DeviceModel {
  schema::Device::Type type = schema::Device::TYPE_UNSET;
  int link = 0;      // index into RobotModel::links(): the joint's child link, or the sensor link
  double min = 0;    // device units
  double max = 1;
  double command_step = 0;
  double max_effort = 0;  // N m or N; 0 = unlimited
  double max_speed = 0;   // JOINT_POSITION: rad/s or m/s; 0 = unlimited
  btVector3 origin_in_com_m{0, 0, 0};  // PROXIMITY / ACCELEROMETER point, link com frame
  btVector3 direction_in_com{1, 0, 0}; // PROXIMITY ray / ACCELEROMETER axis, unit, com frame
  std::vector<btVector3> rays_in_com;  // PROXIMITY: every ray of the cone, unit, com frame
  double range_m = 0;
};

class RobotModel {
 public:
  RobotModel(RobotDescription robot, std::vector<LinkModel> links,
             std::vector<DeviceModel> devices);

  const RobotDescription& robot() const { return robot_; }
  const std::vector<LinkModel>& links() const { return links_; }
  const std::vector<DeviceModel>& devices() const { return devices_; }

  // Index into links() of the named joint's child link, or -1.
  int joint_link(const std::string& joint_name) const;
  // Index into links() of the named link, or -1.
  int link_index(const std::string& link_name) const;

 private:
  RobotDescription robot_;
  std::vector<LinkModel> links_;
  std::vector<DeviceModel> devices_;
};

// A transform as a bridge's LinkPose.
inline LinkPose link_pose(const btTransform& t) {
  const btQuaternion q = t.getRotation();
  return {t.getOrigin().x(), t.getOrigin().y(), t.getOrigin().z(), q.x(), q.y(), q.z(), q.w()};
}

// Friction of a link without a link_contact entry: 1, so the ground or box friction rules.
inline constexpr double kDefaultLinkFriction = 1.0;

}  // namespace ihu::physics
