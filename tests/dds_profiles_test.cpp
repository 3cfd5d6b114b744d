// The QoS the society runs with is the XML's (dds/ihu_profiles.xml), read the way the fabric
// reads it, and the fabric works end to end on a private domain.

#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

#include "dds/dds_fabric.hpp"
#include "test_support.hpp"

namespace ihu::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

// A participant on `domain` named `name`, with the default profiles and pool.
DdsOptions participant(int domain, const std::string& name,
                       Discovery discovery = Discovery::kEveryone) {
  DdsOptions o;
  o.domain = domain;
  o.name = name;
  o.discovery = discovery;
  return o;
}

// An endpoint of society `society` that hears and says the given topics.
EndpointSpec endpoint(const std::string& name, uint32_t society, std::vector<Topic> hears,
                      std::vector<Topic> says) {
  EndpointSpec e;
  e.name = name;
  e.society = society;
  e.hears = std::move(hears);
  e.says = std::move(says);
  return e;
}

TEST(DdsProfilesTest, TheXmlSetsReliabilityDurabilityHistoryAndTransports) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  ASSERT_EQ(factory->load_XML_profiles_file(default_profiles_file().string()), ReturnCode_t::RETCODE_OK);
  fdds::DomainParticipantQos pq;
  ASSERT_EQ(factory->get_participant_qos_from_profile("ihu_participant", pq), ReturnCode_t::RETCODE_OK);
  EXPECT_FALSE(pq.transport().use_builtin_transports);  // nothing leaves the host
  EXPECT_EQ(pq.transport().user_transports.size(), 1u);

  auto* p = factory->create_participant(testing::private_domain(), pq);
  ASSERT_NE(p, nullptr);
  auto* pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  auto* sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataWriterQos w;
  fdds::DataReaderQos r;

  ASSERT_EQ(pub->get_datawriter_qos_from_profile("ihu_manifest_writer", w), ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(w.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(w.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  ASSERT_EQ(sub->get_datareader_qos_from_profile("ihu_manifest_reader", r), ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(r.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(r.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(r.history().depth, 64);

  // the tick path: best-effort on one host, reliable across hosts; never data-sharing (a
  // killed reader poisons its writers)
  ASSERT_EQ(pub->get_datawriter_qos_from_profile("ihu_frame_writer", w), ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(w.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(w.data_sharing().kind(), fdds::OFF);
  EXPECT_EQ(w.history().depth, 16);
  ASSERT_EQ(sub->get_datareader_qos_from_profile("ihu_output_reader", r), ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(r.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(r.data_sharing().kind(), fdds::OFF);
  EXPECT_EQ(r.history().depth, 16);
  ASSERT_EQ(pub->get_datawriter_qos_from_profile("ihu_output_writer", w), ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(w.data_sharing().kind(), fdds::OFF);
  ASSERT_EQ(sub->get_datareader_qos_from_profile("ihu_frame_reader", r), ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(r.data_sharing().kind(), fdds::OFF);
  ASSERT_EQ(pub->get_datawriter_qos_from_profile("ihu_participant_lan_frame_writer", w), ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(w.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(w.data_sharing().kind(), fdds::OFF);

  ASSERT_EQ(pub->get_datawriter_qos_from_profile("ihu_chromosome_writer", w), ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(w.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(w.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(w.history().depth, 128);
  p->delete_contained_entities();
  factory->delete_participant(p);
}

TEST(DdsProfilesTest, TwoFabricsTalkOnAPrivateDomain) {
  DdsFabric a(participant(testing::private_domain(), "a"));
  DdsFabric b(participant(testing::private_domain(), "b"));
  int heard = 0, foreign = 0;
  auto reader = b.open(endpoint("reader", 4, {Topic::kOutput}, {}), [&](const Message& m) {
    const auto& o = std::get<IhuOutput>(m);
    heard += o.value == 0.25 ? 1 : 0;
    foreign += o.value == 0.75 ? 1 : 0;
  });
  reader->start();
  auto writer = a.open(endpoint("writer", 4, {}, {Topic::kOutput}), [](const Message&) {});
  writer->start();
  auto other = a.open(endpoint("other", 5, {}, {Topic::kOutput}), [](const Message&) {});
  other->start();
  ASSERT_TRUE(a.spin_until([&] { return writer->matched_readers(Topic::kOutput) == 1; },
                           std::chrono::milliseconds(10000)));
  // the output topic is best-effort: until the reader has matched the writer too, a sample
  // may be lost, so say it again until it is heard (the tick protocol does the same)
  bool got = false;
  for (int i = 0; i < 50 && !got; ++i) {
    writer->send(IhuOutput{4, 1, 0, 0, 0.25});
    other->send(IhuOutput{5, 1, 0, 0, 0.75});
    got = b.spin_until([&] { return heard > 0; }, std::chrono::milliseconds(100));
  }
  EXPECT_TRUE(got);
  // another society's partition never reaches this reader
  EXPECT_EQ(other->matched_readers(Topic::kOutput), 0);
  b.spin_until([] { return false; }, std::chrono::milliseconds(200));
  int seen_foreign = -1;
  b.spin_until([&] { seen_foreign = foreign; return true; }, std::chrono::milliseconds(0));
  EXPECT_EQ(seen_foreign, 0);
}

// Discovery::kLeaf (a relay IHU): every hub (bridge, evolver, tool) finds a leaf and is found by
// it, also a hub that starts after it, but two leaves never find each other, so a leaf's
// writer never matches another leaf's reader of the same topic and partition. And a
// Discovery::kByAnswers participant (the secure evolver), deaf to every multicast port, finds
// the leaf all the same.
TEST(DdsProfilesTest, ALeafIsFoundByEveryHubButNeverFindsAnotherLeaf) {
  const int d = testing::private_domain();
  DdsFabric hub(participant(d, "hub"));
  DdsFabric leaf_a(participant(d, "leaf_a", Discovery::kLeaf));
  DdsFabric leaf_b(participant(d, "leaf_b", Discovery::kLeaf));
  const auto nothing = [](const Message&) {};
  auto writer = leaf_a.open(endpoint("writer", 4, {}, {Topic::kOutput}), nothing);
  writer->start();
  auto leaf_reader = leaf_b.open(endpoint("leaf reader", 4, {Topic::kOutput}, {}), nothing);
  leaf_reader->start();
  auto hub_reader = hub.open(endpoint("hub reader", 4, {Topic::kOutput}, {}), nothing);
  hub_reader->start();
  ASSERT_TRUE(leaf_a.spin_until([&] { return writer->matched_readers(Topic::kOutput) == 1; },
                                std::chrono::milliseconds(10000)));
  // a hub that joins later is found too
  DdsFabric late_hub(participant(d, "late hub"));
  auto late_reader = late_hub.open(endpoint("late reader", 4, {Topic::kOutput}, {}), nothing);
  late_reader->start();
  ASSERT_TRUE(leaf_a.spin_until([&] { return writer->matched_readers(Topic::kOutput) == 2; },
                                std::chrono::milliseconds(10000)));
  // and the other leaf never is: past both leaves' initial announcements (5 x 100 ms) and the
  // first periodic one (3 s), the writer has still only the two hubs' readers
  leaf_a.spin_until([] { return false; }, std::chrono::milliseconds(3500));
  EXPECT_EQ(writer->matched_readers(Topic::kOutput), 2);
  // a participant that listens on no multicast port finds the leaf by its answer
  DdsFabric by_answers(participant(d, "by answers", Discovery::kByAnswers));
  auto answered_reader =
      by_answers.open(endpoint("answered reader", 4, {Topic::kOutput}, {}), nothing);
  answered_reader->start();
  ASSERT_TRUE(leaf_a.spin_until([&] { return writer->matched_readers(Topic::kOutput) == 3; },
                                std::chrono::milliseconds(10000)));
}

}  // namespace
}  // namespace ihu::dds
