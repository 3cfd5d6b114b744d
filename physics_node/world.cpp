#include "physics_node/world.hpp"

#include <algorithm>
#include <limits>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "physics_node/robot_model.hpp"

namespace ihu::physics {
namespace {


// user indices of the static collision objects
constexpr int kGroundTag = 1;
constexpr int kBoxTag = 2;

// robot links collide with the static world only; the world never with itself
constexpr int kRobotGroup = btBroadphaseProxy::DefaultFilter;
constexpr int kStaticGroup = btBroadphaseProxy::StaticFilter;
constexpr int kStaticMask = btBroadphaseProxy::AllFilter ^ kStaticGroup;

btTransform planar_pose(double x_m, double y_m, double z_m, double yaw_rad) {
  return btTransform(btQuaternion(btVector3(0, 0, 1), yaw_rad), btVector3(x_m, y_m, z_m));
}

double clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

bool is_actuator(schema::Device::Type t) {
  return t == schema::Device::JOINT_VELOCITY || t == schema::Device::JOINT_POSITION;
}

// the robot link a collision object belongs to (index into RobotModel::links()), or -1
int robot_link(const btCollisionObject* object, const btMultiBody* body) {
  const btMultiBodyLinkCollider* collider = btMultiBodyLinkCollider::upcast(object);
  return collider != nullptr && collider->m_multiBody == body ? collider->m_link + 1 : -1;
}

// closest hit of a ray that passes through the robot's own links
class RayPastRobot : public btCollisionWorld::ClosestRayResultCallback {
 public:
  RayPastRobot(const btVector3& from, const btVector3& to, const btMultiBody* body)
      : ClosestRayResultCallback(from, to), body_(body) {}

  bool needsCollision(btBroadphaseProxy* proxy) const override {
    const auto* object = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    return robot_link(object, body_) < 0 && ClosestRayResultCallback::needsCollision(proxy);
  }

 private:
  const btMultiBody* body_;
};

}  // namespace

struct World::Impl {
  std::shared_ptr<const RobotModel> model;
  WorldSettings settings;
  double dt_s = 0;

  // bullet engine and bodies, one set per world; `world` is declared last so that it goes
  // first, while everything it refers to still exists
  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;
  std::vector<std::unique_ptr<btRigidBody>> statics;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;

  // per device: actuator target (device units) and motor, accelerometer state; with
  // servo_model.interpolate_targets the servo chases from_targets -> targets over the period
  std::vector<double> targets;
  std::vector<double> from_targets;
  bool interpolate = false;
  double force_threshold_n = 0;  // contact_switch.normal_force_threshold_n
  std::vector<btMultiBodyJointMotor*> motors;
  std::vector<btVector3> point_velocity_m_s;  // world, at the end of the last step
  std::vector<btVector3> acceleration_m_s2;   // world, over the last step

  // per link: touched anything outside the robot at the end of the last step
  std::vector<char> link_touches;
  std::vector<double> link_force_n;  // contact_switch: normal force per link, last step
  bool touched_obstacle = false;
  long long ticks = 0;

  // scratch for Bullet's kinematics
  btAlignedObjectArray<btQuaternion> scratch_rot;
  btAlignedObjectArray<btVector3> scratch_pos;
  std::vector<btVector3> scratch_omega;
  std::vector<btVector3> scratch_vel;
  std::vector<btVector3> scratch_point_velocity;

  Impl(std::shared_ptr<const RobotModel> m, const Placement& placement, const WorldSettings& s);
  ~Impl();

  btCollisionShape* make_shape(const LinkModel& link);
  void add_static_box(const btVector3& half_extents_m, const btTransform& pose, double friction);
  void build_robot(const Placement& placement);
  void build_devices();

