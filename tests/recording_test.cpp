// Recordings (evolver_node evaluate --record, evolver_node/recording.hpp): the MCAP file read
// back by @mcap/core, an independent reader (viewer/mcap_summary.mjs), holds the schemas,
// channels and counts it should, its trunk poses are the episode's trajectory, and a DDS
// society's recording is the in-process one byte for byte.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <regex>
#include <string>

#include "tests/test_support.hpp"

namespace ihu {
namespace {

using testing::json_field;

const std::string kChampion = "robots/aibo_ers7/champions/stand_up_cmaes_per_ihu_seed1.pbtxt";

std::string evolver() { return (testing::bin_dir() / "evolver_node").string(); }

// viewer/mcap_summary.mjs's lines for `file`
std::string summary(const std::filesystem::path& file, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> argv = {"/usr/bin/env", "node", (testing::source_dir() / "viewer/mcap_summary.mjs").string(),
                                   file.string()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  std::string out;
  EXPECT_EQ(testing::run_command(argv, out, std::chrono::milliseconds(60000)), 0) << out;
  return out;
}

std::string line_with(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(prefix, 0) == 0) return line;
  }
  return "";
}

TEST(RecordingTest, AnInProcessRecordingReadsBackWithEveryTickAndTheEpisodesTrajectory) {
  testing::ScratchDir dir("ihu_recording");
  std::string out;
  ASSERT_EQ(testing::run_command({evolver(), "evaluate", "--inprocess", "--champion",
                                  (testing::source_dir() / kChampion).string(), "--record",
                                  (dir / "stand_up.mcap").string(), "--trajectory-csv",
                                  (dir / "trajectory.csv").string()},
                                 out),
            0)
      << out;
  EXPECT_FALSE(std::filesystem::exists(dir / "stand_up.mcap.tmp"));
  const std::string ticks = json_field(out, "ticks");
  ASSERT_EQ(ticks, "156") << out;
  const std::string s = summary(dir / "stand_up.mcap", {"--message", "/trunk_pose:0", "--message", "/trunk_pose:155",
                                                        "--message", "/joints:155", "--message", "/contacts:155"});

  // Foxglove's schemas where one fits, ours for the rest; one message per tick on each
  const std::map<std::string, std::string> topics = {
      {"/tf", "foxglove.FrameTransforms"}, {"/scene", "foxglove.SceneUpdate"},
      {"/trunk_pose", "foxglove.PoseInFrame"}, {"/base", "ihu.BaseState"},
      {"/joints", "ihu.JointStates"},       {"/contacts", "ihu.Contacts"},
      {"/accelerometer", "ihu.Accelerometer"}, {"/ihu_outputs", "ihu.IhuOutputs"},
      {"/devices", "ihu.DeviceReadings"}};
  int id = 0;
  for (const auto& [topic, schema] : topics) {
    std::smatch m;
    ASSERT_TRUE(std::regex_search(s, m, std::regex("channel ([0-9]+) " + topic + " json schema ([0-9]+) messages ([0-9]+)")))
        << topic << "\n" << s;
    EXPECT_NE(s.find("schema " + m[2].str() + " " + schema + " jsonschema"), std::string::npos) << topic;
    EXPECT_EQ(m[3].str(), topic == "/scene" ? "1" : ticks) << topic;
    EXPECT_EQ(line_with(s, "indexed " + topic + " "), "indexed " + topic + " " + m[3].str());
    ++id;
  }
  EXPECT_EQ(id, 9);
  const int messages = 8 * 156 + 1;
  EXPECT_NE(line_with(s, "statistics ").find("statistics messages " + std::to_string(messages) + " schemas 9 channels 9"),
            std::string::npos)
      << s;
  EXPECT_NE(line_with(s, "stream ").find("messages " + std::to_string(messages)), std::string::npos) << s;
  EXPECT_EQ(line_with(s, "data_crc"), "data_crc ok");
  const std::string episode = line_with(s, "metadata episode ");
  EXPECT_NE(episode.find(" robot=aibo_ers7"), std::string::npos) << episode;
  EXPECT_NE(episode.find(" ticks=156"), std::string::npos) << episode;
  EXPECT_NE(episode.find(" links=19"), std::string::npos) << episode;
  const std::string result = line_with(s, "metadata result ");
  ASSERT_FALSE(json_field(out, "trajectory_digest").empty() || json_field(out, "fitness").empty()) << out;
  EXPECT_NE(result.find(" trajectory_digest=" + json_field(out, "trajectory_digest")), std::string::npos) << result;
  EXPECT_NE(result.find(" fitness=" + json_field(out, "fitness")), std::string::npos) << result;

  // the trunk's pose at the first and last tick is the episode's trajectory, to the bit
  std::istringstream csv(testing::read_text(dir / "trajectory.csv"));
  std::vector<std::string> rows;
  for (std::string row; std::getline(csv, row);) rows.push_back(row);
  ASSERT_EQ(rows.size(), 157u);
  for (const int tick : {0, 155}) {
    const std::string pose = line_with(s, "message /trunk_pose " + std::to_string(tick) + " ");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(pose, m, std::regex(R"("position":\{"x":([^,]+),"y":([^,]+),"z":([^}]+)\})"))) << pose;
    std::istringstream row(rows[static_cast<std::size_t>(tick) + 1]);
    std::string cell;
    std::vector<double> v;
    while (std::getline(row, cell, ',')) v.push_back(std::stod(cell));
    EXPECT_EQ(std::stod(m[1].str()), v[1]) << tick;
    EXPECT_EQ(std::stod(m[2].str()), v[2]) << tick;
    EXPECT_EQ(std::stod(m[3].str()), v[3]) << tick;
  }
  // four paws down at the end, as the result says; twelve joints with angles and targets
  EXPECT_NE(line_with(s, "message /contacts 155 ").find(R"("down":[true,true,true,true])"), std::string::npos) << s;
  const std::string joints = line_with(s, "message /joints 155 ");
  EXPECT_NE(joints.find(R"("name":["lf_j1","lf_j2","lf_j3","rf_j1")"), std::string::npos) << joints;
  EXPECT_EQ(joints.find("null"), std::string::npos) << joints;
}

