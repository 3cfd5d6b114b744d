#include "fuzz/fuzz_targets.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "dds/translate.hpp"
#include "evolver_node/champion.hpp"
#include "evolver_node/checkpoint.hpp"
#include "evolver_node/composer.hpp"
#include "evolver_node/experiment.hpp"
#include "evolver_node/farm.hpp"
#include "society/inprocess_bus.hpp"
#include "society/robot_description.hpp"
#include "societyPubSubTypes.h"

namespace ihu::fuzz {
namespace {

// one scratch folder per process, for the loaders that read files
const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() / ("ihu_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d / "robots/fuzzed");
    return d;
  }();
  return dir;
}

void write(const std::filesystem::path& file, std::string_view bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::filesystem::path source_robots() { return std::filesystem::path(IHU_SOURCE_DIR) / "robots"; }

void robot(std::string_view in) {
  const std::string_view mark = "\n%%URDF%%\n";
  const std::size_t at = in.find(mark);
  const std::string_view spec = in.substr(0, at);
  const std::string_view urdf = at == std::string_view::npos ? std::string_view() : in.substr(at + mark.size());
  write(scratch() / "robots/fuzzed/robot.pbtxt", spec);
  write(scratch() / "robots/fuzzed/robot.urdf", urdf);
  const RobotDescription r = load_robot(scratch() / "robots", "fuzzed");
  for (std::size_t i = 0; i < r.devices.size(); ++i) {
    (void)max_target_step(r, i);
    const std::string& joint = r.spec.device(static_cast<int>(i)).joint();
    if (!joint.empty()) (void)contact_below_joint(r, joint);
  }
}

void experiment(std::string_view in) {
  write(scratch() / "experiment.pbtxt", in);
  const schema::Experiment e = evolver::load_experiment(scratch() / "experiment.pbtxt", source_robots());
  (void)e;
}

void champion(std::string_view in) {
  write(scratch() / "champion.pbtxt", in);
  const evolver::LoadedChampion c = evolver::load_champion(scratch() / "champion.pbtxt", source_robots());
  (void)c;
}

void checkpoint(std::string_view in) {
  write(scratch() / "checkpoint.pb", in);
  const schema::Checkpoint c = evolver::read_checkpoint(scratch() / "checkpoint.pb");
  (void)c;
}

template <class Wire, class PubSub>
Message decode(std::string_view in) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(in.size()));
  std::copy(in.begin(), in.end(), payload.data);
  payload.length = static_cast<uint32_t>(in.size());
  Wire sample;
  if (!type.deserialize(&payload, &sample)) throw std::invalid_argument("not a sample");
  return dds::from_dds(sample);
}

// A sample as the wire brings it: `topic` (modulo kTopicCount) in Topic order, `body` its CDR.
Message decode_sample(uint8_t topic, std::string_view body) {
  switch (static_cast<Topic>(topic % kTopicCount)) {
    case Topic::kManifest:
      return decode<ihu_dds::Manifest, ihu_dds::ManifestPubSubType>(body);
    case Topic::kFrame:
      return decode<ihu_dds::SensorFrame, ihu_dds::SensorFramePubSubType>(body);
    case Topic::kOutput:
      return decode<ihu_dds::IhuOutput, ihu_dds::IhuOutputPubSubType>(body);
    case Topic::kChromosome:
      return decode<ihu_dds::ChromosomePush, ihu_dds::ChromosomePushPubSubType>(body);
    case Topic::kReady:
      return decode<ihu_dds::IhuReady, ihu_dds::IhuReadyPubSubType>(body);
    case Topic::kEpisodeStart:
      return decode<ihu_dds::EpisodeStart, ihu_dds::EpisodeStartPubSubType>(body);
    case Topic::kEpisodeResult:
      return decode<ihu_dds::EpisodeResult, ihu_dds::EpisodeResultPubSubType>(body);
    case Topic::kEmergencyStop:
      break;
  }
  return decode<ihu_dds::EmergencyStop, ihu_dds::EmergencyStopPubSubType>(body);
}