  void update_servos(int substep);
  bool scan_contacts(bool record_links);
  void point_velocities(std::vector<btVector3>& out);
  double read(std::size_t device) const;
};

World::Impl::Impl(std::shared_ptr<const RobotModel> m, const Placement& placement,
                  const WorldSettings& s)
    : model(std::move(m)), settings(s) {
  if (placement.pose == nullptr) {
    throw std::invalid_argument("physics::World: Placement.pose is required");
  }
  dt_s = settings.control_period_s / std::max(settings.substeps, 1);
  config = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher = std::make_unique<btCollisionDispatcher>(config.get());
  broadphase = std::make_unique<btDbvtBroadphase>();
  solver = std::make_unique<btMultiBodyConstraintSolver>();
  world = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher.get(), broadphase.get(),
                                                     solver.get(), config.get());
  world->setGravity(btVector3(0, 0, -kGravity_m_s2));
  btContactSolverInfo& solver_info = world->getSolverInfo();
  solver_info.m_numIterations = settings.engine.solver_iterations;
  solver_info.m_leastSquaresResidualThreshold =
      static_cast<btScalar>(settings.engine.solver_residual_threshold);
  solver_info.m_erp2 = static_cast<btScalar>(settings.engine.contact_erp);
  // warm-start the joint motors too: without it a robot at rest creeps ~7x faster
  solver_info.m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;

  // ground plane z = 0 and the boxes, all sharing the world's friction
  const schema::World& spec = model->robot().spec.world();
  shapes.push_back(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0));
  statics.push_back(std::make_unique<btRigidBody>(0, nullptr, shapes.back().get()));
  statics.back()->setFriction(spec.ground_friction());
  statics.back()->setUserIndex(kGroundTag);
  world->addRigidBody(statics.back().get(), kStaticGroup, kStaticMask);
  for (const auto& b : spec.box()) {
    add_static_box(btVector3(b.size_m().x(), b.size_m().y(), b.size_m().z()) * 0.5,
                   planar_pose(b.centre_m().x(), b.centre_m().y(), b.centre_m().z(), b.yaw_rad()),
                   spec.ground_friction());
  }

  build_robot(placement);
  build_devices();
}

World::Impl::~Impl() {
  // take everything out of the world, then the world goes
  for (auto& c : constraints) {
    world->removeMultiBodyConstraint(c.get());
  }
  for (auto& c : colliders) {
    world->removeCollisionObject(c.get());
  }
  world->removeMultiBody(body.get());
  for (auto& s : statics) {
    world->removeRigidBody(s.get());
  }
  world.reset();
}

void World::Impl::add_static_box(const btVector3& half_extents_m, const btTransform& pose,
                                 double friction) {
  shapes.push_back(std::make_unique<btBoxShape>(half_extents_m));
  shapes.back()->setMargin(settings.engine.collision_margin_m);
  statics.push_back(std::make_unique<btRigidBody>(0, nullptr, shapes.back().get()));
  statics.back()->setWorldTransform(pose);
  statics.back()->setFriction(friction);
  statics.back()->setUserIndex(kBoxTag);
  world->addRigidBody(statics.back().get(), kStaticGroup, kStaticMask);
}

// one primitive, or a compound when the link has several or an offset one; null if none
btCollisionShape* World::Impl::make_shape(const LinkModel& link) {
  if (link.shapes.empty()) {
    return nullptr;
  }
  std::vector<btCollisionShape*> primitives;
  for (const ShapeModel& s : link.shapes) {
    switch (s.kind) {
      case ShapeKind::kBox:
        shapes.push_back(std::make_unique<btBoxShape>(s.half_extents_m));
        break;
      case ShapeKind::kCylinder:
        shapes.push_back(std::make_unique<btCylinderShapeZ>(s.half_extents_m));
        break;
      case ShapeKind::kSphere:
        shapes.push_back(std::make_unique<btSphereShape>(s.half_extents_m.x()));
        break;
    }
    if (s.kind != ShapeKind::kSphere) {  // a sphere's margin is its radius
      shapes.back()->setMargin(settings.engine.collision_margin_m);
    }
    primitives.push_back(shapes.back().get());
  }
  const bool offset = !(link.shapes[0].in_com == btTransform::getIdentity());
  if (primitives.size() == 1 && !offset) {
    return primitives[0];
  }
  auto compound = std::make_unique<btCompoundShape>(false, static_cast<int>(primitives.size()));
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    compound->addChildShape(link.shapes[i].in_com, primitives[i]);
  }
  compound->setMargin(settings.engine.collision_margin_m);
  shapes.push_back(std::move(compound));
  return shapes.back().get();
}

