#include "mujoco_bridge/mujoco_world.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "physics_node/robot_model.hpp"
#include "society/input_error.hpp"

namespace ihu::mujoco {

using physics::DeviceModel;
using physics::JointKind;
using physics::LinkModel;
using physics::ShapeKind;

namespace {

// as physics::World (physics_node/world.hpp): gravity, when a contact touches, the servos'
// time constant, an unlimited actuator's effort
using physics::kContactDistance_m;
using physics::kGravity_m_s2;
using physics::kServoTimeConstant_s;
using physics::kUnlimitedEffort;
// The servo's velocity loop: force = kv (speed target - joint speed), at most the effort, as
// Bullet's motor constraint (which reaches the target speed within a step when the effort
// allows). kv = the joint's inertia (MuJoCo's dof_M0) / (kServoLoopSteps x the step): the loop
// closes a speed error in half a step, which MuJoCo's implicit integrator keeps stable on the
// lightest links (a 3 g wheel and a 1.6 kg robot's hip alike). The integrator treats kv as
// acting whatever the force, so a saturated servo is taken out of it for the step: its gain
// goes to 0 and it pushes with its effort as an applied force (update_servos). (Looser loops,
// 1-4 steps, let the Aibo's knees sag under load; the explicit Euler integrator needs them.)
constexpr double kServoLoopSteps = 0.5;

// room for contacts and constraint rows in every mjData (MuJoCo clears it each step, so no
// more than needed: a larger arena was most of a step's time); a step that runs out of it is an
// error (MuJoCo would drop contacts), never a silent one
constexpr int kMaxContacts = 100;
constexpr int kMaxConstraintRows = 500;

// contact filtering: robot geoms collide with the world's only
constexpr int kRobotType = 1, kRobotAffinity = 2, kWorldType = 2, kWorldAffinity = 1;
constexpr int kWorldGroup = 0, kRobotGroup = 1;

bool is_actuator(schema::Device::Type t) {
  return t == schema::Device::JOINT_VELOCITY || t == schema::Device::JOINT_POSITION;
}

double clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

// numbers as MJCF text: every double exactly (17 significant digits)
std::string n(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::string v3(const btVector3& v) { return n(v.x()) + " " + n(v.y()) + " " + n(v.z()); }
std::string quat(const btQuaternion& q) {  // MuJoCo's order: w x y z
  return n(q.w()) + " " + n(q.x()) + " " + n(q.y()) + " " + n(q.z());
}

std::string body_name(std::size_t link) { return "link" + std::to_string(link); }
std::string joint_name(std::size_t link) { return "joint" + std::to_string(link); }

}  // namespace

class MujocoModel {
 public:
  std::shared_ptr<const physics::RobotModel> robot;
  mjModel* m = nullptr;
  double dt_s = 0;
  std::vector<int> link_body;        // link -> MuJoCo body id
  std::vector<int> body_link;        // body id -> link, -1 for the world
  std::vector<int> link_qpos;        // link -> qpos address of its joint, -1 (fixed, root)
  std::vector<int> link_dof;         // link -> dof address of its joint, -1
  std::vector<int> device_actuator;  // device -> actuator id, -1
  std::vector<char> box_geom;        // geom id -> a world box
  ~MujocoModel() {
    if (m != nullptr) mj_deleteModel(m);
  }
};

std::string mjcf_text(const physics::RobotModel& model, double dt_s) {
  const std::vector<LinkModel>& links = model.links();
  const schema::World& world = model.robot().spec.world();
  const double ground = world.ground_friction();
  // a shape's contact parameters; robot geoms win every pair (priority), so its friction is
  // the product Bullet uses (link friction x the world's) and a compliant link keeps its own
  // stiffness; margin = gap = kContactDistance_m lists contacts within 1 mm without forces
  const auto robot_geom = [&](const LinkModel& l) {
    // a frictionless link (a ball caster) gets frictionless contacts (condim 1): MuJoCo's
    // friction pyramid degenerates at a friction of 0
    const double mu = l.friction * ground;
    std::string a = " friction=\"" + n(mu) + " 0.005 0.0001\" condim=\"" + (mu > 0 ? "3" : "1") + "\" priority=\"1\"" +
                    " contype=\"" + std::to_string(kRobotType) + "\" conaffinity=\"" +
                    std::to_string(kRobotAffinity) + "\" group=\"" + std::to_string(kRobotGroup) +
                    "\" margin=\"" + n(kContactDistance_m) + "\" gap=\"" + n(kContactDistance_m) + "\"";
    // rigid contacts: the stiffest MuJoCo recommends (time constant two steps, critically
    // damped); compliant ones: the link's stiffness and damping directly
    if (l.contact_stiffness_n_m > 0) {
      a += " solref=\"" + n(-l.contact_stiffness_n_m) + " " + n(-l.contact_damping_n_s_m) + "\"";
    } else {
      a += " solref=\"" + n(2 * dt_s) + " 1\"";
    }
    return a;
  };
  const std::string world_geom = " contype=\"" + std::to_string(kWorldType) + "\" conaffinity=\"" +
                                 std::to_string(kWorldAffinity) + "\" group=\"" +
                                 std::to_string(kWorldGroup) + "\"";

  std::ostringstream x;
  x << "<mujoco model=\"" << model.robot().name << "\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"false\" boundmass=\"0\" boundinertia=\"0\"/>\n"
    << "  <option timestep=\"" << n(dt_s) << "\" gravity=\"0 0 " << n(-kGravity_m_s2)
    << "\" integrator=\"implicit\"/>\n"
    << "  <size njmax=\"" << kMaxConstraintRows << "\" nconmax=\"" << kMaxContacts << "\"/>\n"
    << "  <worldbody>\n"
    << "    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\"" << world_geom << "/>\n";
  for (int b = 0; b < world.box_size(); ++b) {
    const schema::Box& box = world.box(b);
    x << "    <geom name=\"box" << b << "\" type=\"box\" size=\"" << n(box.size_m().x() / 2) << " "
      << n(box.size_m().y() / 2) << " " << n(box.size_m().z() / 2) << "\" pos=\""
      << n(box.centre_m().x()) << " " << n(box.centre_m().y()) << " " << n(box.centre_m().z())
      << "\" quat=\"" << quat(btQuaternion(btVector3(0, 0, 1), box.yaw_rad())) << "\"" << world_geom
      << "/>\n";
  }
  std::vector<std::vector<std::size_t>> children(links.size());
  for (std::size_t i = 1; i < links.size(); ++i)
    children[static_cast<std::size_t>(links[i].parent)].push_back(i);
  // every body frame is its link's centre-of-mass frame, as in the Bullet model
  const auto write_body = [&](const auto& self, std::size_t i, int depth) -> void {
    const LinkModel& l = links[i];
    const std::string pad(static_cast<std::size_t>(2 * depth + 4), ' ');
    x << pad << "<body name=\"" << body_name(i) << "\"";
    if (i > 0) {
      // at joint position 0: this com frame in the parent's
      const btQuaternion in_parent = l.rot_parent_to_this.inverse();
      const btVector3 pos = l.parent_com_to_pivot_m + quatRotate(in_parent, l.pivot_to_com_m);
      x << " pos=\"" << v3(pos) << "\" quat=\"" << quat(in_parent) << "\"";
    }
    x << ">\n";
    if (i == 0) {
      x << pad << "  <freejoint name=\"" << joint_name(i) << "\"/>\n";
    } else if (l.joint != JointKind::kFixed) {
      x << pad << "  <joint name=\"" << joint_name(i) << "\" type=\""
        << (l.joint == JointKind::kRevolute ? "hinge" : "slide") << "\" axis=\"" << v3(l.axis_in_com)
        << "\" pos=\"" << v3(-l.pivot_to_com_m) << "\"";
      if (l.limited) x << " limited=\"true\" range=\"" << n(l.lower) << " " << n(l.upper) << "\"";
      x << "/>\n";
    }
    if (l.mass_kg > 0) {
      x << pad << "  <inertial pos=\"0 0 0\" mass=\"" << n(l.mass_kg) << "\" diaginertia=\""
        << v3(l.inertia_kg_m2) << "\"/>\n";
    }
    for (std::size_t s = 0; s < l.shapes.size(); ++s) {
      const physics::ShapeModel& shape = l.shapes[s];
      const btVector3& h = shape.half_extents_m;
      x << pad << "  <geom type=\"";
      switch (shape.kind) {
        case ShapeKind::kBox:
          x << "box\" size=\"" << v3(h) << "\"";
          break;
        case ShapeKind::kCylinder:
          x << "cylinder\" size=\"" << n(h.x()) << " " << n(h.z()) << "\"";
          break;
        case ShapeKind::kSphere:
          x << "sphere\" size=\"" << n(h.x()) << "\"";
          break;
      }
      x << " pos=\"" << v3(shape.in_com.getOrigin()) << "\" quat=\"" << quat(shape.in_com.getRotation())
        << "\"" << robot_geom(l) << "/>\n";
    }
    for (std::size_t c : children[i]) self(self, c, depth + 1);
    x << pad << "</body>\n";
  };
  write_body(write_body, 0, 0);
  x << "  </worldbody>\n  <actuator>\n";
  const std::vector<DeviceModel>& devices = model.devices();
  for (std::size_t i = 0; i < devices.size(); ++i) {
    const DeviceModel& d = devices[i];
    if (!is_actuator(d.type)) continue;
    const double effort = d.max_effort > 0 ? d.max_effort : kUnlimitedEffort;
    x << "    <velocity name=\"device" << i << "\" joint=\"" << joint_name(static_cast<std::size_t>(d.link))
      << "\" kv=\"1\" forcelimited=\"false\" forcerange=\"" << n(-effort) << " "
      << n(effort) << "\"/>\n";
  }
  x << "  </actuator>\n</mujoco>\n";
  return x.str();
}

std::shared_ptr<const MujocoModel> build_mujoco_model(std::shared_ptr<const physics::RobotModel> robot,
                                                      double dt_s) {
  auto out = std::make_shared<MujocoModel>();
  out->robot = robot;
  out->dt_s = dt_s;
  const std::string xml = mjcf_text(*robot, dt_s);
  // compile from memory: a virtual file system holding the one file
  static const char* const kFile = "robot.xml";
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  if (mj_makeEmptyFileVFS(&vfs, kFile, static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("MuJoCo: cannot make its in-memory file");
  }
  std::memcpy(vfs.filedata[vfs.nfile - 1], xml.data(), xml.size());
  char error[1000] = {};
  out->m = mj_loadXML(kFile, &vfs, error, sizeof error);
  mj_deleteVFS(&vfs);
  if (out->m == nullptr) {
    throw InputError(robot->robot().spec_file.string(), "robot",
                     std::string("MuJoCo cannot compile the robot: ") + error, robot->robot().name);
  }
  const mjModel* m = out->m;
  const std::vector<LinkModel>& links = robot->links();
  out->link_body.assign(links.size(), -1);
  out->body_link.assign(static_cast<std::size_t>(m->nbody), -1);
  out->link_qpos.assign(links.size(), -1);
  out->link_dof.assign(links.size(), -1);
  for (std::size_t i = 0; i < links.size(); ++i) {
    const int b = mj_name2id(m, mjOBJ_BODY, body_name(i).c_str());
    out->link_body[i] = b;
    out->body_link[static_cast<std::size_t>(b)] = static_cast<int>(i);
    const int j = mj_name2id(m, mjOBJ_JOINT, joint_name(i).c_str());
    if (j >= 0) {
      out->link_qpos[i] = m->jnt_qposadr[j];
      out->link_dof[i] = m->jnt_dofadr[j];
    }
  }
  const std::vector<DeviceModel>& devices = robot->devices();
  out->device_actuator.assign(devices.size(), -1);
  for (std::size_t i = 0; i < devices.size(); ++i) {
    out->device_actuator[i] = mj_name2id(m, mjOBJ_ACTUATOR, ("device" + std::to_string(i)).c_str());
  }
  // each servo's velocity gain from its joint's inertia (kServoLoopSteps)
  for (int a = 0; a < m->nu; ++a) {
    const int dof = m->jnt_dofadr[m->actuator_trnid[2 * a]];
    const double kv = m->dof_M0[dof] / (kServoLoopSteps * dt_s);
    out->m->actuator_gainprm[mjNGAIN * a] = kv;
    out->m->actuator_biasprm[mjNBIAS * a + 2] = -kv;
  }
  out->box_geom.assign(static_cast<std::size_t>(m->ngeom), 0);
  for (int b = 0; b < robot->robot().spec.world().box_size(); ++b) {
    out->box_geom[static_cast<std::size_t>(mj_name2id(m, mjOBJ_GEOM, ("box" + std::to_string(b)).c_str()))] = 1;
  }
  return out;
}

struct MujocoWorld::Impl {
  std::shared_ptr<const MujocoModel> shared;
  const physics::RobotModel& robot;
  physics::WorldSettings settings;
  double dt_s = 0;
  mjModel* m = nullptr;  // this world's copy (its time step; torque_off changes it)
  mjData* d = nullptr;

  std::vector<double> targets, from_targets;  // per device, as physics::World
  bool interpolate = false;
  bool torque_is_off = false;
  double force_threshold_n = 0;
  std::vector<btVector3> point_velocity_m_s, acceleration_m_s2;
  std::vector<char> link_touches;
  std::vector<double> link_force_n;                 // contact_switch: normal force per link
  std::vector<btVector3> scratch_point_velocity_m_s;  // step(): this tick's, before the swap
  bool touched_obstacle = false;
  long long ticks = 0;

  Impl(std::shared_ptr<const MujocoModel> model, const physics::Placement& placement,
       const physics::WorldSettings& s)
      : shared(std::move(model)), robot(*shared->robot), settings(s) {
    if (placement.pose == nullptr) throw std::invalid_argument("MujocoWorld: Placement.pose is required");
    dt_s = settings.control_period_s / std::max(settings.substeps, 1);
    if (dt_s != shared->dt_s) {
      // the contacts' stiffness was compiled for the model's step
      throw std::invalid_argument("MujocoWorld: a model compiled for steps of " + std::to_string(shared->dt_s) +
                                  " s, the world steps " + std::to_string(dt_s) + " s");
    }
    m = mj_copyModel(nullptr, shared->m);  // this world's own: update_servos changes its gains
    d = mj_makeData(m);
    place(placement);
    build_devices();
  }
  ~Impl() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }

  int body(int link) const { return shared->link_body[static_cast<std::size_t>(link)]; }

  // the com frame of a link in the world
  btTransform com_frame(int link) const {
    const int b = body(link);
    const mjtNum* p = d->xpos + 3 * b;
    const mjtNum* q = d->xquat + 4 * b;
    return btTransform(btQuaternion(q[1], q[2], q[3], q[0]), btVector3(p[0], p[1], p[2]));
  }

  void place(const physics::Placement& placement) {
    const std::vector<LinkModel>& links = robot.links();
    const schema::Pose& pose = *placement.pose;
    const double x_m = placement.place ? placement.x_m : pose.x_m();
    const double y_m = placement.place ? placement.y_m : pose.y_m();
    const double yaw_rad = placement.place ? placement.yaw_rad : pose.yaw_rad();
    const btTransform base =
        btTransform(btQuaternion(btVector3(0, 0, 1), yaw_rad), btVector3(x_m, y_m, pose.z_m())) *
        links[0].com_in_link;
    const int root = shared->link_qpos[0];
    d->qpos[root + 0] = base.getOrigin().x();
    d->qpos[root + 1] = base.getOrigin().y();
    d->qpos[root + 2] = base.getOrigin().z();
    const btQuaternion q = base.getRotation();
    d->qpos[root + 3] = q.w();
    d->qpos[root + 4] = q.x();
    d->qpos[root + 5] = q.y();
    d->qpos[root + 6] = q.z();
    const auto set_joints = [&](const schema::Pose& p, double share) {
      for (const auto& j : p.joint()) {
        const int link = robot.joint_link(j.joint());
        if (link <= 0) continue;
        const int a = shared->link_qpos[static_cast<std::size_t>(link)];
        if (a < 0) continue;
        d->qpos[a] += share * (j.position_rad() - d->qpos[a]);
      }
    };
    set_joints(pose, 1);
    if (placement.blend_toward != nullptr) {
      set_joints(*placement.blend_toward, placement.blend);
      // rest on the ground: the lowest point of any robot shape kRestClearance_m above z = 0
      mj_kinematics(m, d);
      double lowest = std::numeric_limits<double>::infinity();
      for (int g = 0; g < m->ngeom; ++g) {
        if (m->geom_group[g] != kRobotGroup) continue;
        const mjtNum* R = d->geom_xmat + 9 * g;  // row-major: R[6..8] is the world z row
        const mjtNum* size = m->geom_size + 3 * g;
        double reach = 0;
        switch (m->geom_type[g]) {
          case mjGEOM_SPHERE:
            reach = size[0];
            break;
          case mjGEOM_CYLINDER:
            reach = size[0] * std::sqrt(R[6] * R[6] + R[7] * R[7]) + size[1] * std::fabs(R[8]);
            break;
          default:  // box
            reach = size[0] * std::fabs(R[6]) + size[1] * std::fabs(R[7]) + size[2] * std::fabs(R[8]);
        }
        lowest = std::min(lowest, d->geom_xpos[3 * g + 2] - reach);
      }
      d->qpos[root + 2] += physics::kRestClearance_m - lowest;
    }
    mj_forward(m, d);
  }

  void build_devices() {
    const std::vector<DeviceModel>& devices = robot.devices();
    targets.assign(devices.size(), 0);
    interpolate = robot.robot().spec.servo_model().interpolate_targets();
    force_threshold_n = robot.robot().spec.contact_switch().normal_force_threshold_n();
    acceleration_m_s2.assign(devices.size(), btVector3(0, 0, 0));
    for (std::size_t i = 0; i < devices.size(); ++i) {
      const DeviceModel& dev = devices[i];
      if (dev.type != schema::Device::JOINT_POSITION) continue;
      const LinkModel& l = robot.links()[static_cast<std::size_t>(dev.link)];
      double target = clamp(joint(dev.link), dev.min, dev.max);
      if (l.limited) target = clamp(target, l.lower, l.upper);
      targets[i] = target;
    }
    from_targets = targets;
    link_touches.assign(robot.links().size(), 0);
    point_velocities(point_velocity_m_s);
  }

  double joint(int link) const {
    const int a = shared->link_qpos[static_cast<std::size_t>(link)];
    return a < 0 ? 0.0 : d->qpos[a];
  }
  double joint_speed(int link) const {
    const int a = shared->link_dof[static_cast<std::size_t>(link)];
    return a < 0 ? 0.0 : d->qvel[a];
  }

  // each servo's speed target (position servos: chasing the target, as physics::World), and
  // its force: the velocity loop inside the integrator, or its effort applied when saturated
  void update_servos(int substep) {
    const std::vector<DeviceModel>& devices = robot.devices();
    const double time_constant_s = std::max(kServoTimeConstant_s, dt_s);
    const int substeps = std::max(settings.substeps, 1);
    const double share = static_cast<double>(substep + 1) / substeps;
    for (std::size_t i = 0; i < devices.size(); ++i) {
      const DeviceModel& dev = devices[i];
      const int a = shared->device_actuator[i];
      if (a < 0) continue;
      double speed = targets[i];
      if (dev.type == schema::Device::JOINT_POSITION) {
        const double target = interpolate ? from_targets[i] + share * (targets[i] - from_targets[i]) : targets[i];
        speed = (target - joint(dev.link)) / time_constant_s;
        if (dev.max_speed > 0) speed = clamp(speed, -dev.max_speed, dev.max_speed);
      }
      const int dof = shared->link_dof[static_cast<std::size_t>(dev.link)];
      const double kv = shared->m->actuator_gainprm[mjNGAIN * a];
      const double effort = shared->m->actuator_forcerange[2 * a + 1];
      const double force = kv * (speed - joint_speed(dev.link));
      const bool saturated = std::fabs(force) > effort;
      m->actuator_gainprm[mjNGAIN * a] = torque_is_off || saturated ? 0.0 : kv;
      m->actuator_biasprm[mjNBIAS * a + 2] = torque_is_off || saturated ? 0.0 : -kv;
      d->ctrl[a] = speed;
      d->qfrc_applied[dof] = torque_is_off || !saturated ? 0.0 : std::copysign(effort, force);
    }
  }

  // contacts now: whether a robot link touches a world box; with `record_links` also which
  // links touch anything outside the robot (within kContactDistance_m, or with the contact
  // switch's normal force)
  bool scan_contacts(bool record_links) {
    if (record_links) std::fill(link_touches.begin(), link_touches.end(), 0);
    const bool by_force = record_links && force_threshold_n > 0;
    if (by_force) link_force_n.assign(link_touches.size(), 0.0);
    bool box = false;
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      const int l1 = shared->body_link[static_cast<std::size_t>(m->geom_bodyid[con.geom1])];
      const int l2 = shared->body_link[static_cast<std::size_t>(m->geom_bodyid[con.geom2])];
      if ((l1 < 0) == (l2 < 0)) continue;
      const int link = l1 >= 0 ? l1 : l2;
      const int other = l1 >= 0 ? con.geom2 : con.geom1;
      if (by_force) {
        mjtNum f[6];
        mj_contactForce(m, d, c, f);
        link_force_n[static_cast<std::size_t>(link)] += f[0];
      }
      if (con.dist > kContactDistance_m) continue;
      if (shared->box_geom[static_cast<std::size_t>(other)]) box = true;
      if (record_links && !by_force) link_touches[static_cast<std::size_t>(link)] = 1;
    }
    if (by_force) {
      for (std::size_t l = 0; l < link_touches.size(); ++l) link_touches[l] = link_force_n[l] >= force_threshold_n ? 1 : 0;
    }
    return box;
  }

