// The joint log's writer and reader on hand-made steps, a writer cut off mid-line, malformed
// files, and the rest time a fault test reads from it.
#include "pats/sim/joint_log.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "pats/sim/sim_error.hpp"

namespace pats::sim {
namespace {

const std::vector<std::string> kNames = {"j1", "j2", "j3", "j4", "j5", "j6", "j7"};

std::filesystem::path tempPath(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("pats_joint_log_" + std::to_string(::getpid()) + "_" + name);
}

StepSample step(double t, double q) {
  StepSample sample;
  sample.sim_time_s = t;
  sample.commanded.fill(q + 0.5);
  sample.measured.fill(q);
  return sample;
}

std::string errorOf(const std::string& text) {
  const auto path = tempPath("bad.csv");
  std::ofstream(path) << text;
  try {
    readJointLog(path);
  } catch (const SimError& e) {
    return e.what();
  }
  return "";
}

TEST(JointLog, WrittenStepsComeBackAndTheRestTimeIsTheLastMotion) {
  const auto path = tempPath("steps.csv");
  {
    JointLogWriter writer(path, kNames);
    // Moves 0 → 0.1 rad over the first three steps, then rests (within 0.5 mrad).
    writer.record(step(0.002, 0.0), 1000.000);
    writer.record(step(0.004, 0.05), 1000.002);
    writer.record(step(0.006, 0.0985), 1000.004);
    writer.record(step(0.008, 0.0995), 1000.006);
    writer.record(step(0.010, 0.1), 1000.008);
    EXPECT_FALSE(writer.failed());
  }
  const JointLog log = readJointLog(path);
  EXPECT_EQ(log.joint_names, kNames);
  ASSERT_EQ(log.rows.size(), 5U);
  EXPECT_FALSE(log.truncated_last_line);
  EXPECT_DOUBLE_EQ(log.rows[1].sim_time_s, 0.004);
  EXPECT_DOUBLE_EQ(log.rows[1].wall_time_s, 1000.002);
  EXPECT_DOUBLE_EQ(log.rows[1].measured[6], 0.05);
  EXPECT_DOUBLE_EQ(log.rows[1].commanded[0], 0.55);
  // 0.0985 is 1.5 mrad from the rest position: the last row still moving.
  EXPECT_DOUBLE_EQ(*lastMotionWallTime(log), 1000.004);
  EXPECT_DOUBLE_EQ(*lastMotionWallTime(log, 0.01), 1000.002);
  std::filesystem::remove(path);
}

TEST(JointLog, ALineCutOffByAKilledWriterIsSkippedAndSaid) {
  const auto path = tempPath("cut.csv");
  std::string header = "sim_time_s,wall_time_s";
  for (const auto& n : kNames) header += ",cmd_" + n;
  for (const auto& n : kNames) header += ",pos_" + n;
  std::ofstream(path) << header << "\n0.002,5,1,1,1,1,1,1,1,2,2,2,2,2,2,2\n0.004,5.002,1,1";
  const JointLog log = readJointLog(path);
  ASSERT_EQ(log.rows.size(), 1U);
  EXPECT_TRUE(log.truncated_last_line);
  EXPECT_DOUBLE_EQ(log.rows[0].measured[3], 2.0);
  EXPECT_DOUBLE_EQ(*lastMotionWallTime(log), 5.0);  // never moved: its first row
  std::filesystem::remove(path);
}

TEST(JointLog, MalformedFilesAreOneClearError) {
  EXPECT_NE(errorOf("").find("no header"), std::string::npos);
  EXPECT_NE(errorOf("time,x\n").find("line 1: not a joint log header"), std::string::npos);
  EXPECT_NE(errorOf("sim_time_s,wall_time_s,cmd_a,pos_b\n").find("is not cmd_J / pos_J"),
            std::string::npos);
  EXPECT_NE(errorOf("sim_time_s,wall_time_s,cmd_a,pos_a\n1,2,3\n").find("line 2: 3 fields"),
            std::string::npos);
  EXPECT_NE(errorOf("sim_time_s,wall_time_s,cmd_a,pos_a\n1,2,nan,4\n").find("'nan' is not"),
            std::string::npos);
  EXPECT_NE(errorOf("sim_time_s,wall_time_s,cmd_a,pos_a\n1,2,3x,4\n").find("'3x' is not"),
            std::string::npos);
  EXPECT_THROW(readJointLog("/nonexistent/joints.csv"), SimError);
  EXPECT_THROW(JointLogWriter("/nonexistent/dir/joints.csv", kNames), SimError);
  EXPECT_FALSE(lastMotionWallTime(JointLog{}).has_value());
}

}  // namespace
}  // namespace pats::sim