void World::Impl::build_robot(const Placement& placement) {
  const std::vector<LinkModel>& links = model->links();
  const LinkModel& root = links[0];
  const int n = static_cast<int>(links.size()) - 1;
  body = std::make_unique<btMultiBody>(n, root.mass_kg, root.inertia_kg_m2, false, false);

  // links; Bullet numbers them from 0 with the base as -1
  for (int i = 1; i <= n; ++i) {
    const LinkModel& l = links[static_cast<std::size_t>(i)];
    const int parent = l.parent - 1;
    switch (l.joint) {
      case JointKind::kFixed:
        body->setupFixed(i - 1, l.mass_kg, l.inertia_kg_m2, parent, l.rot_parent_to_this,
                         l.parent_com_to_pivot_m, l.pivot_to_com_m);
        break;
      case JointKind::kRevolute:
        body->setupRevolute(i - 1, l.mass_kg, l.inertia_kg_m2, parent, l.rot_parent_to_this,
                            l.axis_in_com, l.parent_com_to_pivot_m, l.pivot_to_com_m, true);
        break;
      case JointKind::kPrismatic:
        body->setupPrismatic(i - 1, l.mass_kg, l.inertia_kg_m2, parent, l.rot_parent_to_this,
                             l.axis_in_com, l.parent_com_to_pivot_m, l.pivot_to_com_m, true);
        break;
    }
  }
  body->finalizeMultiDof();
  body->setHasSelfCollision(false);
  body->setCanSleep(false);
  body->setLinearDamping(0);
  body->setAngularDamping(0);

  // start pose: the base link frame at (x, y, z, yaw), joints from the pose
  const schema::Pose& pose = *placement.pose;
  const double x_m = placement.place ? placement.x_m : pose.x_m();
  const double y_m = placement.place ? placement.y_m : pose.y_m();
  const double yaw_rad = placement.place ? placement.yaw_rad : pose.yaw_rad();
  body->setBaseWorldTransform(planar_pose(x_m, y_m, pose.z_m(), yaw_rad) * root.com_in_link);
  const auto set_joints = [&](const schema::Pose& p, double share) {
    for (const auto& j : p.joint()) {
      const int link = model->joint_link(j.joint());
      if (link > 0 && links[static_cast<std::size_t>(link)].joint != JointKind::kFixed) {
        const double from = body->getJointPos(link - 1);
        body->setJointPos(link - 1, from + share * (j.position_rad() - from));
      }
    }
  };
  set_joints(pose, 1);
  if (placement.blend_toward != nullptr) set_joints(*placement.blend_toward, placement.blend);
  world->addMultiBody(body.get());

  // colliders, placed before they enter the broadphase
  for (int i = 0; i <= n; ++i) {
    const LinkModel& l = links[static_cast<std::size_t>(i)];
    btCollisionShape* shape = make_shape(l);
    if (shape == nullptr) {
      continue;
    }
    colliders.push_back(std::make_unique<btMultiBodyLinkCollider>(body.get(), i - 1));
    btMultiBodyLinkCollider* c = colliders.back().get();
    c->setCollisionShape(shape);
    c->setFriction(l.friction);
    c->setRestitution(0);
    if (l.contact_stiffness_n_m > 0) {
      c->setContactStiffnessAndDamping(static_cast<btScalar>(l.contact_stiffness_n_m),
                                       static_cast<btScalar>(l.contact_damping_n_s_m));
    }
    c->setActivationState(DISABLE_DEACTIVATION);
    if (i == 0) {
      body->setBaseCollider(c);
    } else {
      body->getLink(i - 1).m_collider = c;
    }
  }
  body->forwardKinematics(scratch_rot, scratch_pos);
  body->updateCollisionObjectWorldTransforms(scratch_rot, scratch_pos);
  if (placement.blend_toward != nullptr) {
    // rest on the ground: the lowest point of any shape (its bounding box, margins included)
    // kRestClearance_m above z = 0
    double lowest = std::numeric_limits<double>::infinity();
    for (auto& c : colliders) {
      btVector3 lo, hi;
      c->getCollisionShape()->getAabb(c->getWorldTransform(), lo, hi);
      lowest = std::min(lowest, static_cast<double>(lo.z()));
    }
    btTransform base = body->getBaseWorldTransform();
    base.getOrigin().setZ(base.getOrigin().z() + kRestClearance_m - lowest);
    body->setBaseWorldTransform(base);
    body->forwardKinematics(scratch_rot, scratch_pos);
    body->updateCollisionObjectWorldTransforms(scratch_rot, scratch_pos);
  }
  for (auto& c : colliders) {
    world->addCollisionObject(c.get(), kRobotGroup, kStaticGroup);
  }

  // joint limits
  for (int i = 1; i <= n; ++i) {
    const LinkModel& l = links[static_cast<std::size_t>(i)];
    if (l.limited) {
      constraints.push_back(
          std::make_unique<btMultiBodyJointLimitConstraint>(body.get(), i - 1, l.lower, l.upper));
      world->addMultiBodyConstraint(constraints.back().get());
    }
  }
  link_touches.assign(links.size(), 0);
  link_force_n.assign(links.size(), 0.0);
  scratch_omega.resize(links.size());
  scratch_vel.resize(links.size());
}

