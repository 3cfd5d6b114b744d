#include "evolver_node/recording.hpp"

#include <charconv>
#include <initializer_list>
#include <cmath>

#include "physics_node/robot_model.hpp"
#include "physics_node/world.hpp"
#include "society/exact_text.hpp"

namespace ihu::evolver {
namespace {

// --- JSON text ---------------------------------------------------------------------------

// shortest text that reads back to the same double; JSON has no NaN: null
void number(std::string& j, double v) {
  if (!std::isfinite(v)) {
    j += "null";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  j.append(buf, r.ptr);
}

void quoted(std::string& j, std::string_view s) {
  j += '"';
  for (const char c : s) {
    if (c == '"' || c == '\\') j += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;  // names never hold controls
    j += c;
  }
  j += '"';
}

void stamp(std::string& j, uint64_t ns) {
  j += "{\"sec\":" + std::to_string(ns / 1000000000u) + ",\"nsec\":" + std::to_string(ns % 1000000000u) + "}";
}

// {"k0":v0,"k1":v1,...}: the numbers of a vector, quaternion or colour
void numbers_object(std::string& j, std::initializer_list<std::pair<const char*, double>> fields) {
  char sep = '{';
  for (const auto& [key, value] : fields) {
    j += sep;
    j += '"';
    j += key;
    j += "\":";
    number(j, value);
    sep = ',';
  }
  j += '}';
}

void vec3(std::string& j, double x, double y, double z) { numbers_object(j, {{"x", x}, {"y", y}, {"z", z}}); }

void quat(std::string& j, double x, double y, double z, double w) {
  numbers_object(j, {{"x", x}, {"y", y}, {"z", z}, {"w", w}});
}

void pose(std::string& j, const btTransform& t) {
  const btQuaternion q = t.getRotation();
  j += "{\"position\":";
  vec3(j, t.getOrigin().x(), t.getOrigin().y(), t.getOrigin().z());
  j += ",\"orientation\":";
  quat(j, q.x(), q.y(), q.z(), q.w());
  j += '}';
}

void color(std::string& j, double r, double g, double b, double a) {
  numbers_object(j, {{"r", r}, {"g", g}, {"b", b}, {"a", a}});
}

template <class T, class F>
void array(std::string& j, const std::vector<T>& items, F&& each) {
  j += '[';
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) j += ',';
    each(j, items[i]);
  }
  j += ']';
}

// --- schemas (JSON Schema, after Foxglove's published message definitions) ----------------

constexpr const char* kTime =
    R"({"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}}})";
std::string vec3_schema(const char* what) {
  return std::string(R"({"type":"object","description":")") + what +
         R"(","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}})";
}
constexpr const char* kQuaternion =
    R"({"type":"object","description":"unit quaternion","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}})";
std::string pose_schema() {
  return std::string(R"({"type":"object","properties":{"position":)") + vec3_schema("m") +
         R"(,"orientation":)" + kQuaternion + "}}";
}
constexpr const char* kColor =
    R"({"type":"object","properties":{"r":{"type":"number"},"g":{"type":"number"},"b":{"type":"number"},"a":{"type":"number"}}})";

std::string frame_transforms_schema() {
  return std::string(R"({"title":"foxglove.FrameTransforms","type":"object","properties":{"transforms":{"type":"array","items":{"type":"object","properties":{"timestamp":)") +
         kTime + R"(,"parent_frame_id":{"type":"string"},"child_frame_id":{"type":"string"},"translation":)" +
         vec3_schema("m") + R"(,"rotation":)" + kQuaternion + "}}}}}";
}

std::string scene_update_schema() {
  const std::string primitive = std::string(R"({"type":"object","properties":{"pose":)") + pose_schema() +
                                R"(,"size":)" + vec3_schema("m") + R"(,"color":)" + kColor + "}}";
  const std::string cylinder = std::string(R"({"type":"object","properties":{"pose":)") + pose_schema() +
                               R"(,"size":)" + vec3_schema("bounding box, m; the axis along z") +
                               R"(,"bottom_scale":{"type":"number"},"top_scale":{"type":"number"},"color":)" +
                               kColor + "}}";
  const std::string empty = R"({"type":"array","items":{"type":"object"}})";
  return std::string(R"({"title":"foxglove.SceneUpdate","type":"object","properties":{"deletions":)") + empty +
         R"(,"entities":{"type":"array","items":{"type":"object","properties":{"timestamp":)" + kTime +
         R"(,"frame_id":{"type":"string"},"id":{"type":"string"},"lifetime":)" + kTime +
         R"(,"frame_locked":{"type":"boolean"},"metadata":{"type":"array","items":{"type":"object","properties":{"key":{"type":"string"},"value":{"type":"string"}}}},"arrows":)" +
         empty + R"(,"cubes":{"type":"array","items":)" + primitive + R"(},"spheres":{"type":"array","items":)" +
         primitive + R"(},"cylinders":{"type":"array","items":)" + cylinder + R"(},"lines":)" + empty +
         R"(,"triangles":)" + empty + R"(,"texts":)" + empty + R"(,"models":)" + empty + "}}}}}";
}

