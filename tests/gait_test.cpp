// Gait analysis of a recorded episode: feet down per tick, duty factors and lifts, forward
// speed along the first heading, height and unwrapped heading drift, on a hand-made episode.

#include "evolver_node/gait.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "evolver_node/svg_plot.hpp"
#include "robot.pb.h"

namespace ihu::evolver {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Two devices: a joint angle and one foot switch.
std::vector<DeviceInfo> devices() {
  DeviceInfo angle{"knee_angle", DeviceKind::kSensor, schema::Device::JOINT_ANGLE};
  DeviceInfo foot{"paw", DeviceKind::kSensor, schema::Device::CONTACT};
  return {angle, foot};
}

// 4 ticks of 0.5 s heading along +y, crossing the +-pi seam while turning.
EpisodeResult episode() {
  EpisodeResult r;
  const double yaw[] = {kPi - 0.1, kPi - 0.05, -kPi + 0.05, -kPi + 0.1};
  const double paw[] = {1, 0, 1, 0};
  for (int t = 0; t < 4; ++t) {
    r.trajectory.insert(r.trajectory.end(), {0.01 * t, 0.1 * t, 0.14 - 0.01 * t, yaw[t]});
    r.device_trace.insert(r.device_trace.end(), {0.5, paw[t]});
  }
  return r;
}

TEST(GaitTest, AnalysisOfAHandMadeEpisode) {
  const GaitAnalysis g = analyse_gait(episode(), devices(), 0.5);
  ASSERT_EQ(g.feet, std::vector<std::string>{"paw"});
  EXPECT_EQ(g.down[0], (std::vector<char>{1, 0, 1, 0}));
  EXPECT_DOUBLE_EQ(g.duty_factor[0], 0.5);
  EXPECT_EQ(g.lifts[0], 2);
  // the first heading is about -x: the robot moving +x and +y goes backwards along it
  const double c = std::cos(kPi - 0.1), s = std::sin(kPi - 0.1);
  EXPECT_NEAR(g.forward_m[3], 0.03 * c + 0.3 * s, 1e-12);
  EXPECT_NEAR(g.mean_speed_m_s, g.forward_m[3] / 2.0, 1e-12);
  // speed over the last second (two ticks), less at the start
  EXPECT_NEAR(g.speed_m_s[3], (g.forward_m[3] - g.forward_m[1]) / 1.0, 1e-12);
  EXPECT_NEAR(g.speed_m_s[1], g.forward_m[1] / 0.5, 1e-12);
  EXPECT_EQ(g.speed_m_s[0], 0);
  EXPECT_NEAR(g.mean_height_m, 0.125, 1e-12);
  // 0.2 rad of turning across the seam, not 2 pi minus it
  EXPECT_NEAR(g.final_drift_rad, 0.2, 1e-12);
  EXPECT_NEAR(g.max_drift_rad, 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(g.duration_s, 2.0);
  const std::string csv = gait_csv(g);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "tick,time_s,forward_m,speed_m_s,height_m,drift_rad,paw_down");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  const std::string svg = gait_svg(g, "test", 2);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("stroke=\"#d62728\" stroke-width=\"2\"/>"), std::string::npos);  // the mark
  EXPECT_NE(gait_summary(g).find("duty factor paw 0.50; lifts paw 2"), std::string::npos) << gait_summary(g);
}

TEST(GaitTest, AnEpisodeWithoutADeviceTraceIsRefused) {
  EpisodeResult r = episode();
  r.device_trace.pop_back();
  EXPECT_THROW(analyse_gait(r, devices(), 0.5), std::invalid_argument);
  r.device_trace.clear();
  EXPECT_THROW(analyse_gait(r, devices(), 0.5), std::invalid_argument);
}

TEST(TopViewTest, APathThatNeverMovedInAWorldWithoutBoxesIsDrawnNotNaN) {
  const std::string one_point = top_view_svg("still", {}, {{0.25, -0.5}});
  const std::string still = top_view_svg("still", {}, {{0.25, -0.5}, {0.25, -0.5}});
  for (const std::string& svg : {one_point, still}) {
    EXPECT_EQ(svg.find("nan"), std::string::npos) << svg;
    EXPECT_EQ(svg.find("inf"), std::string::npos) << svg;
  }
}

}  // namespace
}  // namespace ihu::evolver
