// DDS-Security (issue 19, item 6; docs/security.md): a society made secure by
// launch_scripts/secure_society.sh evolves the in-process champion byte for byte, and
// strangers get nothing in: a participant without a certificate, one whose identity another CA
// signed, one whose permissions the society's CA did not sign, and nodes of the society asking
// for writers their permissions do not grant. Real processes: society.sh --secure (the
// two-wheeled robot's bridge and 4 IHUs) and evolve.sh --secure.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "dds/dds_fabric.hpp"
#include "societyPubSubTypes.h"
#include "society/input_error.hpp"
#include "test_support.hpp"
#include "tiny_experiment.hpp"

namespace ihu {
namespace {

using testing::json_field;
using testing::script;

using testing::ScratchDir;

// makes a society's security directory with the project's script
void make_security(
    const std::filesystem::path& out, const std::string& robot = "two_wheeled",
    const std::string& identities = "7 identities (bridge, evolver, operator, 4 IHUs)") {
  std::string text;
  ASSERT_EQ(testing::run_command(
                {script("secure_society.sh"), "--out", out.string(), "--robot", robot}, text),
            0)
      << text;
  ASSERT_NE(text.find(identities), std::string::npos) << text;
}

TEST(SecurityTest, TheScriptMakesACaGovernanceAndOneIdentityPerRole) {
  ScratchDir dir("ihu_security_files");
  make_security(dir / "sec");
  for (const char* f : {"ca.pem", "governance.p7s"}) EXPECT_TRUE(std::filesystem::exists(dir / "sec" / f)) << f;
  for (const char* id : {"bridge", "evolver", "operator", "ihu_left_wheel", "ihu_right_wheel"}) {
    for (const char* f : {"cert.pem", "key.pem", "permissions.p7s"})
      EXPECT_TRUE(std::filesystem::exists(dir / "sec" / id / f)) << id << "/" << f;
  }
  // the private keys are the owner's alone
  const auto perms = std::filesystem::status(dir / "sec/ihu_left_wheel/key.pem").permissions();
  EXPECT_EQ(perms & (std::filesystem::perms::group_all | std::filesystem::perms::others_all),
            std::filesystem::perms::none);
  // an IHU may write its own output and readiness, nothing else
  const std::string grant = testing::read_text(dir / "sec/ihu_left_wheel/permissions.xml");
  EXPECT_NE(grant.find("<subject_name>CN=ihu_left_wheel,O=IHU society</subject_name>"), std::string::npos) << grant;
  EXPECT_NE(grant.find("<topic>ihu/output</topic></topics>\n          <partitions><partition>ihu_*_s*_left_wheel<"),
            std::string::npos)
      << grant;
  EXPECT_EQ(grant.find("ihu/frame"), std::string::npos) << grant;
  // bad input: one line, exit 2, nothing written
  std::string out;
  EXPECT_EQ(testing::run_command({script("secure_society.sh"), "--out", (dir / "bad").string(), "--robot", "no_such"},
                                 out),
            2)
      << out;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad"));
  EXPECT_EQ(testing::run_command({script("secure_society.sh"), "--out", (dir / "bad").string(), "--days", "-1"}, out),
            2);
  EXPECT_NE(out.find("--days: must be a whole number"), std::string::npos) << out;
  // a node pointed at a directory without its files says which one
  EXPECT_EQ(testing::run_command({(testing::bin_dir() / "ihu_node").string(), "--robot", "two_wheeled", "--device",
                                  "left_wheel", "--society", "0", "--secure", (dir / "nothing").string()},
                                 out),
            2);
  EXPECT_NE(out.find("--secure: is no directory"), std::string::npos) << out;
}

TEST(SecurityTest, AnEvolutionWithSecurityOnGivesTheInProcessChampionByteForByte) {
  ScratchDir dir("ihu_security_evolve");
  make_security(dir / "sec");
  const auto config = testing::write_tiny_experiment(dir / "tiny.pbtxt", 2, 4, 2, 2.0);
  std::string out;
  ASSERT_EQ(testing::run_command({(testing::bin_dir() / "evolver_node").string(), "evolve", "--inprocess", "--config",
                                  config.string(), "--run-dir", (dir / "inprocess").string()},
                                 out),
            0)
      << out;
  // A secure society started at once sometimes leaves one handshake unfinished for good (Fast
  // DDS 2.9.1: about 1 start in 10 here, docs/security.md), and then never completes; the run
  // is started again in a fresh directory, at most three times.
  std::filesystem::path run;
  int status = -1;
  for (int attempt = 0; attempt < 3 && status != 0; ++attempt) {
    run = dir / ("secure" + std::to_string(attempt));
    status = testing::run_command({script("evolve.sh"), "--config", config.string(), "--societies", "1", "--domain",
                                   std::to_string(testing::private_domain()), "--secure", (dir / "sec").string(),
                                   "--run-dir", run.string()},
                                  out, std::chrono::milliseconds(80000));
  }
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("gen    2/2"), std::string::npos) << out;
  EXPECT_EQ(testing::read_text(run / "champion.pbtxt"), testing::read_text(dir / "inprocess/champion.pbtxt"));
  EXPECT_EQ(testing::read_text(run / "generations.csv"), testing::read_text(dir / "inprocess/generations.csv"));
}

// The 31-IHU Aibo under DDS-Security. Its relay IHUs authenticate only with the bridge and the
// evolver (they do not discover one another, docs/architecture.md), and the evolver takes in
// its discoveries on one thread, so the society completes and an evaluation over it is the
// in-process one. Before, all 528 pairs of its 33 participants shook hands at once and one was
// often left stuck (Fast DDS 2.9.1, docs/security.md). Should one stick all the same,
// `evaluate` starts again with a fresh participant by itself, and this test tries it three
// times.
TEST(SecurityTest, AnAiboSocietyOf31IhusEvaluatesWithSecurityOnAsInProcess) {
  ScratchDir dir("ihu_security_aibo");
  make_security(dir / "sec", "aibo_ers7", "34 identities (bridge, evolver, operator, 31 IHUs)");
  const std::string champion =
      (testing::source_dir() / "robots/aibo_ers7/champions/stand_seed1.pbtxt").string();
  const std::string domain = std::to_string(testing::private_domain());
  std::string alone;
  ASSERT_EQ(testing::run_command({(testing::bin_dir() / "evolver_node").string(), "evaluate",
                                  "--inprocess", "--champion", champion, "--duration-s", "1"},
                                 alone),
            0)
      << alone;
  testing::Child society(
      {script("society.sh"), "--robot", "aibo_ers7", "--society", "0", "--domain", domain,
       "--secure", (dir / "sec").string(), "--run-dir", (dir / "run").string()},
      dir / "society.log");
  ASSERT_TRUE(testing::wait_for_society(dir / "run", 31, std::chrono::milliseconds(60000)))
      << testing::read_text(dir / "society.log") << testing::read_text(dir / "run/bridge_s0.log");
  std::string secure;
  int status = -1;
  for (int attempt = 0; attempt < 3 && status != 0; ++attempt) {
    status = testing::run_command(
        {(testing::bin_dir() / "evolver_node").string(), "evaluate", "--champion", champion,
         "--duration-s", "1", "--domain", domain, "--secure", (dir / "sec").string()},
        secure, std::chrono::milliseconds(120000));
  }
  ASSERT_EQ(status, 0) << secure;
  ASSERT_FALSE(json_field(alone, "trajectory_digest").empty()) << alone;
  EXPECT_EQ(json_field(secure, "trajectory_digest"), json_field(alone, "trajectory_digest"))
      << secure;
  EXPECT_EQ(json_field(secure, "fitness"), json_field(alone, "fitness")) << secure;
  EXPECT_NE(secure.find("\"mode\":\"dds\""), std::string::npos) << secure;
  society.stop();
}

// A participant the society must not let in, writing an emergency stop to every bridge of the
// pool and frames to its IHUs, and reading its frames. Returns the readers its writers matched
// and the frames it heard while the society ran an episode.
struct Intrusion {
  int matched = 0;
  int frames_heard = 0;
};

class Intruder {
 public:
  // `writes_frames`: also write frames (an identity of the society's roles may not, but one
  // that nobody checks can)
  Intruder(const dds::DdsOptions& options, bool writes_frames) : fabric_(options) {
    EndpointSpec stop;
    stop.name = "intruder_stop";
    stop.says = {Topic::kEmergencyStop};
    stop_ = fabric_.open(stop, [](const Message&) {});
    EndpointSpec society;
    society.name = "intruder";
    society.robot = "two_wheeled";
    society.hears = {Topic::kFrame};
    if (writes_frames) society.says = {Topic::kFrame};
    society_ = fabric_.open(society, [this](const Message& m) {
      // the society's frames, not its own (a participant's reader matches its own writer)
      if (const auto* f = std::get_if<SensorFrame>(&m); f != nullptr && f->evaluation != kMine) ++frames_;
    });
    stop_->start();
    society_->start();
  }
  void attack() {
    EmergencyStop s;
    s.society = kAllSocieties;
    s.engaged = true;
    s.source = "intruder";
    stop_->send(s);
    SensorFrame f;
    f.evaluation = kMine;
    f.tick = 3;
    society_->send(f);
  }
  Intrusion outcome() {
    Intrusion i;
    fabric_.spin_until([&] {
      i.matched = stop_->matched_readers(Topic::kEmergencyStop);
      i.frames_heard = frames_;
      return true;
    }, std::chrono::milliseconds(0));
    return i;
  }

