#include "society/robot_description.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include <console_bridge/console.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "society/exact_text.hpp"
#include "society/input_error.hpp"
#include "society/messages.hpp"
#include "society/text_proto.hpp"

namespace ihu {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void check_tree_links(const std::string& file, const urdf::ModelInterface& urdf);

// A model whose links form a cycle holds itself: each link owns its children (shared_ptr), so
// the cycle would outlive the model (LeakSanitizer: 1,680 bytes in 25 allocations for the
// test's cyclic URDF). Cutting every link's hold on its children frees it with the model.
void cut_link_cycles(const urdf::ModelInterface& urdf) {
  for (const auto& [name, link] : urdf.links_) {
    link->child_links.clear();
    link->child_joints.clear();
  }
}

// urdfdom accepts a link that is the child of two joints, which makes its link graph a cycle
// (the physics model builder would recurse for ever): every link must hang from one joint, and
// every link be reached once from the root.
void check_tree(const std::string& file, const urdf::ModelInterface& urdf) {
  try {
    check_tree_links(file, urdf);
  } catch (...) {
    cut_link_cycles(urdf);
    throw;
  }
}

void check_tree_links(const std::string& file, const urdf::ModelInterface& urdf) {
  std::map<std::string, std::string> parent_joint;  // child link -> the joint it hangs from
  for (const auto& [name, joint] : urdf.joints_) {
    const auto [it, fresh] = parent_joint.emplace(joint->child_link_name, name);
    if (!fresh) {
      throw InputError(file, "joint", "link '" + joint->child_link_name + "' is the child of joints '" +
                                          it->second + "' and '" + name + "': the joints must form a tree",
                       name);
    }
  }
  const urdf::LinkConstSharedPtr root = urdf.getRoot();
  if (!root) throw InputError(file, "link", "no root link (every link has a parent: a cycle)", "");
  std::set<std::string> seen;
  std::vector<urdf::LinkConstSharedPtr> stack{root};
  while (!stack.empty()) {
    const urdf::LinkConstSharedPtr link = stack.back();
    stack.pop_back();
    if (!seen.insert(link->name).second) {
      throw InputError(file, "link", "reached twice from the root: the joints form a cycle", link->name);
    }
    for (const auto& child : link->child_links) stack.push_back(child);
  }
}

// Every number of the URDF the models read is finite, and those that are sizes, masses,
// inertias, efforts, speeds, damping or friction are not negative.
void check_urdf_numbers(const std::string& file, const urdf::ModelInterface& urdf) {
  const auto finite = [&](const std::string& field, double v) {
    if (!std::isfinite(v)) throw InputError(file, field, "must be a finite number", num(v));
  };
  const auto not_negative = [&](const std::string& field, double v) {
    finite(field, v);
    if (v < 0) throw InputError(file, field, "must not be negative", num(v));
  };
  const auto pose = [&](const std::string& field, const urdf::Pose& p) {
    finite(field + ".xyz.x", p.position.x);
    finite(field + ".xyz.y", p.position.y);
    finite(field + ".xyz.z", p.position.z);
    for (double q : {p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w})
      finite(field + ".rpy", q);
  };
  for (const auto& [name, link] : urdf.links_) {
    const std::string at = "link[" + name + "]";
    if (link->inertial) {
      const urdf::Inertial& in = *link->inertial;
      pose(at + ".inertial.origin", in.origin);
      not_negative(at + ".inertial.mass", in.mass);
      not_negative(at + ".inertial.inertia.ixx", in.ixx);
      not_negative(at + ".inertial.inertia.iyy", in.iyy);
      not_negative(at + ".inertial.inertia.izz", in.izz);
      finite(at + ".inertial.inertia.ixy", in.ixy);
      finite(at + ".inertial.inertia.ixz", in.ixz);
      finite(at + ".inertial.inertia.iyz", in.iyz);
    }
    for (std::size_t c = 0; c < link->collision_array.size(); ++c) {
      const urdf::Collision& col = *link->collision_array[c];
      const std::string cat = at + ".collision[" + std::to_string(c) + "]";
      pose(cat + ".origin", col.origin);
      if (!col.geometry) continue;
      switch (col.geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*col.geometry);
          not_negative(cat + ".geometry.box.size.x", b.dim.x);
          not_negative(cat + ".geometry.box.size.y", b.dim.y);
          not_negative(cat + ".geometry.box.size.z", b.dim.z);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& cy = static_cast<const urdf::Cylinder&>(*col.geometry);
          not_negative(cat + ".geometry.cylinder.radius", cy.radius);
          not_negative(cat + ".geometry.cylinder.length", cy.length);
          break;
        }
        case urdf::Geometry::SPHERE:
          not_negative(cat + ".geometry.sphere.radius",
                       static_cast<const urdf::Sphere&>(*col.geometry).radius);
          break;
        default:
          break;
      }
    }
  }
  for (const auto& [name, joint] : urdf.joints_) {
    const std::string at = "joint[" + name + "]";
    pose(at + ".origin", joint->parent_to_joint_origin_transform);
    finite(at + ".axis.x", joint->axis.x);
    finite(at + ".axis.y", joint->axis.y);
    finite(at + ".axis.z", joint->axis.z);
    if (joint->limits) {
      finite(at + ".limit.lower", joint->limits->lower);
      finite(at + ".limit.upper", joint->limits->upper);
      not_negative(at + ".limit.effort", joint->limits->effort);
      not_negative(at + ".limit.velocity", joint->limits->velocity);
      if (joint->limits->lower > joint->limits->upper) {
        throw InputError(file, at + ".limit.lower", "must not exceed the upper limit " +
                                                        num(joint->limits->upper),
                         num(joint->limits->lower));
      }
    }
    if (joint->dynamics) {
      not_negative(at + ".dynamics.damping", joint->dynamics->damping);
      not_negative(at + ".dynamics.friction", joint->dynamics->friction);
    }
  }
}