  // world velocity of every accelerometer point (zero for other devices)
  void point_velocities(std::vector<btVector3>& out) const {
    const std::vector<DeviceModel>& devices = robot.devices();
    out.assign(devices.size(), btVector3(0, 0, 0));
    for (std::size_t i = 0; i < devices.size(); ++i) {
      const DeviceModel& dev = devices[i];
      if (dev.type != schema::Device::ACCELEROMETER) continue;
      mjtNum v[6];
      mj_objectVelocity(m, d, mjOBJ_BODY, body(dev.link), v, 0);  // world frame, at the com
      const btVector3 omega(v[0], v[1], v[2]), linear(v[3], v[4], v[5]);
      const btVector3 offset = com_frame(dev.link).getBasis() * dev.origin_in_com_m;
      out[i] = linear + omega.cross(offset);
    }
  }

  double read(std::size_t device) const {
    const DeviceModel& dev = robot.devices()[device];
    double value = 0;
    switch (dev.type) {
      case schema::Device::JOINT_VELOCITY:
      case schema::Device::JOINT_POSITION:
        value = targets[device];
        break;
      case schema::Device::JOINT_ANGLE:
        value = joint(dev.link);
        break;
      case schema::Device::PROXIMITY: {
        // the closest hit of any ray of the cone on the world (the robot's own geoms excluded)
        const btTransform frame = com_frame(dev.link);
        const btVector3 from = frame * dev.origin_in_com_m;
        const mjtNum pnt[3] = {from.x(), from.y(), from.z()};
        const mjtByte groups[mjNGROUP] = {1, 0, 0, 0, 0, 0};
        for (const btVector3& ray : dev.rays_in_com) {
          const btVector3 dir = frame.getBasis() * ray;
          const mjtNum vec[3] = {dir.x(), dir.y(), dir.z()};
          int geom = -1;
          const mjtNum dist = mj_ray(m, d, pnt, vec, groups, 1, -1, &geom);
          if (geom >= 0 && dist >= 0 && dist <= dev.range_m) value = std::max(value, 1 - dist / dev.range_m);
        }
        break;
      }
      case schema::Device::CONTACT:
        value = link_touches[static_cast<std::size_t>(dev.link)] ? 1 : 0;
        break;
      case schema::Device::ACCELEROMETER: {
        const btVector3 proper = acceleration_m_s2[device] + btVector3(0, 0, kGravity_m_s2);
        value = proper.dot(com_frame(dev.link).getBasis() * dev.direction_in_com);
        break;
      }
      default:
        break;
    }
    return clamp(value, dev.min, dev.max);
  }
};

MujocoWorld::MujocoWorld(std::shared_ptr<const MujocoModel> model, const physics::Placement& placement,
                         const physics::WorldSettings& settings)
    : impl_(std::make_unique<Impl>(std::move(model), placement, settings)) {}

MujocoWorld::~MujocoWorld() = default;

void MujocoWorld::read_devices(std::vector<double>& raw) const {
  const std::size_t count = impl_->robot.devices().size();
  raw.resize(count);
  for (std::size_t i = 0; i < count; ++i) raw[i] = impl_->read(i);
}

void MujocoWorld::command(const std::vector<int>& commands) {
  Impl& w = *impl_;
  const std::vector<DeviceModel>& devices = w.robot.devices();
  const std::size_t count = std::min(commands.size(), devices.size());
  w.from_targets = w.targets;
  for (std::size_t i = 0; i < count; ++i) {
    const DeviceModel& dev = devices[i];
    if (!is_actuator(dev.type) || commands[i] == 0) continue;
    const double step = max_target_step(w.robot.robot(), i);
    double target = clamp(w.targets[i] + (commands[i] > 0 ? step : -step), dev.min, dev.max);
    const LinkModel& l = w.robot.links()[static_cast<std::size_t>(dev.link)];
    if (dev.type == schema::Device::JOINT_POSITION && l.limited) target = clamp(target, l.lower, l.upper);
    w.targets[i] = target;
  }
}

void MujocoWorld::torque_off() { impl_->torque_is_off = true; }

void MujocoWorld::step() {
  Impl& w = *impl_;
  w.touched_obstacle = false;
  for (int s = 0; s < std::max(w.settings.substeps, 1); ++s) {
    w.update_servos(s);
    mj_step(w.m, w.d);
    w.touched_obstacle = w.scan_contacts(false) || w.touched_obstacle;
  }
  for (const int full : {mjWARN_CONTACTFULL, mjWARN_CNSTRFULL, mjWARN_BADQACC}) {
    if (w.d->warning[full].number > 0) {
      throw std::runtime_error("MuJoCo: " + std::string(full == mjWARN_BADQACC ? "the simulation diverged"
                                                                              : "out of room for contacts or constraints") +
                               " at " + std::to_string(w.ticks) + " ticks");
    }
  }
  ++w.ticks;
  w.scan_contacts(true);
  std::vector<btVector3>& now = w.scratch_point_velocity_m_s;
  w.point_velocities(now);
  for (std::size_t i = 0; i < now.size(); ++i) {
    w.acceleration_m_s2[i] = (now[i] - w.point_velocity_m_s[i]) / w.settings.control_period_s;
  }
  std::swap(w.point_velocity_m_s, now);
}

double MujocoWorld::joint_position(std::size_t device) const {
  const DeviceModel& dev = impl_->robot.devices().at(device);
  if (dev.type != schema::Device::JOINT_ANGLE && !is_actuator(dev.type)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return impl_->joint(dev.link);
}

physics::BaseState MujocoWorld::base() const {
  const btTransform link = impl_->com_frame(0) * impl_->robot.links()[0].com_in_link.inverse();
  physics::BaseState s;
  s.x_m = link.getOrigin().x();
  s.y_m = link.getOrigin().y();
  s.z_m = link.getOrigin().z();
  link.getBasis().getEulerZYX(s.yaw_rad, s.pitch_rad, s.roll_rad);
  return s;
}

void MujocoWorld::link_poses(std::vector<LinkPose>& out) const {
  const std::vector<physics::LinkModel>& links = impl_->robot.links();
  out.resize(links.size());
  for (std::size_t i = 0; i < links.size(); ++i) {
    out[i] = physics::link_pose(impl_->com_frame(static_cast<int>(i)) * links[i].com_in_link.inverse());
  }
}

void MujocoWorld::link_centres(std::vector<std::array<double, 3>>& out) const {
  const std::size_t count = impl_->robot.links().size();
  out.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const btVector3 p = impl_->com_frame(static_cast<int>(i)).getOrigin();
    out[i] = {p.x(), p.y(), p.z()};
  }
}

bool MujocoWorld::touched_obstacle() const { return impl_->touched_obstacle; }

double MujocoWorld::time_s() const {
  return static_cast<double>(impl_->ticks) * impl_->settings.control_period_s;
}

}  // namespace ihu::mujoco