std::string pose_in_frame_schema() {
  return std::string(R"({"title":"foxglove.PoseInFrame","type":"object","properties":{"timestamp":)") + kTime +
         R"(,"frame_id":{"type":"string"},"pose":)" + pose_schema() + "}}";
}

std::string own_schema(const char* title, const char* description, const std::string& fields) {
  return std::string(R"({"title":")") + title + R"(","description":")" + description +
         R"(","type":"object","properties":{"timestamp":)" + kTime + "," + fields + "}}";
}
constexpr const char* kNames = R"("name":{"type":"array","items":{"type":"string"}})";
std::string numbers(const char* field, const char* unit) {
  return std::string("\"") + field + R"(":{"type":"array","description":")" + unit +
         R"(","items":{"type":["number","null"]}})";
}


}  // namespace

EpisodeRecorder::EpisodeRecorder(const std::filesystem::path& file, const RobotDescription& robot,
                                 const EpisodeStart& episode,
                                 const std::map<std::string, std::string>& about)
    : robot_(robot),
      model_(physics::build_robot_model(robot)),
      period_s_(episode.control_period_s),
      writer_(file, "ihu_society evolver_node") {
  const auto channel = [&](const char* topic, const std::string& schema_name,
                           const std::string& schema) {
    return writer_.add_channel(writer_.add_schema(schema_name, "jsonschema", schema), topic, "json");
  };
  tf_ = channel("/tf", "foxglove.FrameTransforms", frame_transforms_schema());
  scene_ = channel("/scene", "foxglove.SceneUpdate", scene_update_schema());
  trunk_ = channel("/trunk_pose", "foxglove.PoseInFrame", pose_in_frame_schema());
  base_ = channel("/base", "ihu.BaseState",
                  own_schema("ihu.BaseState", "the base link in the world: m and rad (roll, pitch, yaw: ZYX Euler)",
                             R"("x_m":{"type":"number"},"y_m":{"type":"number"},"z_m":{"type":"number"},"roll_rad":{"type":"number"},"pitch_rad":{"type":"number"},"yaw_rad":{"type":"number"})"));
  joints_ = channel("/joints", "ihu.JointStates",
                    own_schema("ihu.JointStates", "per actuated joint: the angle its sensor reads (null: none) and its servo's target",
                               std::string(kNames) + "," + numbers("position", "rad or m") + "," +
                                   numbers("target", "rad or m")));
  contacts_ = channel("/contacts", "ihu.Contacts",
                      own_schema("ihu.Contacts", "per contact switch: closed (the link touches something)",
                                 std::string(kNames) + R"(,"down":{"type":"array","items":{"type":"boolean"}})"));
  accelerometer_ = channel("/accelerometer", "ihu.Accelerometer",
                           own_schema("ihu.Accelerometer", "proper acceleration along each sensor's axis",
                                      std::string(kNames) + "," + numbers("value", "m/s^2")));
  outputs_ = channel("/ihu_outputs", "ihu.IhuOutputs",
                     own_schema("ihu.IhuOutputs", "every IHU's output of the tick, in device order",
                                std::string(kNames) + "," + numbers("output", "0..1")));
  devices_ = channel("/devices", "ihu.DeviceReadings",
                     own_schema("ihu.DeviceReadings", "every device's raw reading after the tick (an actuator: its target)",
                                std::string(kNames) + "," + numbers("value", "device units")));

  // which device is which
  for (std::size_t i = 0; i < robot.devices.size(); ++i) {
    const schema::Device& d = robot.spec.device(static_cast<int>(i));
    if (d.type() == schema::Device::CONTACT) contact_devices_.push_back(static_cast<int>(i));
    if (d.type() == schema::Device::ACCELEROMETER) accelerometer_devices_.push_back(static_cast<int>(i));
    if (d.type() == schema::Device::JOINT_POSITION) {
      JointDevices j{d.joint(), static_cast<int>(i), -1};
      for (std::size_t k = 0; k < robot.devices.size(); ++k) {
        const schema::Device& s = robot.spec.device(static_cast<int>(k));
        if (s.type() == schema::Device::JOINT_ANGLE && s.joint() == d.joint()) j.sensor = static_cast<int>(k);
      }
      joints_of_.push_back(j);
    }
  }

  std::map<std::string, std::string> meta = about;
  meta["robot"] = robot.name;
  meta["task"] = episode.task;
  meta["seed"] = std::to_string(episode.seed);
  meta["ticks"] = std::to_string(episode.ticks);
  meta["control_period_s"] = exact_text(episode.control_period_s);
  meta["substeps"] = std::to_string(episode.substeps);
  meta["pose"] = episode.pose;
  meta["links"] = std::to_string(model_->links().size());
  meta["devices"] = std::to_string(robot.devices.size());
  writer_.add_metadata("episode", meta);
  write_scene(0);
}