void dds_sample(std::string_view in) {
  if (in.empty()) return;
  (void)decode_sample(static_cast<uint8_t>(in[0]), in.substr(1));
}

// The society target's robot, loaded once: the two-wheeled robot of the source tree.
const RobotDescription& society_robot() {
  static const RobotDescription robot = load_robot(source_robots(), "two_wheeled");
  return robot;
}

// Deliveries the society may make after each sample: an episode's ticks run only this far
// (about 400 ticks of the two-wheeled relay society), so a long episode is no hang.
constexpr uint64_t kDeliveriesPerSample = 4000;

// Decoded samples fed on into a running in-process society (the two-wheeled robot's bridge and
// 4 IHUs, the code of the DDS processes) by a stranger on its partition that may say every
// topic. A sample that does not decode is skipped, as the wire drops it; the nodes refuse a bad
// one by counting it (rejected, stale) and go on. Should a node throw, the input ends there as
// refused (run_target).
void society(std::string_view in) {
  InProcessBus bus;
  evolver::InProcessSociety society(bus, society_robot(), Wiring::kRelay, 0);
  EndpointSpec spec;
  spec.name = "stranger";
  spec.robot = society_robot().name;
  for (int t = 0; t < kTopicCount; ++t) spec.says.push_back(static_cast<Topic>(t));
  auto stranger = bus.open(spec, [](const Message&) {});
  stranger->start();
  const auto run = [&bus] {
    const uint64_t until = bus.deliveries() + kDeliveriesPerSample;
    bus.spin_until([&] { return bus.deliveries() >= until; }, std::chrono::milliseconds(0));
  };
  run();  // the society comes up: manifest, readiness
  for (std::size_t at = 0; at + 3 <= in.size();) {
    const auto topic = static_cast<uint8_t>(in[at]);
    const std::size_t length = static_cast<uint8_t>(in[at + 1]) |
                               static_cast<std::size_t>(static_cast<uint8_t>(in[at + 2])) << 8;
    const std::string_view body = in.substr(at + 3, length);
    at += 3 + body.size();
    Message message;
    try {
      message = decode_sample(topic, body);
    } catch (const std::exception&) {
      continue;
    }
    stranger->send(message);
    run();
  }
}

template <class Wire, class PubSub>
std::string encode(Topic topic, const Wire& sample) {
  PubSub type;
  Wire copy = sample;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&copy)());
  type.serialize(&copy, &payload);
  std::string out(1, static_cast<char>(topic));
  out.append(reinterpret_cast<const char*>(payload.data), payload.length);
  return out;
}

}  // namespace

const std::vector<std::string>& target_names() {
  static const std::vector<std::string> names = {"robot",      "experiment", "champion",
                                                 "checkpoint", "dds",        "society"};
  return names;
}

int run_target(std::string_view target, const uint8_t* data, std::size_t size) {
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  try {
    if (target == "robot") robot(in);
    else if (target == "experiment") experiment(in);
    else if (target == "champion") champion(in);
    else if (target == "checkpoint") checkpoint(in);
    else if (target == "dds") dds_sample(in);
    else if (target == "society")
      society(in);
    else throw std::logic_error("unknown fuzz target");
  } catch (const std::logic_error& e) {
    if (std::string_view(e.what()) == "unknown fuzz target")
      throw std::invalid_argument("no fuzz target '" + std::string(target) + "'");
    return 1;
  } catch (const std::exception&) {
    return 1;  // refused: what the binaries report as one line
  }
  return 0;
}