void World::Impl::build_devices() {
  const std::vector<DeviceModel>& devices = model->devices();
  targets.assign(devices.size(), 0);
  motors.assign(devices.size(), nullptr);
  interpolate = model->robot().spec.servo_model().interpolate_targets();
  force_threshold_n = model->robot().spec.contact_switch().normal_force_threshold_n();
  acceleration_m_s2.assign(devices.size(), btVector3(0, 0, 0));
  for (std::size_t i = 0; i < devices.size(); ++i) {
    const DeviceModel& d = devices[i];
    if (!is_actuator(d.type)) {
      continue;
    }
    const LinkModel& l = model->links()[static_cast<std::size_t>(d.link)];
    const double effort = d.max_effort > 0 ? d.max_effort : kUnlimitedEffort;
    constraints.push_back(
        std::make_unique<btMultiBodyJointMotor>(body.get(), d.link - 1, 0, effort * dt_s));
    motors[i] = static_cast<btMultiBodyJointMotor*>(constraints.back().get());
    world->addMultiBodyConstraint(motors[i]);
    if (d.type == schema::Device::JOINT_POSITION) {
      // hold the pose's joint value, within the device and joint ranges
      double target = body->getJointPos(d.link - 1);
      target = clamp(target, d.min, d.max);
      if (l.limited) {
        target = clamp(target, l.lower, l.upper);
      }
      targets[i] = target;
    }
  }
  from_targets = targets;
  point_velocities(point_velocity_m_s);
}

// position actuators: a velocity motor chasing the target (at substep `substep` of the period
// its share of the way there, if interpolated), limited by max_speed
void World::Impl::update_servos(int substep) {
  const std::vector<DeviceModel>& devices = model->devices();
  const double time_constant_s = std::max(kServoTimeConstant_s, dt_s);
  const int substeps = std::max(settings.substeps, 1);
  const double share = static_cast<double>(substep + 1) / substeps;
  for (std::size_t i = 0; i < devices.size(); ++i) {
    const DeviceModel& d = devices[i];
    if (d.type != schema::Device::JOINT_POSITION) {
      continue;
    }
    const double target = interpolate ? from_targets[i] + share * (targets[i] - from_targets[i]) : targets[i];
    double speed = (target - body->getJointPos(d.link - 1)) / time_constant_s;
    if (d.max_speed > 0) {
      speed = clamp(speed, -d.max_speed, d.max_speed);
    }
    motors[i]->setVelocityTarget(speed);
  }
}