EpisodeRecorder::~EpisodeRecorder() = default;

void EpisodeRecorder::write_scene(uint64_t time_ns) {
  std::string j = R"({"deletions":[],"entities":[)";
  const auto entity = [&](const std::string& frame, const std::string& id, const std::string& cubes,
                          const std::string& spheres, const std::string& cylinders, bool first) {
    if (!first) j += ',';
    j += R"({"timestamp":)";
    stamp(j, time_ns);
    j += R"(,"frame_id":)";
    quoted(j, frame);
    j += R"(,"id":)";
    quoted(j, id);
    j += R"(,"lifetime":{"sec":0,"nsec":0},"frame_locked":true,"metadata":[],"arrows":[],"cubes":[)" + cubes +
         R"(],"spheres":[)" + spheres + R"(],"cylinders":[)" + cylinders +
         R"(],"lines":[],"triangles":[],"texts":[],"models":[]})";
  };
  // the world: a floor tile around the start and every box
  {
    std::string cubes;
    const auto cube = [&](const btTransform& at, double sx, double sy, double sz, double r, double g,
                          double b) {
      if (!cubes.empty()) cubes += ',';
      cubes += R"({"pose":)";
      pose(cubes, at);
      cubes += R"(,"size":)";
      vec3(cubes, sx, sy, sz);
      cubes += R"(,"color":)";
      color(cubes, r, g, b, 1);
      cubes += '}';
    };
    cube(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -0.005)), 4, 4, 0.01, 0.55, 0.57, 0.6);
    for (const auto& b : robot_.spec.world().box()) {
      cube(btTransform(btQuaternion(btVector3(0, 0, 1), b.yaw_rad()),
                       btVector3(b.centre_m().x(), b.centre_m().y(), b.centre_m().z())),
           b.size_m().x(), b.size_m().y(), b.size_m().z(), 0.75, 0.45, 0.25);
    }
    entity("world", "world", cubes, "", "", true);
  }
  // every link's collision shapes, in its URDF frame
  const auto& links = model_->links();
  for (std::size_t i = 0; i < links.size(); ++i) {
    std::string cubes, spheres, cylinders;
    for (const physics::ShapeModel& s : links[i].shapes) {
      const btTransform at = links[i].com_in_link * s.in_com;
      const btVector3 h = s.half_extents_m;
      std::string& out = s.kind == physics::ShapeKind::kBox      ? cubes
                         : s.kind == physics::ShapeKind::kSphere ? spheres
                                                                 : cylinders;
      if (!out.empty()) out += ',';
      out += R"({"pose":)";
      pose(out, at);
      out += R"(,"size":)";
      vec3(out, 2 * h.x(), 2 * h.y(), 2 * h.z());
      if (s.kind == physics::ShapeKind::kCylinder) out += R"(,"bottom_scale":1,"top_scale":1)";
      out += R"(,"color":)";
      if (i == 0) color(out, 0.93, 0.93, 0.9, 1);
      else color(out, 0.25, 0.42, 0.7, 1);
      out += '}';
    }
    if (cubes.empty() && spheres.empty() && cylinders.empty()) continue;
    entity(links[i].name, "link/" + links[i].name, cubes, spheres, cylinders, false);
  }
  j += "]}";
  writer_.write(scene_, time_ns, j);
}

