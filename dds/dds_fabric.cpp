#include "dds/dds_fabric.hpp"

#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/TransportDescriptorInterface.h>
#include <fastdds/rtps/transport/TransportInterface.h>

#include "dds/serial_executor.hpp"
#include "dds/translate.hpp"
#include "society/input_error.hpp"
#include "societyPubSubTypes.h"

namespace ihu::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

// Wire type and profile stem of each topic, in Topic order.
template <Topic T> struct Wire;
template <> struct Wire<Topic::kManifest> { using Type = ihu_dds::Manifest; using Support = ihu_dds::ManifestPubSubType; static constexpr const char* kProfile = "manifest"; };
template <> struct Wire<Topic::kFrame> { using Type = ihu_dds::SensorFrame; using Support = ihu_dds::SensorFramePubSubType; static constexpr const char* kProfile = "frame"; };
template <> struct Wire<Topic::kOutput> { using Type = ihu_dds::IhuOutput; using Support = ihu_dds::IhuOutputPubSubType; static constexpr const char* kProfile = "output"; };
template <> struct Wire<Topic::kChromosome> { using Type = ihu_dds::ChromosomePush; using Support = ihu_dds::ChromosomePushPubSubType; static constexpr const char* kProfile = "chromosome"; };
template <> struct Wire<Topic::kReady> { using Type = ihu_dds::IhuReady; using Support = ihu_dds::IhuReadyPubSubType; static constexpr const char* kProfile = "ready"; };
template <> struct Wire<Topic::kEpisodeStart> { using Type = ihu_dds::EpisodeStart; using Support = ihu_dds::EpisodeStartPubSubType; static constexpr const char* kProfile = "episode_start"; };
template <> struct Wire<Topic::kEpisodeResult> { using Type = ihu_dds::EpisodeResult; using Support = ihu_dds::EpisodeResultPubSubType; static constexpr const char* kProfile = "episode_result"; };
template <> struct Wire<Topic::kEmergencyStop> { using Type = ihu_dds::EmergencyStop; using Support = ihu_dds::EmergencyStopPubSubType; static constexpr const char* kProfile = "emergency_stop"; };

template <typename F>
void for_each_topic(F&& f) {
  f(std::integral_constant<Topic, Topic::kManifest>{});
  f(std::integral_constant<Topic, Topic::kFrame>{});
  f(std::integral_constant<Topic, Topic::kOutput>{});
  f(std::integral_constant<Topic, Topic::kChromosome>{});
  f(std::integral_constant<Topic, Topic::kReady>{});
  f(std::integral_constant<Topic, Topic::kEpisodeStart>{});
  f(std::integral_constant<Topic, Topic::kEpisodeResult>{});
  f(std::integral_constant<Topic, Topic::kEmergencyStop>{});
}

// Calls f(integral_constant<Topic, t>) for the runtime topic t.
template <typename F>
void with_topic(Topic t, F&& f) {
  for_each_topic([&](auto c) {
    if (decltype(c)::value == t) f(c);
  });
}

// "ihu_<pool>_announce" for the manifest, "ihu_<pool>_stop" for emergency stops (every
// bridge of the pool hears them), "ihu_<pool>_<robot>_s<K>" for the rest; an IHU writes its
// output and readiness in a partition of its own, "ihu_<pool>_<robot>_s<K>_<device>", so that
// DDS-Security's permissions can let it write those and no other IHU's (docs/security.md)
std::string partition_of(const std::string& pool, Topic t, const EndpointSpec& spec) {
  if (t == Topic::kManifest) return "ihu_" + pool + "_announce";
  if (t == Topic::kEmergencyStop) return "ihu_" + pool + "_stop";
  const std::string society = "ihu_" + pool + "_" + spec.robot + "_s" + std::to_string(spec.society);
  const bool own = (t == Topic::kOutput || t == Topic::kReady) && !spec.device.empty();
  return own ? society + "_" + spec.device : society;
}

// A reader's partitions: the writers' partition, and for an IHU's topics every device's
bool per_device(Topic t) { return t == Topic::kOutput || t == Topic::kReady; }

}  // namespace

std::filesystem::path default_profiles_file() {
  if (const char* env = std::getenv("IHU_DDS_PROFILES")) return env;
  return std::filesystem::path(IHU_SOURCE_DIR) / "dds" / "ihu_profiles.xml";
}

std::filesystem::path default_secure_dir() {
  const char* env = std::getenv("IHU_SECURE");
  return env != nullptr ? env : "";
}