// walks the contact manifolds; returns true if a robot link touches a world box, and with
// `record_links` refreshes link_touches
bool World::Impl::scan_contacts(bool record_links) {
  if (record_links) {
    std::fill(link_touches.begin(), link_touches.end(), 0);
    std::fill(link_force_n.begin(), link_force_n.end(), 0.0);
  }
  bool box = false;
  const int manifolds = dispatcher->getNumManifolds();
  for (int m = 0; m < manifolds; ++m) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
    const int link0 = robot_link(manifold->getBody0(), body.get());
    const int link1 = robot_link(manifold->getBody1(), body.get());
    if ((link0 < 0) == (link1 < 0)) {
      continue;  // robot with itself, or world with world
    }
    const int link = link0 >= 0 ? link0 : link1;
    if (record_links && force_threshold_n > 0) {
      // a pressure switch: the normal force over the last step, summed per link below
      for (int p = 0; p < manifold->getNumContacts(); ++p) {
        link_force_n[static_cast<std::size_t>(link)] += manifold->getContactPoint(p).getAppliedImpulse() / dt_s;
      }
    }
    bool touching = false;
    for (int p = 0; p < manifold->getNumContacts() && !touching; ++p) {
      touching = manifold->getContactPoint(p).getDistance() <= kContactDistance_m;
    }
    if (!touching) {
      continue;
    }
    const btCollisionObject* other = link0 >= 0 ? manifold->getBody1() : manifold->getBody0();
    if (other->getUserIndex() == kBoxTag) {
      box = true;
    }
    if (record_links && force_threshold_n <= 0) {
      link_touches[static_cast<std::size_t>(link)] = 1;
    }
  }
  if (record_links && force_threshold_n > 0) {
    for (std::size_t l = 0; l < link_touches.size(); ++l) link_touches[l] = link_force_n[l] >= force_threshold_n ? 1 : 0;
  }
  return box;
}

// world velocity of every accelerometer point (zero for other devices)
void World::Impl::point_velocities(std::vector<btVector3>& out) {
  const std::vector<DeviceModel>& devices = model->devices();
  out.assign(devices.size(), btVector3(0, 0, 0));
  body->compTreeLinkVelocities(scratch_omega.data(), scratch_vel.data());
  for (std::size_t i = 0; i < devices.size(); ++i) {
    const DeviceModel& d = devices[i];
    if (d.type != schema::Device::ACCELEROMETER) {
      continue;
    }
    const auto l = static_cast<std::size_t>(d.link);
    const btVector3 local = scratch_vel[l] + scratch_omega[l].cross(d.origin_in_com_m);
    out[i] = body->localDirToWorld(d.link - 1, local);
  }
}

double World::Impl::read(std::size_t device) const {
  const DeviceModel& d = model->devices()[device];
  const int link = d.link - 1;  // Bullet numbering
  double value = 0;
  switch (d.type) {
    case schema::Device::JOINT_VELOCITY:
    case schema::Device::JOINT_POSITION:
      value = targets[device];
      break;
    case schema::Device::JOINT_ANGLE:
      value = body->getJointPos(link);
      break;
    case schema::Device::PROXIMITY: {
      // the closest hit of any ray of the cone
      const btVector3 from = body->localPosToWorld(link, d.origin_in_com_m);
      for (const btVector3& direction : d.rays_in_com) {
        const btVector3 to = from + body->localDirToWorld(link, direction) * d.range_m;
        RayPastRobot ray(from, to, body.get());
        world->rayTest(from, to, ray);
        if (ray.hasHit()) value = std::max(value, 1 - ray.m_closestHitFraction);
      }
      break;
    }
    case schema::Device::CONTACT:
      value = link_touches[static_cast<std::size_t>(d.link)] ? 1 : 0;
      break;
    case schema::Device::ACCELEROMETER: {
      // proper acceleration: what the body does minus what gravity alone would do
      const btVector3 proper = acceleration_m_s2[device] + btVector3(0, 0, kGravity_m_s2);
      value = proper.dot(body->localDirToWorld(link, d.direction_in_com));
      break;
    }
    default:
      break;
  }
  return clamp(value, d.min, d.max);
}

World::World(std::shared_ptr<const RobotModel> model, const Placement& placement,
             const WorldSettings& settings)
    : impl_(std::make_unique<Impl>(std::move(model), placement, settings)) {}

World::~World() = default;

void World::read_devices(std::vector<double>& raw) const {
  const std::size_t n = impl_->model->devices().size();
  raw.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    raw[i] = impl_->read(i);
  }
}