std::vector<std::string> dds_seed_inputs() {
  Manifest manifest;
  manifest.robot = "aibo_ers7";
  manifest.host = "fuzz";
  manifest.devices.push_back({"lf_j1", DeviceKind::kActuator, 2, -1.0, 1.0, 0.0, 0.05, 0});
  SensorFrame frame;
  frame.tick = 3;
  frame.sensors = {0.1, 0.2, 0.3};
  frame.outputs = {0.5, 0.25};
  IhuOutput output;
  output.device = 2;
  output.value = 0.75;
  ChromosomePush push;
  push.device = 1;
  push.hidden = 2;
  push.weights = {0.1, -0.2, 0.3, 0.4};
  IhuReady ready;
  ready.evaluation = 9;
  EpisodeStart start;
  start.task = "walk";
  start.ticks = 625;
  start.pose = "stand";
  EpisodeResult result;
  result.ticks = 156;
  result.fitness = 0.5;
  result.measurements = {{"final_height_m", 0.14}};
  result.trajectory = {0, 0, 0.1, 0};
  EmergencyStop stop;
  stop.source = "fuzz";
  stop.reason = "seed";
  return {
      encode<ihu_dds::Manifest, ihu_dds::ManifestPubSubType>(Topic::kManifest,
                                                             dds::to_dds(manifest)),
      encode<ihu_dds::SensorFrame, ihu_dds::SensorFramePubSubType>(Topic::kFrame,
                                                                   dds::to_dds(frame)),
      encode<ihu_dds::IhuOutput, ihu_dds::IhuOutputPubSubType>(Topic::kOutput, dds::to_dds(output)),
      encode<ihu_dds::ChromosomePush, ihu_dds::ChromosomePushPubSubType>(Topic::kChromosome,
                                                                         dds::to_dds(push)),
      encode<ihu_dds::IhuReady, ihu_dds::IhuReadyPubSubType>(Topic::kReady, dds::to_dds(ready)),
      encode<ihu_dds::EpisodeStart, ihu_dds::EpisodeStartPubSubType>(Topic::kEpisodeStart,
                                                                     dds::to_dds(start)),
      encode<ihu_dds::EpisodeResult, ihu_dds::EpisodeResultPubSubType>(Topic::kEpisodeResult,
                                                                       dds::to_dds(result)),
      encode<ihu_dds::EmergencyStop, ihu_dds::EmergencyStopPubSubType>(Topic::kEmergencyStop,
                                                                       dds::to_dds(stop))};
}

std::vector<std::string> society_seed_inputs() {
  // a champion's evaluation as the evolver sends it: one chromosome per IHU, then the episode
  // (shortened to 40 ticks)
  const evolver::LoadedChampion c = evolver::load_champion(
      source_robots() / "two_wheeled/champions/avoid_seed2.pbtxt", source_robots());
  EpisodeStart episode = evolver::default_episode(c.champion.experiment(), c.robot);
  episode.evaluation = 7;
  episode.ticks = 40;
  const evolver::EvaluationRequest request = evolver::champion_request(c, episode);
  const auto framed = [](const std::string& sample) {
    // [topic][length, 2 bytes little-endian][CDR]
    const std::size_t n = sample.size() - 1;
    return sample.substr(0, 1) + static_cast<char>(n & 0xff) + static_cast<char>(n >> 8) +
           sample.substr(1);
  };
  std::string evaluation;
  for (const ChromosomePush& push : evolver::chromosome_pushes(request, 0, episode.evaluation)) {
    evaluation += framed(encode<ihu_dds::ChromosomePush, ihu_dds::ChromosomePushPubSubType>(
        Topic::kChromosome, dds::to_dds(push)));
  }
  evaluation += framed(encode<ihu_dds::EpisodeStart, ihu_dds::EpisodeStartPubSubType>(
      Topic::kEpisodeStart, dds::to_dds(request.episode)));
  // the same, with a stranger's frame, output, stop and result in the middle of the episode
  std::string mixed = evaluation;
  const std::vector<std::string> others = dds_seed_inputs();
  for (Topic topic :
       {Topic::kFrame, Topic::kOutput, Topic::kEmergencyStop, Topic::kEpisodeResult}) {
    mixed += framed(others[static_cast<std::size_t>(topic)]);
  }
  return {evaluation, mixed};
}

}  // namespace ihu::fuzz