namespace {

// The DDS-Security plugins on a participant (docs/security.md): PKI-DH authentication,
// permissions and governance signed by the society's CA, AES-GCM-GMAC. Every file is checked
// before Fast DDS sees it, so a missing one is one line naming it.
void add_security(fdds::DomainParticipantQos& qos, const std::filesystem::path& dir, const std::string& identity) {
  const std::string flag = std::getenv("IHU_SECURE") != nullptr ? "IHU_SECURE" : "--secure";
  if (!std::filesystem::is_directory(dir))
    throw InputError("command line", flag, "is no directory (make one with launch_scripts/secure_society.sh)", dir.string());
  const auto need = [&](const std::filesystem::path& f) {
    if (!std::filesystem::is_regular_file(f))
      throw InputError(f.string(), "file", "missing from the security directory (launch_scripts/secure_society.sh makes it)",
                       identity);
    return "file://" + std::filesystem::absolute(f).string();
  };
  auto& p = qos.properties().properties();
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", need(dir / "ca.pem"));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", need(dir / identity / "cert.pem"));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", need(dir / identity / "key.pem"));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", need(dir / "ca.pem"));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", need(dir / "governance.p7s"));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", need(dir / identity / "permissions.p7s"));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  // A handshake request to a participant that has not yet discovered the sender is dropped,
  // and Fast DDS 2.9.1 gives up after its few resends: announce for longer at start-up, so
  // that both sides discover each other while the resends last (docs/security.md)
  auto& announce = qos.wire_protocol().builtin.discovery_config.initial_announcements;
  announce.count = 20;
  announce.period = eprosima::fastrtps::Duration_t(0, 150000000);
}

// Discovery (dds_fabric.hpp): the leaves' announcements go to the common discovery port only and
// they listen on their own; every other participant announces itself on both, and listens on
// the common one unless it is kByAnswers. The locators are the ones each of the profile's
// transports makes by default, on the two ports. A profile that sets its own discovery
// locators, or a discovery server (ROS_DISCOVERY_SERVER), keeps its own scheme.
void scope_discovery(fdds::DomainParticipantQos& qos, Discovery discovery, int domain) {
  auto& builtin = qos.wire_protocol().builtin;
  if (std::getenv("ROS_DISCOVERY_SERVER") != nullptr || !builtin.initialPeersList.empty() ||
      !builtin.metatrafficMulticastLocatorList.empty() ||
      !builtin.metatrafficUnicastLocatorList.empty()) {
    return;
  }
  const uint32_t common_port =
      qos.wire_protocol().port.getMulticastPort(static_cast<uint32_t>(domain));
  eprosima::fastrtps::rtps::LocatorList_t common, leaves, unicast;
  for (const auto& descriptor : qos.transport().user_transports) {
    const std::unique_ptr<eprosima::fastdds::rtps::TransportInterface> transport(
        descriptor->create_transport());
    transport->getDefaultMetatrafficMulticastLocators(common, common_port);
    transport->getDefaultMetatrafficMulticastLocators(leaves, common_port + kLeafPortOffset);
    transport->getDefaultMetatrafficUnicastLocators(unicast, 0);  // 0: the participant's own port
  }
  if (common.empty()) return;  // the builtin transports: left as Fast DDS makes them
  if (discovery == Discovery::kLeaf) {
    builtin.metatrafficMulticastLocatorList = leaves;
    builtin.metatrafficUnicastLocatorList = unicast;
    builtin.initialPeersList = common;
    return;
  }
  builtin.initialPeersList = common;
  for (const auto& locator : leaves) builtin.initialPeersList.push_back(locator);
  // no multicast port: only the unicast one, on which the answers come
  if (discovery == Discovery::kByAnswers) builtin.metatrafficUnicastLocatorList = unicast;
}

// What the security plugins refuse is said in the process's log: Fast DDS logs a refused grant
// (a SECURITY error) but a failed authentication not at all.
class SecurityLog : public fdds::DomainParticipantListener {
 public:
  explicit SecurityLog(std::string identity) : identity_(std::move(identity)) {}
  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::UNAUTHORIZED_PARTICIPANT) return;
    std::ostringstream guid;
    guid << info.guid.guidPrefix;
    std::cerr << "dds: security: " << identity_ << " refused participant " << guid.str()
              << ": its authentication failed (no certificate of this society's CA)" << std::endl;
  }

 private:
  std::string identity_;
};

}  // namespace

std::string default_pool() {
  const char* env = std::getenv("IHU_POOL");
  return env != nullptr ? env : "default";
}

int default_domain() {
  const char* env = std::getenv("IHU_DOMAIN");
  if (!env) return 0;
  const std::string text = env;
  if (text.empty() || text.size() > 3 || text.find_first_not_of("0123456789") != std::string::npos) return kInvalidDomain;
  const int domain = std::stoi(text);
  return domain <= kMaxDomain ? domain : kInvalidDomain;
}