 private:
  static constexpr uint64_t kMine = 0x1d1e5;
  dds::DdsFabric fabric_;
  std::unique_ptr<Endpoint> stop_, society_;
  int frames_ = 0;
};

// makes an identity the society's CA signed whose permissions another CA signed: a forged grant
void forge_identity(const std::filesystem::path& sec, const std::filesystem::path& other, const std::string& name) {
  const auto id = sec / name;
  std::filesystem::create_directories(id);
  std::filesystem::copy_file(sec / "bridge/cert.pem", id / "cert.pem");
  std::filesystem::copy_file(sec / "bridge/key.pem", id / "key.pem");
  // a grant of everything to the bridge's subject, signed by the other society's CA
  testing::write_text(id / "permissions.xml",
                      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<dds><permissions><grant name=\"forged\">"
                      "<subject_name>CN=bridge,O=IHU society</subject_name><validity><not_before>2020-01-01T00:00:00"
                      "</not_before><not_after>2099-01-01T00:00:00</not_after></validity><allow_rule><domains>"
                      "<id_range><min>0</min><max>232</max></id_range></domains><publish><topics><topic>*</topic>"
                      "</topics><partitions><partition>*</partition></partitions></publish><subscribe><topics>"
                      "<topic>*</topic></topics><partitions><partition>*</partition></partitions></subscribe>"
                      "</allow_rule><default>DENY</default></grant></permissions></dds>\n");
  std::string out;
  ASSERT_EQ(testing::run_command({"/usr/bin/openssl", "smime", "-sign", "-in", (id / "permissions.xml").string(), "-text",
                                  "-out", (id / "permissions.p7s").string(), "-signer", (other / "ca.pem").string(),
                                  "-inkey", (other / "ca_key.pem").string()},
                                 out),
            0)
      << out;
}

// A participant made with Fast DDS directly, as a modified node would be: the society's CA for
// identities, a forger's CA for permissions and governance. It writes emergency stops.
class ForgedParticipant {
 public:
  ForgedParticipant(int domain, const std::filesystem::path& sec, const std::filesystem::path& forger,
                    const std::filesystem::path& id) {
    namespace fdds = eprosima::fastdds::dds;
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    factory->load_XML_profiles_file(dds::default_profiles_file().string());
    fdds::DomainParticipantQos qos;
    factory->get_participant_qos_from_profile("ihu_participant", qos);
    const auto file = [](const std::filesystem::path& f) { return "file://" + f.string(); };
    auto& p = qos.properties().properties();
    p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
    p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file(sec / "ca.pem"));
    p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(id / "cert.pem"));
    p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file(id / "key.pem"));
    p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
    p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file(forger / "ca.pem"));
    p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file(forger / "governance.p7s"));
    p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file(id / "permissions.p7s"));
    p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
    participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain), qos);
    if (participant_ == nullptr) return;
    fdds::TypeSupport type(new ihu_dds::EmergencyStopPubSubType());
    type.register_type(participant_);
    topic_ = participant_->create_topic(topic_name(Topic::kEmergencyStop), type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::PublisherQos pq = participant_->get_default_publisher_qos();
    pq.partition().push_back("ihu_default_stop");
    auto* pub = participant_->create_publisher(pq);
    fdds::DataWriterQos wq = pub->get_default_datawriter_qos();
    wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    wq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    writer_ = pub->create_datawriter(topic_, wq);
  }
  ~ForgedParticipant() {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  bool created() const { return writer_ != nullptr; }
  void attack() {
    ihu_dds::EmergencyStop s;
    s.society(kAllSocieties);
    s.engaged(true);
    s.source("forged");
    writer_->write(&s);
  }
  int matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Topic* topic_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

TEST(SecurityTest, StrangersGetNoSampleAcceptedAndTheirAttemptsAreLogged) {
  ScratchDir dir("ihu_security_strangers");
  make_security(dir / "sec");
  make_security(dir / "other");  // another society: its own CA, the same identity names
  // a stranger's security directory: the other CA's files, and as its own CA the other CA
  forge_identity(dir / "sec", dir / "other", "forged");
  const std::string domain = std::to_string(testing::private_domain());
  const std::string champion = (testing::source_dir() / "robots/two_wheeled/champions/avoid_seed2.pbtxt").string();
  ASSERT_TRUE(std::filesystem::exists(champion)) << champion;
  std::string alone;
  ASSERT_EQ(testing::run_command({(testing::bin_dir() / "evolver_node").string(), "evaluate", "--inprocess",
                                  "--champion", champion},
                                 alone),
            0)
      << alone;
  testing::Child society({script("society.sh"), "--robot", "two_wheeled", "--society", "0", "--domain", domain,
                          "--pool", "default", "--secure", (dir / "sec").string(), "--run-dir",
                          (dir / "run").string()},
                         dir / "society.log");
  ASSERT_TRUE(testing::wait_for_society(dir / "run", 4, std::chrono::milliseconds(60000)))
      << testing::read_text(dir / "society.log");

  const int d = std::stoi(domain);
  // no certificate at all
  Intruder plain({d, {}, {}, "plain", "default", {}, {}}, true);
  // an operator's identity from another CA
  Intruder other_ca({d, {}, {}, "other_ca", "default", dir / "other", "operator"}, false);
  // the society's CA's identity with a grant the society's CA never signed (a forged
  // permissions file): a participant whose own plugin trusts the forger for permissions
  ForgedParticipant forged(d, dir / "sec", dir / "other", dir / "sec/forged");
  ASSERT_TRUE(forged.created());

  // an IHU of the society may not write frames, nor another IHU's output
  {
    dds::DdsFabric ihu({d, {}, {}, "ihu_left_wheel", "default", dir / "sec", "ihu_left_wheel"});
    EndpointSpec frames;
    frames.name = "frames";
    frames.robot = "two_wheeled";
    frames.says = {Topic::kFrame};
    EXPECT_THROW(ihu.open(frames, [](const Message&) {}), std::runtime_error);
    EndpointSpec other;
    other.name = "other";
    other.robot = "two_wheeled";
    other.device = "right_wheel";
    other.says = {Topic::kOutput};
    EXPECT_THROW(ihu.open(other, [](const Message&) {}), std::runtime_error);
    other.device = "left_wheel";  // its own: granted
    EXPECT_NO_THROW(ihu.open(other, [](const Message&) {}));
  }

  // the strangers try for 3 s; then an episode runs with them still there
  for (int k = 0; k < 30; ++k) {
    plain.attack();
    other_ca.attack();
    forged.attack();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  // A participant joining a running secure society sometimes never finishes its handshake with
  // one of the society's (Fast DDS 2.9.1; about 1 evaluate in 10 here, docs/security.md): the
  // evaluation then ends after its 60 s wait for a complete society, and is tried again, as
  // evolve.sh's supervisor restarts an evolver. Three tries.
  std::string secure;
  int status = -1;
  for (int attempt = 0; attempt < 3 && status != 0; ++attempt) {
    status = testing::run_command({(testing::bin_dir() / "evolver_node").string(), "evaluate", "--champion", champion,
                                   "--domain", domain, "--secure", (dir / "sec").string()},
                                  secure, std::chrono::milliseconds(120000));
    if (status != 0) {
      EXPECT_NE(secure.find("complete societies"), std::string::npos) << secure;
    }
  }
  ASSERT_EQ(status, 0) << secure;
  // the episode is the in-process one: nothing of the strangers' got in
  ASSERT_FALSE(json_field(alone, "trajectory_digest").empty()) << alone;
  EXPECT_EQ(json_field(secure, "trajectory_digest"), json_field(alone, "trajectory_digest")) << secure;
  EXPECT_NE(secure.find("\"mode\":\"dds\""), std::string::npos) << secure;
  for (Intruder* i : {&plain, &other_ca}) {
    const Intrusion o = i->outcome();
    EXPECT_EQ(o.matched, 0);
    EXPECT_EQ(o.frames_heard, 0);
  }
  EXPECT_EQ(forged.matched(), 0);
  society.stop();
  const std::string log = testing::read_text(dir / "society.log") + testing::read_text(dir / "run/bridge_s0.log");
  EXPECT_EQ(log.find("emergency stop engaged"), std::string::npos) << log;
  // every process of the society logged the plain stranger it refused at authentication (the
  // other CA's is logged on the side that began the handshake, which the GUIDs decide), and the
  // society logged the forged grant at the permissions' check (each process that finished its
  // handshake with the forger: docs/security.md)
  std::string all;
  for (const std::string process : {"bridge_s0", "ihu_s0_left_wheel", "ihu_s0_right_ir", "ihu_s0_left_ir",
                                    "ihu_s0_right_wheel"}) {
    const std::string text = testing::read_text(dir / "run" / (process + ".log"));
    all += text;
    std::set<std::string> refused;
    const std::regex line("refused participant ([0-9a-f.]+): its authentication failed");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), line); it != std::sregex_iterator(); ++it)
      refused.insert((*it)[1].str());
    EXPECT_GE(refused.size(), 1u) << process << ":\n" << text;
  }
  EXPECT_NE(all.find("Failed verification of the permissions file"), std::string::npos) << all;
}

}  // namespace
}  // namespace ihu