// Catches urdfdom's console messages so a parse error becomes part of our one-line error.
class FirstUrdfError : public console_bridge::OutputHandler {
 public:
  FirstUrdfError() { console_bridge::useOutputHandler(this); }
  ~FirstUrdfError() override { console_bridge::restorePreviousOutputHandler(); }
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_.empty()) first_ = text;
  }
  const std::string& first() const { return first_; }

 private:
  std::string first_;
};

bool is_actuator_type(schema::Device::Type t) {
  return t == schema::Device::JOINT_VELOCITY || t == schema::Device::JOINT_POSITION;
}

bool needs_joint(schema::Device::Type t) {
  return is_actuator_type(t) || t == schema::Device::JOINT_ANGLE;
}

// Checks one device against the URDF; `field` is e.g. "device[3]".
void validate_device(const std::string& file, const std::string& field,
                     const schema::Device& d, const urdf::ModelInterface& urdf) {
  if (d.name().empty()) {
    throw InputError(file, field + ".name", "must be set", "");
  }
  // device names travel in DDS messages bounded to 48 characters, and in measurement names
  if (d.name().size() > 32) {
    throw InputError(file, field + ".name", "must be at most 32 characters", d.name());
  }
  if (d.kind() == schema::Device::KIND_UNSET) {
    throw InputError(file, field + ".kind", "must be SENSOR or ACTUATOR", "KIND_UNSET");
  }
  if (d.type() == schema::Device::TYPE_UNSET) {
    throw InputError(file, field + ".type", "must be set", "TYPE_UNSET");
  }
  const bool actuator = d.kind() == schema::Device::ACTUATOR;
  if (actuator != is_actuator_type(d.type())) {
    throw InputError(file, field + ".type", "does not fit kind " + schema::Device::Kind_Name(d.kind()),
                     schema::Device::Type_Name(d.type()));
  }
  if (needs_joint(d.type())) {
    auto joint = urdf.getJoint(d.joint());
    if (!joint) {
      throw InputError(file, field + ".joint", "no such joint in the URDF", d.joint());
    }
    if (joint->type == urdf::Joint::FIXED || joint->type == urdf::Joint::FLOATING ||
        joint->type == urdf::Joint::PLANAR) {
      throw InputError(file, field + ".joint", "must be revolute, continuous or prismatic", d.joint());
    }
  } else if (!urdf.getLink(d.link())) {
    throw InputError(file, field + ".link", "no such link in the URDF", d.link());
  }
  if (!std::isfinite(d.min()))
    throw InputError(file, field + ".min", "must be finite", num(d.min()));
  if (!std::isfinite(d.max()))
    throw InputError(file, field + ".max", "must be finite", num(d.max()));
  if (!(d.min() < d.max())) {
    throw InputError(file, field + ".max", "must exceed min " + num(d.min()), num(d.max()));
  }
  if (actuator) {
    if (!(d.command_step() > 0) || d.command_step() > d.max() - d.min()) {
      throw InputError(file, field + ".command_step", "must be in (0, max - min]",
                       num(d.command_step()));
    }
    if (d.has_max_effort() && !(d.max_effort() > 0)) {
      throw InputError(file, field + ".max_effort", "must be positive", num(d.max_effort()));
    }
  } else {
    if (!(d.resolution() > 0) || d.resolution() > d.max() - d.min()) {
      throw InputError(file, field + ".resolution", "must be in (0, max - min]",
                       num(d.resolution()));
    }
    if ((d.max() - d.min()) / d.resolution() > 1e6) {  // quantisation steps fit an int
      throw InputError(file, field + ".resolution", "gives more than 1e6 steps over [min, max]",
                       num(d.resolution()));
    }
  }
  if (d.type() == schema::Device::PROXIMITY) {
    if (!(d.range_m() > 0)) {
      throw InputError(file, field + ".range_m", "must be positive", num(d.range_m()));
    }
    if (d.rays() < 1 || d.rays() > 32) {
      throw InputError(file, field + ".rays", "must be in [1, 32]", std::to_string(d.rays()));
    }
    if (!(d.cone_rad() >= 0 && d.cone_rad() <= 3.14159265358979323846)) {
      throw InputError(file, field + ".cone_rad", "must be in [0, pi]", num(d.cone_rad()));
    }
  }
  const bool angle_role = d.role() == schema::Device::SWING_ANGLE || d.role() == schema::Device::KNEE_ANGLE;
  const bool foot_role = d.role() == schema::Device::FRONT_FOOT || d.role() == schema::Device::HIND_FOOT;
  if ((angle_role && d.type() != schema::Device::JOINT_ANGLE) ||
      (foot_role && d.type() != schema::Device::CONTACT)) {
    throw InputError(file, field + ".role",
                     std::string("needs a ") + (angle_role ? "JOINT_ANGLE" : "CONTACT") + " device, not " +
                         schema::Device::Type_Name(d.type()),
                     schema::Device::Role_Name(d.role()));
  }
  if (d.type() == schema::Device::ACCELEROMETER && (d.axis() < 0 || d.axis() > 2)) {
    throw InputError(file, field + ".axis", "must be 0, 1 or 2", std::to_string(d.axis()));
  }
}

}  // namespace