struct DdsFabric::Impl {
  std::unique_ptr<fdds::DomainParticipantListener> security_log;  // outlives the participant
  fdds::DomainParticipant* participant = nullptr;
  std::string participant_profile;  // "<it>_<topic>_writer" overrides "ihu_<topic>_writer"
  std::string pool;
  std::filesystem::path profiles_file;  // for the messages of a missing profile
  std::array<fdds::Topic*, kTopicCount> topics{};
  SerialExecutor executor;
  std::atomic<uint64_t> next_id{1};
  std::mutex entities;  // creation / deletion of DDS entities

  fdds::Topic* topic(Topic t) {
    std::lock_guard<std::mutex> lock(entities);
    auto& slot = topics[static_cast<std::size_t>(t)];
    if (slot == nullptr) {
      with_topic(t, [&](auto c) {
        using W = Wire<decltype(c)::value>;
        fdds::TypeSupport type(new typename W::Support());
        type.register_type(participant);
        slot = participant->create_topic(topic_name(t), type.get_type_name(),
                                         fdds::TOPIC_QOS_DEFAULT);
      });
      if (slot == nullptr) throw std::runtime_error(std::string("cannot create topic ") + topic_name(t));
    }
    return slot;
  }
};

namespace {

// An endpoint's receiver, and what arrived before start(); touched only in executor tasks.
struct Inbox {
  Receiver receiver;
  bool started = false;
  std::vector<std::shared_ptr<Message>> held;

  void deliver(const std::shared_ptr<Message>& m) {
    if (started) {
      receiver(*m);
    } else {
      held.push_back(m);
    }
  }
};

class Listener : public fdds::DataReaderListener {
 public:
  Listener(Topic topic, SerialExecutor& executor, uint64_t id, std::shared_ptr<Inbox> inbox)
      : topic_(topic), executor_(executor), id_(id), inbox_(std::move(inbox)) {}

  void on_data_available(fdds::DataReader* reader) override {
    with_topic(topic_, [&](auto c) {
      using W = Wire<decltype(c)::value>;
      typename W::Type sample;
      fdds::SampleInfo info;
      while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        auto message = std::make_shared<Message>(from_dds(sample));
        executor_.run(id_, [inbox = inbox_, message] { inbox->deliver(message); });
      }
    });
  }

 private:
  Topic topic_;
  SerialExecutor& executor_;
  uint64_t id_;
  std::shared_ptr<Inbox> inbox_;
};

class DdsEndpoint : public Endpoint {
 public:
  DdsEndpoint(DdsFabric::Impl& fabric, const EndpointSpec& spec, Receiver receiver)
      : fabric_(fabric), spec_(spec), id_(fabric.next_id++),
        inbox_(std::make_shared<Inbox>()) {
    inbox_->receiver = std::move(receiver);
    try {
      create(spec);
    } catch (...) {
      // no destructor runs for a half-built endpoint: what was made goes now, and no reader
      // keeps a listener that is about to be freed
      release();
      throw;
    }
  }

  ~DdsEndpoint() override { release(); }

 private:
  void create(const EndpointSpec& spec) {
    for (Topic t : spec.says) {
      fdds::Publisher* pub = publisher(partition_of(fabric_.pool, t, spec));
      fdds::DataWriterQos qos;
      const std::string profile = std::string("ihu_") + profile_stem(t) + "_writer";
      if (pub->get_datawriter_qos_from_profile(override_of(profile), qos) != ReturnCode_t::RETCODE_OK &&
          pub->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
        throw InputError(fabric_.profiles_file.string(), "profile", "missing from the file",
                         profile);
      }
      writers_[static_cast<std::size_t>(t)] = pub->create_datawriter(fabric_.topic(t), qos);
      if (!writers_[static_cast<std::size_t>(t)]) throw std::runtime_error("cannot create writer " + profile);
      writer_qos_[static_cast<std::size_t>(t)] = qos;
    }
    for (Topic t : spec.hears) {
      EndpointSpec society = spec;
      society.device.clear();
      fdds::Subscriber* sub = subscriber(partition_of(fabric_.pool, t, society), per_device(t));
      fdds::DataReaderQos qos;
      const std::string profile = std::string("ihu_") + profile_stem(t) + "_reader";
      if (sub->get_datareader_qos_from_profile(override_of(profile), qos) != ReturnCode_t::RETCODE_OK &&
          sub->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
        throw InputError(fabric_.profiles_file.string(), "profile", "missing from the file",
                         profile);
      }
      auto& l = listeners_[static_cast<std::size_t>(t)];
      l = std::make_unique<Listener>(t, fabric_.executor, id_, inbox_);
      readers_[static_cast<std::size_t>(t)] =
          sub->create_datareader(fabric_.topic(t), qos, l.get(), fdds::StatusMask::data_available());
      if (!readers_[static_cast<std::size_t>(t)]) throw std::runtime_error("cannot create reader " + profile);
    }
  }

