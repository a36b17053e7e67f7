// The whole executor through the in-memory port on the simulator's rendered cloud (pats::sim
// in-process, no DDS): a grasp is planned and confirmed, the test answers as the driver, and a
// STOP during the transit reaches the arm and the hand through the port.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "fake_executor_port.hpp"
#include "pats/executor/executor.hpp"
#include "pats/sim/simulator.hpp"
#include "sim_targets.hpp"

namespace pats::executor {
namespace {

using namespace std::chrono_literals;
using Record = testing::FakeExecutorPort::Record;

constexpr std::int64_t kStamp = 1'765'000'000'000'000'000LL;

TEST(ExecutorOverFakePortOnSim, StopDuringTheTransitStopsTheArmThroughThePort) {
  const auto sim = sim::Simulator::loadScene("cabinet1");
  const sim::RgbdFrame frame = sim->renderRgbd();
  const sim::SegmentationImage labels = sim->renderSegmentation();
  auto cloud = std::make_shared<CameraCloud>();
  cloud->stampNs = kStamp;
  cloud->frameId = frame.info.frame_id;
  cloud->cloud.width = frame.color.width;
  cloud->cloud.height = frame.color.height;
  for (const auto& p : frame.cloud) cloud->cloud.points.emplace_back(p.x, p.y, p.z);

  const char* name = "dark_cylinder";
  GraspRequest request;
  request.id = "1";
  request.expiry = Clock::now() + 120s;
  request.snapshotNs = kStamp;
  request.mask.width = labels.width;
  request.mask.height = labels.height;
  request.mask.data = labels.mask(name);
  const auto tap = testing::frontFacePixel(frame, request.mask.data, sim->object(name).base_from_object.translation());
  ASSERT_TRUE(tap.has_value());
  request.pixel = {tap->u, tap->v};

  testing::FakeExecutorPort port;
  ExecutorOptions options;
  options.robotsDir = std::string(PATS_SHARED_DATA_DIR) + "/robots";
  options.planner.seed = 5;
  options.cameraPose = frame.info.base_from_camera;
  Executor executor(port, options);
  JointStateReading joints;
  const auto measured = sim->jointState();
  for (int i = 0; i < 7; ++i) {
    joints.names.push_back("panda_joint" + std::to_string(i + 1));
    joints.positions.push_back(measured.positions[static_cast<std::size_t>(i)]);
    joints.velocities.push_back(0.0);
  }
  port.jointState(joints);
  port.pushCloud(cloud);
  port.grasp(request);

  ASSERT_TRUE(port.waitFor([](const Record& r) { return !r.proposals.empty() || !r.rejections.empty(); }, 120s));
  Record sent = port.sent();
  ASSERT_TRUE(sent.rejections.empty()) << sent.rejections.front().why.reason;
  const Proposal& proposal = sent.proposals.front();
  EXPECT_EQ(proposal.requestId, "1");
  EXPECT_EQ(proposal.kind, PlanKind::kGrasp);
  EXPECT_EQ(proposal.jointNames.size(), 7U);
  ASSERT_FALSE(proposal.transit.positions.empty());

  port.command(CommandAction::kConfirm, "1");
  // First the hand opens to its pre-shape; the test answers as the driver.
  ASSERT_TRUE(port.waitFor([](const Record& r) { return !r.gripperCommands.empty(); }));
  const GripperCommand open = port.sent().gripperCommands.front();
  EXPECT_EQ(open.mode, GripperMode::kMove);
  EXPECT_GT(open.width, 0.0);
  GripperReading hand;
  hand.width = open.width;
  hand.lastRequestId = open.requestId;
  hand.lastResult = GripperResult::kSucceeded;
  port.gripperState(hand);
  // Then the transit goes to the arm, which (here) never moves.
  ASSERT_TRUE(port.waitFor([](const Record& r) { return !r.trajectories.empty(); }));
  sent = port.sent();
  EXPECT_EQ(sent.trajectories.front().trajectory.positions.size(), proposal.transit.positions.size());
  EXPECT_EQ(sent.statuses.back().state, ExecutorState::kExecuting);

  port.command(CommandAction::kStop, "1");
  sent = port.sent();
  ASSERT_EQ(sent.trajectories.size(), 2U);
  EXPECT_TRUE(sent.trajectories.back().trajectory.positions.empty());
  EXPECT_EQ(sent.gripperCommands.back().mode, GripperMode::kStop);
  ASSERT_TRUE(port.waitFor([](const Record& r) {
    return r.statuses.back().lastRequestId == "1" && r.statuses.back().lastResult == Result::kStopped;
  }));
  // The execution reports where it was stopped; the STOP's own handler may report the stop
  // once more after it (when the execution ended first), with the same result.
  ASSERT_TRUE(port.waitFor([](const Record& r) {
    for (const auto& v : r.statuses) {
      if (v.message == "stopped by the operator during the move to the pre-grasp pose") return true;
    }
    return false;
  }));
  sent = port.sent();
  EXPECT_EQ(sent.statuses.back().state, ExecutorState::kStopped);
  EXPECT_EQ(sent.statuses.back().message.rfind("stopped by the operator", 0), 0U) << sent.statuses.back().message;
  EXPECT_EQ(sent.trajectories.size(), 2U);  // nothing of the execution after the stop
}

}  // namespace
}  // namespace pats::executor
