// The replay viewer (viewer/, launch_scripts/view.sh) as a person sees it: headless Chromium
// opens the served page on a recording, paused at a tick. The page must have read every tick,
// draw the robot (its limb colour covers part of the scene) and place the trunk where the
// recording has it at that tick; the screenshot is a PNG of the window's size.

#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "tests/test_support.hpp"

namespace ihu {
namespace {

struct Page {
  int ticks = -1, tick = -1;
  std::vector<double> trunk;  // x y z qx qy qz qw
  long robot_pixels = -1, pixels = -1;
};

Page parse_page(const std::string& out) {
  Page p;
  std::smatch m;
  if (!std::regex_search(out, m,
                         std::regex(R"(view\.sh: page: ticks ([0-9]+) tick ([0-9]+) trunk ((?:\S+ ){7})robot_pixels ([0-9]+) of ([0-9]+))")))
    return p;
  p.ticks = std::stoi(m[1].str());
  p.tick = std::stoi(m[2].str());
  std::istringstream trunk(m[3].str());
  for (std::string v; trunk >> v;) p.trunk.push_back(std::stod(v));
  p.robot_pixels = std::stol(m[4].str());
  p.pixels = std::stol(m[5].str());
  return p;
}

// the recording's /trunk_pose message `index`, read by @mcap/core
std::vector<double> recorded_trunk(const std::filesystem::path& recording, int index) {
  std::string out;
  EXPECT_EQ(testing::run_command({"/usr/bin/env", "node", (testing::source_dir() / "viewer/mcap_summary.mjs").string(),
                                  recording.string(), "--message", "/trunk_pose:" + std::to_string(index)},
                                 out),
            0)
      << out;
  std::smatch m;
  const std::regex pose(
      R"("position":\{"x":([^,]+),"y":([^,]+),"z":([^}]+)\},"orientation":\{"x":([^,]+),"y":([^,]+),"z":([^,]+),"w":([^}]+)\})");
  if (!std::regex_search(out, m, pose)) return {};
  std::vector<double> v;
  for (int i = 1; i <= 7; ++i) v.push_back(std::stod(m[i].str()));
  return v;
}

// width and height from a PNG's IHDR chunk, or {0, 0}
std::pair<uint32_t, uint32_t> png_size(const std::filesystem::path& file) {
  const std::string b = testing::read_text(file);
  if (b.size() < 24 || b.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 || b.compare(12, 4, "IHDR") != 0) return {0, 0};
  const auto be32 = [&](std::size_t at) {
    uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
    return v;
  };
  return {be32(16), be32(20)};
}

// view.sh's served folders in /tmp
std::size_t served_folders() {
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator("/tmp"))
    n += e.path().filename().string().rfind("ihu_view.", 0) == 0;
  return n;
}

TEST(ViewerTest, HeadlessChromiumShowsTheRecordedRobotAtTheTickItWasAskedFor) {
  testing::ScratchDir dir("ihu_viewer");
  const auto recording = dir / "stand_up.mcap";
  std::string out;
  ASSERT_EQ(testing::run_command({(testing::bin_dir() / "evolver_node").string(), "evaluate", "--inprocess",
                                  "--champion",
                                  (testing::source_dir() / "robots/aibo_ers7/champions/stand_up_cmaes_per_ihu_seed1.pbtxt").string(),
                                  "--record", recording.string()},
                                 out),
            0)
      << out;
  const std::size_t before = served_folders();
  const std::string view = (testing::source_dir() / "launch_scripts/view.sh").string();
  const std::string port = std::to_string(20000 + ::getpid() % 20000);
  std::vector<Page> pages;
  for (const int tick : {0, 100}) {
    const auto png = dir / ("tick" + std::to_string(tick) + ".png");
    ASSERT_EQ(testing::run_command({view, recording.string(), "--port", port, "--screenshot", png.string(), "--tick",
                                    std::to_string(tick), "--size", "1000x700"},
                                   out, std::chrono::milliseconds(240000)),
              0)
        << out;
    const Page page = parse_page(out);
    ASSERT_EQ(page.ticks, 156) << out;  // the recording's ticks
    EXPECT_EQ(page.tick, tick) << out;
    // the trunk the page drew is the recording's at that tick, to the bit
    EXPECT_EQ(page.trunk, recorded_trunk(recording, tick)) << out;
    // the robot is in the picture: its limbs cover at least 1 % of the scene
    EXPECT_GT(page.robot_pixels * 100, page.pixels) << out;
    EXPECT_EQ(png_size(png), std::make_pair(1000u, 700u)) << png;
    pages.push_back(page);
  }
  // lying at tick 0, up by tick 100: the page moved the robot
  ASSERT_EQ(pages.size(), 2u);
  EXPECT_GT(pages[1].trunk[2], pages[0].trunk[2] + 0.03);
  // nothing left behind: every served folder view.sh made is gone
  EXPECT_EQ(served_folders(), before);
}

TEST(ViewerTest, ViewShRefusesWhatItCannotShowWithOneLine) {
  testing::ScratchDir dir("ihu_viewer_bad");
  const std::string view = (testing::source_dir() / "launch_scripts/view.sh").string();
  std::string out;
  EXPECT_EQ(testing::run_command({view, (dir / "none.mcap").string()}, out), 2);
  EXPECT_NE(out.find("view.sh: RECORDING: no such file"), std::string::npos) << out;
  testing::write_text(dir / "junk.mcap", "not an mcap file");
  EXPECT_EQ(testing::run_command({view, (dir / "junk.mcap").string()}, out), 2);
  EXPECT_NE(out.find("view.sh: RECORDING: not a readable recording"), std::string::npos) << out;
  EXPECT_EQ(testing::run_command({view, (dir / "junk.mcap").string(), "--port"}, out), 2);
  EXPECT_NE(out.find("view.sh: --port: needs a value"), std::string::npos) << out;
  EXPECT_EQ(testing::run_command({view, (dir / "junk.mcap").string(), "--tick", "x"}, out), 2);
  EXPECT_NE(out.find("view.sh: --tick: must be a tick number"), std::string::npos) << out;
}

}  // namespace
}  // namespace ihu