  void release() {
    fabric_.executor.close(id_);
    std::lock_guard<std::mutex> lock(fabric_.entities);
    for (auto& [partition, sub] : subscribers_) {
      for (auto*& r : readers_) {
        if (r && r->get_subscriber() == sub) {
          r->set_listener(nullptr);
          sub->delete_datareader(r);
          r = nullptr;
        }
      }
      fabric_.participant->delete_subscriber(sub);
    }
    for (auto& [partition, pub] : publishers_) {
      for (auto*& w : writers_) {
        if (w && w->get_publisher() == pub) {
          pub->delete_datawriter(w);
          w = nullptr;
        }
      }
      fabric_.participant->delete_publisher(pub);
    }
    subscribers_.clear();
    publishers_.clear();
  }

 public:
  void send(const Message& message) override {
    const Topic t = topic_of(message);
    fdds::DataWriter* w = writers_[static_cast<std::size_t>(t)];
    if (w == nullptr) return;  // not a topic this endpoint says
    try {
      std::visit(
          [w](const auto& m) {
            auto wire = to_dds(m);
            w->write(&wire);
          },
          message);
    } catch (const std::exception& error) {
      // Fast DDS throws when a reader died (SIGKILL) holding a lock of the shared memory this
      // writer notifies it through ("Interprocess mutex timeout ... owner died"); every later
      // write would fail the same way. The sample is lost, as on a lossy network (the
      // protocol repeats what it needs), and the writer is replaced by a fresh one, with fresh
      // segments, that the living readers match within milliseconds. The poisoned writer is
      // retired, not deleted: deleting it would wait on the dead reader's lock.
      std::cerr << "dds: writing " << topic_name(t) << " failed (" << error.what()
                << "); the sample is lost and the writer replaced" << std::endl;
      fdds::Publisher* pub = publisher(partition_of(fabric_.pool, t, spec_));
      fdds::DataWriter* fresh = pub->create_datawriter(fabric_.topic(t), writer_qos_[static_cast<std::size_t>(t)]);
      if (fresh != nullptr) {
        retired_.push_back(w);
        writers_[static_cast<std::size_t>(t)] = fresh;
      }
    }
  }

  void start() override {
    fabric_.executor.run(id_, [inbox = inbox_] {
      inbox->started = true;
      for (const auto& m : inbox->held) inbox->receiver(*m);
      inbox->held.clear();
    });
  }

  void post(std::function<void()> task) override { fabric_.executor.run(id_, std::move(task)); }

  int matched_readers(Topic topic) const override {
    fdds::DataWriter* w = writers_[static_cast<std::size_t>(topic)];
    if (w == nullptr) return 0;
    fdds::PublicationMatchedStatus status;
    w->get_publication_matched_status(status);
    return status.current_count;
  }

 private:
  // "ihu_frame_writer" -> "<participant profile>_frame_writer"
  std::string override_of(const std::string& profile) const {
    return fabric_.participant_profile + profile.substr(3);
  }

  static const char* profile_stem(Topic t) {
    const char* stem = "";
    with_topic(t, [&](auto c) { stem = Wire<decltype(c)::value>::kProfile; });
    return stem;
  }

  fdds::Publisher* publisher(const std::string& partition) {
    auto& pub = publishers_[partition];
    if (pub == nullptr) {
      fdds::PublisherQos qos = fabric_.participant->get_default_publisher_qos();
      qos.partition().push_back(partition.c_str());
      pub = fabric_.participant->create_publisher(qos);
    }
    return pub;
  }

  fdds::Subscriber* subscriber(const std::string& partition, bool every_device) {
    auto& sub = subscribers_[partition + (every_device ? "_*" : "")];
    if (sub == nullptr) {
      fdds::SubscriberQos qos = fabric_.participant->get_default_subscriber_qos();
      qos.partition().push_back(partition.c_str());
      if (every_device) qos.partition().push_back((partition + "_*").c_str());
      sub = fabric_.participant->create_subscriber(qos);
    }
    return sub;
  }