void World::command(const std::vector<int>& commands) {
  Impl& w = *impl_;
  const std::vector<DeviceModel>& devices = w.model->devices();
  const std::size_t n = std::min(commands.size(), devices.size());
  w.from_targets = w.targets;  // this period's servo chase starts from the last targets
  for (std::size_t i = 0; i < n; ++i) {
    const DeviceModel& d = devices[i];
    if (!is_actuator(d.type) || commands[i] == 0) {
      continue;
    }
    const double step = max_target_step(w.model->robot(), i);  // the command step, within safety.max_step_rad
    double target = w.targets[i] + (commands[i] > 0 ? step : -step);
    target = clamp(target, d.min, d.max);
    const LinkModel& l = w.model->links()[static_cast<std::size_t>(d.link)];
    if (d.type == schema::Device::JOINT_POSITION && l.limited) {
      target = clamp(target, l.lower, l.upper);
    }
    w.targets[i] = target;
    if (d.type == schema::Device::JOINT_VELOCITY) {
      w.motors[i]->setVelocityTarget(target);
    }
  }
}

void World::torque_off() {
  for (btMultiBodyJointMotor* motor : impl_->motors) {
    if (motor != nullptr) motor->setMaxAppliedImpulse(0);
  }
}

void World::step() {
  Impl& w = *impl_;
  w.touched_obstacle = false;
  for (int s = 0; s < std::max(w.settings.substeps, 1); ++s) {
    w.update_servos(s);
    w.world->stepSimulation(w.dt_s, 0, w.dt_s);
    w.touched_obstacle = w.scan_contacts(false) || w.touched_obstacle;
  }
  ++w.ticks;
  w.scan_contacts(true);

  // accelerometers: velocity change over the period
  w.point_velocities(w.scratch_point_velocity);
  for (std::size_t i = 0; i < w.acceleration_m_s2.size(); ++i) {
    w.acceleration_m_s2[i] =
        (w.scratch_point_velocity[i] - w.point_velocity_m_s[i]) / w.settings.control_period_s;
  }
  std::swap(w.point_velocity_m_s, w.scratch_point_velocity);
}

double World::joint_position(std::size_t device) const {
  const DeviceModel& d = impl_->model->devices().at(device);
  if (d.type != schema::Device::JOINT_ANGLE && d.type != schema::Device::JOINT_POSITION &&
      d.type != schema::Device::JOINT_VELOCITY) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return impl_->body->getJointPos(d.link - 1);
}

BaseState World::base() const {
  const btTransform link =
      impl_->body->getBaseWorldTransform() * impl_->model->links()[0].com_in_link.inverse();
  BaseState s;
  s.x_m = link.getOrigin().x();
  s.y_m = link.getOrigin().y();
  s.z_m = link.getOrigin().z();
  link.getBasis().getEulerZYX(s.yaw_rad, s.pitch_rad, s.roll_rad);
  return s;
}

void World::link_poses(std::vector<LinkPose>& out) const {
  const btMultiBody& b = *impl_->body;
  const std::vector<LinkModel>& links = impl_->model->links();
  out.resize(links.size());
  for (int i = -1; i < b.getNumLinks(); ++i) {
    // the base as base() has it, to the bit
    const btTransform com = i < 0 ? b.getBaseWorldTransform()
                                  : btTransform(b.localFrameToWorld(i, btMatrix3x3::getIdentity()),
                                                b.localPosToWorld(i, btVector3(0, 0, 0)));
    out[static_cast<std::size_t>(i + 1)] =
        link_pose(com * links[static_cast<std::size_t>(i + 1)].com_in_link.inverse());
  }
}

void World::link_centres(std::vector<std::array<double, 3>>& out) const {
  const btMultiBody& b = *impl_->body;
  out.resize(static_cast<std::size_t>(b.getNumLinks()) + 1);
  for (int i = -1; i < b.getNumLinks(); ++i) {
    const btVector3 p = b.localPosToWorld(i, btVector3(0, 0, 0));
    out[static_cast<std::size_t>(i + 1)] = {p.x(), p.y(), p.z()};
  }
}

bool World::touched_obstacle() const { return impl_->touched_obstacle; }

double World::time_s() const {
  return static_cast<double>(impl_->ticks) * impl_->settings.control_period_s;
}

}  // namespace ihu::physics
