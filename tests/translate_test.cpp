// The wire format: a message with every field set goes through its Fast DDS type and that
// type's CDR serialisation (what a DataWriter sends) and comes back unchanged.

#include "dds/translate.hpp"

#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "societyPubSubTypes.h"

namespace ihu::dds {
namespace {

// `wire` serialised as a DataWriter would, then read back as a DataReader would
template <typename PubSubType, typename Wire>
Wire through_cdr(Wire wire) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&wire)());
  EXPECT_TRUE(type.serialize(&wire, &payload));
  Wire back;
  EXPECT_TRUE(type.deserialize(&payload, &back));
  return back;
}

TEST(TranslateTest, AnEmergencyStopCrossesTheWireWithEveryField) {
  EmergencyStop m;
  m.society = kAllSocieties;
  m.engaged = true;
  m.source = "emergency_stop@lab-pc";
  m.reason = "cable caught";
  const EmergencyStop back = from_dds(through_cdr<ihu_dds::EmergencyStopPubSubType>(to_dds(m)));
  EXPECT_EQ(back.society, m.society);
  EXPECT_TRUE(back.engaged);
  EXPECT_EQ(back.source, m.source);
  EXPECT_EQ(back.reason, m.reason);
  m.society = 4;
  m.engaged = false;
  m.source = std::string(300, 'x');  // a long name is cut to what the wire bounds, not refused
  const EmergencyStop cut = from_dds(through_cdr<ihu_dds::EmergencyStopPubSubType>(to_dds(m)));
  EXPECT_EQ(cut.society, 4u);
  EXPECT_FALSE(cut.engaged);
  EXPECT_EQ(cut.source.size(), 128u);
}

TEST(TranslateTest, AnEpisodeStartCrossesTheWireWithEveryField) {
  EpisodeStart m;
  m.society = 3;
  m.evaluation = 123456789012ull;
  m.seed = 42;
  m.task = "walk";
  m.ticks = 625;
  m.control_period_s = 0.032;
  m.substeps = 16;
  m.physics.solver_iterations = 7;
  m.physics.solver_residual_threshold = 1e-9;
  m.physics.contact_erp = 0.35;
  m.physics.collision_margin_m = 0.002;
  m.pose = "stand";
  m.place = true;
  m.x_m = 0.25;
  m.y_m = -0.5;
  m.yaw_rad = 1.25;
  m.blend_pose = "lying";
  m.blend = 0.375;
  m.dispatched_ns = 987654321ull;
  m.rules = 0b1011;
  m.contact_debounce_ticks = 2;
  m.record_devices = true;
  m.run_to_end = true;
  const EpisodeStart back = from_dds(through_cdr<ihu_dds::EpisodeStartPubSubType>(to_dds(m)));
  EXPECT_EQ(back.society, m.society);
  EXPECT_EQ(back.evaluation, m.evaluation);
  EXPECT_EQ(back.seed, m.seed);
  EXPECT_EQ(back.task, m.task);
  EXPECT_EQ(back.ticks, m.ticks);
  EXPECT_EQ(back.control_period_s, m.control_period_s);
  EXPECT_EQ(back.substeps, m.substeps);
  EXPECT_EQ(back.physics.solver_iterations, m.physics.solver_iterations);
  EXPECT_EQ(back.physics.solver_residual_threshold, m.physics.solver_residual_threshold);
  EXPECT_EQ(back.physics.contact_erp, m.physics.contact_erp);
  EXPECT_EQ(back.physics.collision_margin_m, m.physics.collision_margin_m);
  EXPECT_EQ(back.pose, m.pose);
  EXPECT_EQ(back.place, m.place);
  EXPECT_EQ(back.x_m, m.x_m);
  EXPECT_EQ(back.y_m, m.y_m);
  EXPECT_EQ(back.yaw_rad, m.yaw_rad);
  EXPECT_EQ(back.blend_pose, m.blend_pose);
  EXPECT_EQ(back.blend, m.blend);
  EXPECT_EQ(back.dispatched_ns, m.dispatched_ns);
  EXPECT_EQ(back.rules, m.rules);
  EXPECT_EQ(back.contact_debounce_ticks, m.contact_debounce_ticks);
  EXPECT_EQ(back.record_devices, m.record_devices);
  EXPECT_EQ(back.run_to_end, m.run_to_end);
}

}  // namespace
TEST(TranslateTest, AResultCarriesAsManyMeasurementsAsTheBoundWithTheirFullNames) {
  // the Aibo's soft-rule walk reports 85 measurements (docs/walk.md "Soft rules"); a result
  // carries up to kMaxMeasurements, names up to the IDL's 48 characters
  EpisodeResult m;
  m.society = 2;
  m.evaluation = 77;
  m.ticks = 625;
  m.fitness = 0.0375;
  for (std::size_t i = 0; i < kMaxMeasurements; ++i) {
    std::string name = "fault_share_" + std::to_string(i) + "_";
    name.resize(48, 'x');
    m.measurements.push_back({name, 0.5 + static_cast<double>(i)});
  }
  const EpisodeResult back = from_dds(through_cdr<ihu_dds::EpisodeResultPubSubType>(to_dds(m)));
  ASSERT_EQ(back.measurements.size(), kMaxMeasurements);
  for (std::size_t i = 0; i < kMaxMeasurements; ++i) {
    EXPECT_EQ(back.measurements[i].name, m.measurements[i].name);
    EXPECT_EQ(back.measurements[i].value, m.measurements[i].value);
  }
  EXPECT_EQ(back.fitness, m.fitness);
  EXPECT_EQ(back.ticks, m.ticks);
}

}  // namespace ihu::dds