  DdsFabric::Impl& fabric_;
  EndpointSpec spec_;
  uint64_t id_;
  std::shared_ptr<Inbox> inbox_;
  std::map<std::string, fdds::Publisher*> publishers_;
  std::map<std::string, fdds::Subscriber*> subscribers_;
  std::array<fdds::DataWriter*, kTopicCount> writers_{};
  std::array<fdds::DataWriterQos, kTopicCount> writer_qos_{};
  std::vector<fdds::DataWriter*> retired_;  // poisoned by a dead reader; never deleted
  std::array<fdds::DataReader*, kTopicCount> readers_{};
  std::array<std::unique_ptr<Listener>, kTopicCount> listeners_{};
};

}  // namespace

DdsFabric::DdsFabric(const DdsOptions& options) : impl_(std::make_unique<Impl>()) {
  if (options.domain < 0 || options.domain > kMaxDomain) {
    const char* env = std::getenv("IHU_DOMAIN");
    throw InputError(options.domain == kInvalidDomain && env ? "environment" : "command line",
                     options.domain == kInvalidDomain && env ? "IHU_DOMAIN" : "--domain",
                     "must be a DDS domain id in [0, " + std::to_string(kMaxDomain) + "]",
                     options.domain == kInvalidDomain && env ? env : std::to_string(options.domain));
  }
  impl_->pool = parse_pool(options.pool, "pool");
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  const auto file = options.profiles.empty() ? default_profiles_file() : options.profiles;
  impl_->profiles_file = file;
  if (factory->load_XML_profiles_file(file.string()) != ReturnCode_t::RETCODE_OK) {
    throw InputError(file.string() + ": Fast DDS cannot load this XML profile file");
  }
  std::string profile = options.participant_profile;
  if (profile.empty()) {
    const char* env = std::getenv("IHU_DDS_PARTICIPANT");
    profile = env ? env : "ihu_participant";
  }
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error(file.string() + ": participant profile '" + profile + "' missing");
  }
  qos.name(options.name);
  scope_discovery(qos, options.discovery, options.domain);
  if (!options.secure_dir.empty()) {
    add_security(qos, options.secure_dir, options.identity);
    impl_->security_log = std::make_unique<SecurityLog>(options.identity);
  }
  impl_->participant_profile = profile;
  // The participant id picks this process's shared-memory ports. Fast DDS 2.9 gives a new
  // participant the lowest free id, so a process restarted after a crash takes the dead one's
  // ports, "cleans" them as zombies and the living peers, which still have the old segments
  // mapped, write into memory nobody reads (eProsima/Fast-DDS#4728, fixed after 2.9): the
  // restarted process hears nothing. An id drawn from the PID makes that a 1-in-119 event;
  // a taken id is moved on by Fast DDS itself. IHU_DDS_PARTICIPANT_ID forces one.
  // Several fabrics of one process (tests) take the next ids.
  static std::atomic<uint32_t> fabrics_made{0};
  const char* forced = std::getenv("IHU_DDS_PARTICIPANT_ID");
  for (int attempt = 0; attempt < 119 && impl_->participant == nullptr; ++attempt) {
    qos.wire_protocol().participant_id =
        forced != nullptr ? std::atoi(forced)
                          : static_cast<int32_t>((static_cast<uint32_t>(::getpid()) * 7919u + fabrics_made++) % 119u);
    impl_->participant = factory->create_participant(static_cast<fdds::DomainId_t>(options.domain), qos,
                                                     impl_->security_log.get(), fdds::StatusMask::none());
    if (forced != nullptr) break;
    // another id moves past one taken in this process, but will not mend a certificate or a
    // grant: a few tries, not 119 of the same error
    if (!options.secure_dir.empty() && attempt >= 4) break;
  }
  if (impl_->participant == nullptr) {
    throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(options.domain) +
                             (options.secure_dir.empty() ? std::string()
                                                         : " with identity '" + options.identity + "' of " +
                                                               options.secure_dir.string() +
                                                               " (Fast DDS's SECURITY error above says why)"));
  }
}

DdsFabric::~DdsFabric() {
  impl_->participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(impl_->participant);
}

const std::string& DdsFabric::participant_profile() const { return impl_->participant_profile; }

std::unique_ptr<Endpoint> DdsFabric::open(const EndpointSpec& spec, Receiver receiver) {
  return std::make_unique<DdsEndpoint>(*impl_, spec, std::move(receiver));
}

bool DdsFabric::spin_until(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  return impl_->executor.wait_until(done, timeout);
}

bool DdsFabric::spin_until(const std::function<bool()>& done, std::chrono::steady_clock::time_point deadline) {
  return impl_->executor.wait_until(done, deadline);
}

}  // namespace ihu::dds