TEST(RecordingTest, ADdsSocietysRecordingIsTheInProcessOneByteForByte) {
  testing::ScratchDir dir("ihu_recording_dds");
  const std::string champion = (testing::source_dir() / kChampion).string();
  std::string out;
  ASSERT_EQ(testing::run_command({evolver(), "evaluate", "--inprocess", "--champion", champion, "--record",
                                  (dir / "inprocess.mcap").string()},
                                 out),
            0)
      << out;
  const std::string domain = std::to_string(testing::private_domain());
  testing::Child society({(testing::source_dir() / "launch_scripts/society.sh").string(), "--robot", "aibo_ers7",
                          "--wiring", "relay", "--society", "0", "--domain", domain, "--pool", "recording",
                          "--run-dir", (dir / "run").string()},
                         dir / "society.log");
  ASSERT_TRUE(testing::wait_for_society(dir / "run", 31)) << testing::read_text(dir / "society.log");
  std::string dds;
  ASSERT_EQ(testing::run_command({evolver(), "evaluate", "--champion", champion, "--domain", domain, "--pool",
                                  "recording", "--record", (dir / "dds.mcap").string()},
                                 dds, std::chrono::milliseconds(120000)),
            0)
      << dds;
  society.stop();
  ASSERT_FALSE(json_field(dds, "trajectory_digest").empty()) << dds;
  EXPECT_EQ(json_field(dds, "trajectory_digest"), json_field(out, "trajectory_digest"));
  EXPECT_NE(dds.find("\"mode\":\"dds\""), std::string::npos) << dds;
  const std::string a = testing::read_text(dir / "inprocess.mcap");
  const std::string b = testing::read_text(dir / "dds.mcap");
  EXPECT_GT(a.size(), 100000u);
  EXPECT_TRUE(a == b) << a.size() << " vs " << b.size() << " bytes";
}

TEST(RecordingTest, ARecordingThatCannotBeWrittenIsRefusedBeforeTheEpisode) {
  testing::ScratchDir dir("ihu_recording_bad");
  std::string out;
  EXPECT_EQ(testing::run_command({evolver(), "evaluate", "--inprocess", "--champion",
                                  (testing::source_dir() / kChampion).string(), "--record", dir.path().string()},
                                 out),
            2);
  EXPECT_NE(out.find("--record: is a directory, not a file"), std::string::npos) << out;
  EXPECT_EQ(out.find("\"fitness\""), std::string::npos) << out;  // no episode ran
  EXPECT_EQ(testing::run_command({evolver(), "evaluate", "--inprocess", "--champion",
                                  (testing::source_dir() / kChampion).string(), "--record",
                                  (dir / "missing/x.mcap").string()},
                                 out),
            2);
  EXPECT_NE(out.find("--record: its directory does not exist"), std::string::npos) << out;
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

// evaluate's stdout is its one JSON line, whatever else it is asked for: the gait summary, the
// recording's line and the farm's go to stderr (a script can pipe stdout to a JSON reader)
TEST(RecordingTest, EvaluatesStdoutIsTheOneJsonLineWhateverElseItWrites) {
  testing::ScratchDir dir("ihu_evaluate_stdout");
  const std::string command = evolver() + " evaluate --inprocess --champion " +
                              (testing::source_dir() / "robots/aibo_ers7/champions/walk_seed1.pbtxt").string() +
                              " --duration-s 2 --gait-svg " + (dir / "gait.svg").string() + " --record " +
                              (dir / "walk.mcap").string() + " 2>" + (dir / "stderr.txt").string();
  std::string out;
  ASSERT_EQ(testing::run_command({"/bin/sh", "-c", command}, out), 0) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_EQ(out.rfind("{\"robot\":\"aibo_ers7\"", 0), 0u) << out;
  EXPECT_EQ(out.back(), '\n');
  EXPECT_EQ(out[out.size() - 2], '}') << out;
  const std::string err = testing::read_text(dir / "stderr.txt");
  EXPECT_NE(err.find("duty factor"), std::string::npos) << err;
  EXPECT_NE(err.find("evaluate: recorded 63 ticks"), std::string::npos) << err;
}

}  // namespace
}  // namespace ihu