void EpisodeRecorder::on_tick(const TickRecord& r, const std::vector<double>& outputs,
                              const std::vector<LinkPose>& link_poses) {
  const uint64_t t_ns = static_cast<uint64_t>(std::llround((r.tick + 1) * period_s_ * 1e9));
  ++ticks_;
  const auto& links = model_->links();
  std::string j;

  j = R"({"transforms":[)";
  for (std::size_t i = 0; i < links.size() && i < link_poses.size(); ++i) {
    const LinkPose& p = link_poses[i];
    if (i) j += ',';
    j += R"({"timestamp":)";
    stamp(j, t_ns);
    j += R"(,"parent_frame_id":"world","child_frame_id":)";
    quoted(j, links[i].name);
    j += R"(,"translation":)";
    vec3(j, p.x_m, p.y_m, p.z_m);
    j += R"(,"rotation":)";
    quat(j, p.qx, p.qy, p.qz, p.qw);
    j += '}';
  }
  j += "]}";
  writer_.write(tf_, t_ns, j);

  if (!link_poses.empty()) {
    const LinkPose& b = link_poses[0];
    j = R"({"timestamp":)";
    stamp(j, t_ns);
    j += R"(,"frame_id":"world","pose":{"position":)";
    vec3(j, b.x_m, b.y_m, b.z_m);
    j += R"(,"orientation":)";
    quat(j, b.qx, b.qy, b.qz, b.qw);
    j += "}}";
    writer_.write(trunk_, t_ns, j);
  }

  j = R"({"timestamp":)";
  stamp(j, t_ns);
  const std::pair<const char*, double> base[] = {{"x_m", r.x_m},           {"y_m", r.y_m},
                                                 {"z_m", r.z_m},           {"roll_rad", r.roll_rad},
                                                 {"pitch_rad", r.pitch_rad}, {"yaw_rad", r.yaw_rad}};
  for (const auto& [k, v] : base) {
    j += ",\"";
    j += k;
    j += "\":";
    number(j, v);
  }
  j += '}';
  writer_.write(base_, t_ns, j);

  const auto reading = [&](int device) {
    return device >= 0 && static_cast<std::size_t>(device) < r.devices.size()
               ? r.devices[static_cast<std::size_t>(device)]
               : NAN;
  };
  const auto named = [&](uint16_t channel, const std::vector<int>& devices, const char* field,
                         auto&& value) {
    std::string m = R"({"timestamp":)";
    stamp(m, t_ns);
    m += R"(,"name":)";
    array(m, devices, [&](std::string& s, int d) { quoted(s, robot_.devices[static_cast<std::size_t>(d)].name); });
    m += ",\"";
    m += field;
    m += "\":";
    array(m, devices, value);
    m += '}';
    writer_.write(channel, t_ns, m);
  };

  j = R"({"timestamp":)";
  stamp(j, t_ns);
  j += R"(,"name":)";
  array(j, joints_of_, [](std::string& s, const JointDevices& d) { quoted(s, d.joint); });
  j += R"(,"position":)";
  array(j, joints_of_, [&](std::string& s, const JointDevices& d) { number(s, reading(d.sensor)); });
  j += R"(,"target":)";
  array(j, joints_of_, [&](std::string& s, const JointDevices& d) { number(s, reading(d.actuator)); });
  j += '}';
  writer_.write(joints_, t_ns, j);

  named(contacts_, contact_devices_, "down",
        [&](std::string& s, int d) { s += reading(d) > 0.5 ? "true" : "false"; });
  named(accelerometer_, accelerometer_devices_, "value",
        [&](std::string& s, int d) { number(s, reading(d)); });
  std::vector<int> all(robot_.devices.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  named(outputs_, all, "output", [&](std::string& s, int d) {
    number(s, static_cast<std::size_t>(d) < outputs.size() ? outputs[static_cast<std::size_t>(d)] : NAN);
  });
  named(devices_, all, "value", [&](std::string& s, int d) { number(s, reading(d)); });
}

void EpisodeRecorder::finish(const EpisodeResult& result) {
  std::map<std::string, std::string> meta;
  meta["ok"] = result.ok ? "true" : "false";
  if (!result.error.empty()) meta["error"] = result.error;
  meta["fitness"] = exact_text(result.fitness);
  meta["ticks"] = std::to_string(result.ticks);
  meta["ticks_recorded"] = std::to_string(ticks_);
  char digest[17];
  std::snprintf(digest, sizeof digest, "%016llx", static_cast<unsigned long long>(result.trajectory_digest));
  meta["trajectory_digest"] = digest;
  for (const Measurement& m : result.measurements) meta["measurement." + m.name] = exact_text(m.value);
  writer_.add_metadata("result", meta);
  writer_.close();
}

}  // namespace ihu::evolver