int contact_below_joint(const RobotDescription& robot, const std::string& joint) {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(robot.urdf_xml);
  if (!urdf) return -1;
  const auto j = urdf->joints_.find(joint);
  if (j == urdf->joints_.end()) return -1;
  const std::string& top = j->second->child_link_name;
  for (std::size_t i = 0; i < robot.devices.size(); ++i) {
    const schema::Device& d = robot.spec.device(static_cast<int>(i));
    if (d.type() != schema::Device::CONTACT) continue;
    // from the sensor's link up to the root: does the path pass the joint's child link?
    for (urdf::LinkConstSharedPtr l = urdf->getLink(d.link()); l; l = l->getParent()) {
      if (l->name == top) return static_cast<int>(i);
    }
  }
  return -1;
}

int RobotDescription::device_index(const std::string& device_name) const {
  for (std::size_t i = 0; i < devices.size(); ++i) {
    if (devices[i].name == device_name) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

const schema::Pose& RobotDescription::pose(const std::string& pose_name) const {
  for (const auto& p : spec.pose()) {
    if (p.name() == pose_name) {
      return p;
    }
  }
  throw InputError(spec_file.string(), "pose", "robot " + name + " has no such pose", pose_name);
}

double max_target_step(const RobotDescription& robot, std::size_t index) {
  const double step = robot.devices.at(index).command_step;
  const auto& safety = robot.spec.safety();
  return safety.has_max_step_rad() ? std::min(step, safety.max_step_rad()) : step;
}

std::filesystem::path default_robots_root() {
  if (const char* env = std::getenv("IHU_ROBOTS_DIR")) {
    return env;
  }
  return std::filesystem::path(IHU_SOURCE_DIR) / "robots";
}

std::filesystem::path robot_directory(const std::filesystem::path& robots_root,
                                      const std::string& name) {
  const auto dir = robots_root / name;
  if (name.empty() || name.find('/') != std::string::npos ||
      !std::filesystem::is_regular_file(dir / "robot.pbtxt")) {
    throw InputError(robots_root.string(), "robot", "unknown robot (no " + name + "/robot.pbtxt)",
                     name);
  }
  return dir;
}

namespace {

// `as_base`: loaded as another robot's base, which may not have a base itself
RobotDescription load_robot_folder(const std::filesystem::path& robots_root,
                                   const std::string& name, bool as_base) {
  RobotDescription robot;
  robot.directory = robot_directory(robots_root, name);
  robot.spec_file = robot.directory / "robot.pbtxt";
  const std::string file = robot.spec_file.string();
  parse_text_proto(robot.spec_file, robot.spec);
  const schema::Robot& spec = robot.spec;

  if (spec.name() != name) {
    throw InputError(file, "name", "must equal the folder name " + name, spec.name());
  }
  if (name.size() > 32) {  // robot names travel in DDS messages bounded to 48 characters
    throw InputError(file, "name", "must be at most 32 characters", name);
  }
  robot.name = name;
  std::filesystem::path urdf_dir = robot.directory;
  if (spec.has_base()) {
    if (as_base || spec.base() == name) {
      throw InputError(file, "base", "a base robot cannot extend another (one level only)",
                       spec.base());
    }
    const RobotDescription base = load_robot_folder(robots_root, spec.base(), true);
    schema::Robot merged = base.spec;
    merged.MergeFrom(spec);
    merged.clear_base();
    if (!spec.has_urdf()) urdf_dir = base.directory;
    robot.spec = std::move(merged);
  }
  if (spec.urdf().empty()) {
    throw InputError(file, "urdf", "must name the URDF file", "");
  }
  robot.urdf_file = urdf_dir / spec.urdf();
  robot.urdf_xml = read_file(robot.urdf_file);
  urdf::ModelInterfaceSharedPtr urdf;
  std::string urdf_error;
  {
    FirstUrdfError errors;
    urdf = urdf::parseURDF(robot.urdf_xml);
    urdf_error = errors.first();
  }
  // urdfdom returns a model even after some errors (a mass of "nan" is "not a float": it drops
  // the link's inertial and goes on), so any error it reported refuses the file
  if (!urdf || !urdf_error.empty()) {
    throw InputError(robot.urdf_file.string(), "robot",
                     "malformed URDF: " + (urdf_error.empty() ? std::string("urdfdom refused it") : urdf_error),
                     spec.urdf());
  }

  check_tree(robot.urdf_file.string(), *urdf);
  check_urdf_numbers(robot.urdf_file.string(), *urdf);

  if (spec.device_size() == 0 || spec.device_size() > 64) {
    throw InputError(file, "device", "a robot needs 1 to 64 devices",
                     std::to_string(spec.device_size()));
  }
  std::set<std::string> names;
  for (int i = 0; i < spec.device_size(); ++i) {
    const auto& d = spec.device(i);
    const std::string field = "device[" + std::to_string(i) + "]";
    validate_device(file, field, d, *urdf);
    if (!names.insert(d.name()).second) {
      throw InputError(file, field + ".name", "duplicate device name", d.name());
    }
    DeviceInfo info;
    info.name = d.name();
    info.kind = d.kind() == schema::Device::ACTUATOR ? DeviceKind::kActuator : DeviceKind::kSensor;
    info.type = d.type();
    info.min = d.min();
    info.max = d.max();
    info.resolution = d.resolution();
    info.command_step = d.command_step();
    info.role = d.role();
    robot.devices.push_back(info);
  }
  // the measurements an episode result of this robot may carry (messages.hpp kMaxMeasurements)
  std::size_t measured = kFixedMeasurements;
  for (const DeviceInfo& d : robot.devices) {
    if (d.kind != DeviceKind::kSensor) continue;
    measured += 1;
    if (d.type == schema::Device::CONTACT) measured += 4;
    if (d.type == schema::Device::JOINT_ANGLE) measured += 3;
  }
  if (measured > kMaxMeasurements) {
    throw InputError(file, "device",
                     "more sensors than an episode result carries measurements for (" +
                         std::to_string(measured) + " of at most " + std::to_string(kMaxMeasurements) + ")",
                     std::to_string(robot.devices.size()) + " devices");
  }

  std::set<std::string> pose_names;
  for (int i = 0; i < spec.pose_size(); ++i) {
    const auto& p = spec.pose(i);
    const std::string field = "pose[" + std::to_string(i) + "]";
    if (p.name().empty() || !pose_names.insert(p.name()).second) {
      throw InputError(file, field + ".name", "must be set and unique", p.name());
    }
    for (int j = 0; j < p.joint_size(); ++j) {
      if (!urdf->getJoint(p.joint(j).joint())) {
        throw InputError(file, field + ".joint[" + std::to_string(j) + "].joint",
                         "no such joint in the URDF", p.joint(j).joint());
      }
    }
  }
  if (spec.pose_size() == 0) {
    throw InputError(file, "pose", "a robot needs at least one named pose", "0");
  }
  if (spec.has_default_pose() && !pose_names.count(spec.default_pose())) {
    throw InputError(file, "default_pose", "no such pose", spec.default_pose());
  }
  for (int i = 0; i < spec.link_contact_size(); ++i) {
    const auto& c = spec.link_contact(i);
    const std::string field = "link_contact[" + std::to_string(i) + "]";
    if (!urdf->getLink(c.link())) {
      throw InputError(file, field + ".link", "no such link in the URDF", c.link());
    }
    if (c.has_friction() && !(std::isfinite(c.friction()) && c.friction() >= 0)) {
      throw InputError(file, field + ".friction", "must be finite and >= 0",
                       exact_text(c.friction()));
    }
    if (c.has_stiffness_n_m() != c.has_damping_n_s_m()) {
      throw InputError(file, field + (c.has_stiffness_n_m() ? ".damping_n_s_m" : ".stiffness_n_m"),
                       "a compliant contact needs both stiffness_n_m and damping_n_s_m", c.link());
    }
    if (c.has_stiffness_n_m() && !(std::isfinite(c.stiffness_n_m()) && c.stiffness_n_m() > 0)) {
      throw InputError(file, field + ".stiffness_n_m", "must be finite and > 0",
                       exact_text(c.stiffness_n_m()));
    }
    if (c.has_damping_n_s_m() && !(std::isfinite(c.damping_n_s_m()) && c.damping_n_s_m() > 0)) {
      throw InputError(file, field + ".damping_n_s_m", "must be finite and > 0",
                       exact_text(c.damping_n_s_m()));
    }
  }
  {
    const double f = spec.contact_switch().normal_force_threshold_n();
    if (!(std::isfinite(f) && f >= 0 && f <= 1e6)) {
      throw InputError(file, "contact_switch.normal_force_threshold_n", "must be finite, in [0, 1e6] N",
                       exact_text(f));
    }
  }
  if (spec.has_safety()) {
    const auto& safety = spec.safety();
    if (safety.watchdog_hold_ticks() < 1 || safety.watchdog_hold_ticks() > 100000) {
      throw InputError(file, "safety.watchdog_hold_ticks", "must be in [1, 100000]",
                       std::to_string(safety.watchdog_hold_ticks()));
    }
    if (safety.watchdog_torque_off_ticks() < 1 || safety.watchdog_torque_off_ticks() > 100000) {
      throw InputError(file, "safety.watchdog_torque_off_ticks", "must be in [1, 100000]",
                       std::to_string(safety.watchdog_torque_off_ticks()));
    }
    if (safety.has_max_step_rad() && !(std::isfinite(safety.max_step_rad()) && safety.max_step_rad() > 0 &&
                                       safety.max_step_rad() <= 10)) {
      throw InputError(file, "safety.max_step_rad", "must be finite, in (0, 10] rad", exact_text(safety.max_step_rad()));
    }
  }
  for (int i = 0; i < spec.world().box_size(); ++i) {
    const auto& b = spec.world().box(i);
    if (!(b.size_m().x() > 0 && b.size_m().y() > 0 && b.size_m().z() > 0)) {
      throw InputError(file, "world.box[" + std::to_string(i) + "].size_m",
                       "every extent must be positive", b.name());
    }
  }
  return robot;
}

}  // namespace

RobotDescription load_robot(const std::filesystem::path& robots_root, const std::string& name) {
  return load_robot_folder(robots_root, name, false);
}

}  // namespace ihu
