#pragma once
// The society over Fast DDS: one DomainParticipant per process, one topic per message kind,
// partitioned by pool (one experiment's societies and evolver): the tick-path topics per
// robot and society ("ihu_<pool>_<robot>_s<K>"), the manifest shared by the pool
// ("ihu_<pool>_announce"). QoS comes from the XML profiles (dds/ihu_profiles.xml). Every receiver of
// the process runs on one SerialExecutor, in the listener thread that delivered the sample.

#include <filesystem>
#include <memory>
#include <string>

#include "society/transport.hpp"

namespace ihu::dds {

// Whom a participant discovers. Discovery is all-to-all by default, and its cost grows with the
// square of the participants (docs/performance.md, "Start-up"). A leaf (an IHU of the relay
// wiring, which hears only its bridge and its evolver) is found by every participant but finds
// only those that are no leaves: it listens for announcements on a multicast port of its own,
// to which every other participant also announces itself, and announces itself on the common
// one, where leaves do not listen. So the 31 IHUs of a relay society never discover one another.
// A participant that finds others *by answers* listens on no multicast port at all: it
// announces itself to everyone and learns of the others from their answers (a participant
// answers a new one it hears at once, on its unicast port), and of one that starts after it
// when that one hears its next periodic announcement (3 s). Its discoveries then all come in on
// one port, one receive thread: Fast DDS 2.9.1's security plugin races when several threads
// discover participants at once and leaves a handshake stuck (docs/security.md). Two such
// participants never find each other, so only one role may be one: the evolver finds
// societies so under DDS-Security (it needs no other evolver).
enum class Discovery { kEveryone, kLeaf, kByAnswers };

struct DdsOptions {
  int domain = 0;
  std::filesystem::path profiles;          // XML file; empty: default_profiles_file()
  std::string participant_profile;         // empty: $IHU_DDS_PARTICIPANT or "ihu_participant"
  std::string name = "ihu";                // participant name, for tools
  std::string pool = "default";            // checked with parse_pool
  // DDS-Security (docs/security.md): a directory made by launch_scripts/secure_society.sh, and
  // this participant's identity in it (a subdirectory: "bridge", "evolver", "operator",
  // "ihu_<device>"). Empty: no security.
  std::filesystem::path secure_dir;
  std::string identity;
  Discovery discovery = Discovery::kEveryone;
};

// $IHU_SECURE, else empty (no security).
std::filesystem::path default_secure_dir();

// $IHU_DDS_PROFILES, else dds/ihu_profiles.xml of the source tree.
std::filesystem::path default_profiles_file();
// $IHU_DOMAIN, else 0.
int default_domain();
// The highest domain id Fast DDS opens with its default ports (7400 + 250 x domain + 11 must
// stay below 65536); default_domain() answers kInvalidDomain for an IHU_DOMAIN that is no id in
// [0, kMaxDomain], and a fabric refuses it as bad input.
inline constexpr int kMaxDomain = 232;
inline constexpr int kInvalidDomain = -1;
// The leaves' multicast port is the domain's discovery port (7400 + 250 x domain) plus this,
// a port Fast DDS itself leaves unused (it takes +0, +1 and from +10 on).
inline constexpr uint32_t kLeafPortOffset = 2;
// $IHU_POOL, else "default".
std::string default_pool();

class DdsFabric : public Fabric {
 public:
  // Throws std::runtime_error naming what failed (profile file, participant).
  explicit DdsFabric(const DdsOptions& options);
  ~DdsFabric() override;
  std::unique_ptr<Endpoint> open(const EndpointSpec& spec, Receiver receiver) override;
  // The participant profile of the loaded XML file this fabric was made with (its transports).
  const std::string& participant_profile() const;
  bool spin_until(const std::function<bool()>& done, std::chrono::milliseconds timeout) override;
  // Up to a point in time, for real-time pacing (BridgeDriver::next_wakeup).
  bool spin_until(const std::function<bool()>& done, std::chrono::steady_clock::time_point deadline);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace ihu::dds
