// The whole executor through the in-memory port on the simulator's rendered cloud (pats::sim
// in-process, no DDS): a grasp is planned and confirmed, the test answers as the driver and
// beats as the station. The motion goes out as chunks with stop tails; a STOP, or the station
// falling silent, stops the arm with a stop tail and latches the executor.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "fake_executor_port.hpp"
#include "pats/executor/executor.hpp"
#include "pats/executor/motion_stream.hpp"
#include "pats/sim/simulator.hpp"
#include "sim_targets.hpp"

namespace pats::executor {
namespace {

using namespace std::chrono_literals;
using Record = testing::FakeExecutorPort::Record;

constexpr std::int64_t kStamp = 1'765'000'000'000'000'000LL;

class ExecutorOverFakePortOnSim : public ::testing::Test {
 protected:
  void SetUp() override {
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
    request.station = testing::kTestStation;
    request.id = "1";
    request.expiry = Clock::now() + 120s;
    request.snapshotNs = kStamp;
    request.mask.width = labels.width;
    request.mask.height = labels.height;
    request.mask.data = labels.mask(name);
    const auto tap = testing::frontFacePixel(frame, request.mask.data, sim->object(name).base_from_object.translation());
    ASSERT_TRUE(tap.has_value());
    request.pixel = {tap->u, tap->v};

    ExecutorOptions options;
    options.robotsDir = std::string(PATS_SHARED_DATA_DIR) + "/robots";
    options.planner.seed = 5;
    options.cameraPose = frame.info.base_from_camera;
    options.maxJointStateAge = std::chrono::hours(1);  // the test's driver speaks once
    executor_ = std::make_unique<Executor>(port_, options);
    const auto measured = sim->jointState();
    for (int i = 0; i < 7; ++i) {
      joints_.names.push_back("panda_joint" + std::to_string(i + 1));
      joints_.positions.push_back(measured.positions[static_cast<std::size_t>(i)]);
      joints_.velocities.push_back(0.0);
    }
    port_.jointState(joints_);
    port_.pushCloud(cloud);
    beats_ = std::thread([this] {
      while (!done_.load()) {
        if (beating_.load()) port_.heartbeat();
        std::this_thread::sleep_for(50ms);  // the station's beat period (20 Hz)
      }
    });
    port_.grasp(request);
    ASSERT_TRUE(port_.waitFor([](const Record& r) { return !r.proposals.empty() || !r.rejections.empty(); }, 120s));
    const Record sent = port_.sent();
    ASSERT_TRUE(sent.rejections.empty()) << sent.rejections.front().why.reason;
    proposal_ = sent.proposals.front();
    ASSERT_FALSE(proposal_.transit.positions.empty());
  }

  void TearDown() override {
    done_.store(true);
    if (beats_.joinable()) beats_.join();
    executor_.reset();
  }

  // Confirms, opens the hand as the driver, and waits for the transit's first chunks.
  void confirmAndStartTheTransit(std::size_t chunks) {
    port_.command(CommandAction::kConfirm, "1");
    ASSERT_TRUE(port_.waitFor([](const Record& r) { return !r.gripperCommands.empty(); }));
    const GripperCommand open = port_.sent().gripperCommands.front();
    EXPECT_EQ(open.mode, GripperMode::kMove);
    GripperReading hand;
    hand.width = open.width;
    hand.lastRequestId = open.requestId;
    hand.lastResult = GripperResult::kSucceeded;
    port_.gripperState(hand);
    ASSERT_TRUE(port_.waitFor([chunks](const Record& r) { return r.trajectories.size() >= chunks; }));
  }

  testing::FakeExecutorPort port_;
  std::unique_ptr<Executor> executor_;
  JointStateReading joints_;
  Proposal proposal_;
  std::atomic<bool> done_{false};
  std::atomic<bool> beating_{true};
  std::thread beats_;
};

// The TCP-side limits the stop tails are held to: the Panda's acceleration limits.
const double kPandaAcceleration[7] = {3.75, 1.875, 2.5, 3.125, 3.75, 5.0, 5.0};

void expectEndsAtRestWithinTheLimits(const motion::Trajectory& t) {
  ASSERT_FALSE(t.positions.empty());
  EXPECT_TRUE(t.velocities.back().isZero()) << "a chunk ends at rest";
  for (const auto& a : t.accelerations) {
    for (int j = 0; j < 7; ++j) EXPECT_LE(std::abs(a[j]), kPandaAcceleration[j] * 1.0001) << "joint " << j + 1;
  }
}

TEST_F(ExecutorOverFakePortOnSim, TheTransitIsStreamedInChunksThatEachEndAtRest) {
  confirmAndStartTheTransit(3);
  const Record sent = port_.sent();
  const auto& first = sent.trajectories[0];
  const auto& second = sent.trajectories[1];
  expectEndsAtRestWithinTheLimits(first.trajectory);
  expectEndsAtRestWithinTheLimits(second.trajectory);
  // A chunk holds 0.3 s of the motion and its tail: far less than the whole transit.
  EXPECT_LT(first.trajectory.duration(), 0.3 + 1.2);
  EXPECT_GT(proposal_.transit.duration(), first.trajectory.duration() - 1.2);
  // The next one starts about a period later, on the same path, before the first one's tail.
  const double gap = std::chrono::duration<double>(second.start - first.start).count();
  EXPECT_GT(gap, 0.05);
  EXPECT_LT(gap, 0.3) << "it must replace the first before that one's tail begins";
  const auto on_first = sampleMotion(first.trajectory, gap);
  const auto on_second = sampleMotion(second.trajectory, 0.0);
  EXPECT_TRUE(on_first.position.isApprox(on_second.position, 1e-6));
  EXPECT_EQ(sent.statuses.back().state, ExecutorState::kExecuting);
}

TEST_F(ExecutorOverFakePortOnSim, StopDuringTheTransitSendsAStopTailAndLatches) {
  confirmAndStartTheTransit(1);
  port_.command(CommandAction::kStop, "");
  Record sent = port_.sent();
  const std::size_t after_stop = sent.trajectories.size();
  const motion::Trajectory& stop = sent.trajectories.back().trajectory;
  // A stop tail from where the stream was, not an instant stop: it decelerates to rest.
  expectEndsAtRestWithinTheLimits(stop);
  EXPECT_EQ(sent.gripperCommands.back().mode, GripperMode::kStop);
  EXPECT_EQ(sent.statuses.back().latch, Latch::kStop);
  ASSERT_TRUE(port_.waitFor([](const Record& r) {
    for (const auto& v : r.statuses) {
      if (v.lastRequestId == "1" && v.lastResult == Result::kStopped &&
          v.message == "stopped by the operator during the move to the pre-grasp pose") {
        return true;
      }
    }
    return false;
  }));
  sent = port_.sent();
  EXPECT_EQ(sent.statuses.back().state, ExecutorState::kStopped);
  EXPECT_EQ(sent.trajectories.size(), after_stop) << "nothing of the execution after the stop";
  // Latched: the confirm of a new plan would be refused; a plan is not even made.
  EXPECT_EQ(sent.statuses.back().latch, Latch::kStop);
}

TEST_F(ExecutorOverFakePortOnSim, AStationThatFallsSilentDuringTheTransitStopsTheArm) {
  confirmAndStartTheTransit(1);
  const auto silent = std::chrono::steady_clock::now();
  beating_.store(false);  // the station freezes
  ASSERT_TRUE(port_.waitFor([](const Record& r) { return !r.statuses.empty() && r.statuses.back().latch == Latch::kStationLost; },
                            5s));
  const double noticed = std::chrono::duration<double>(std::chrono::steady_clock::now() - silent).count();
  std::printf("station silent -> latched STATION_LOST after %.0f ms (lease 250 ms)\n", 1000.0 * noticed);
  EXPECT_LT(noticed, 1.0);
  Record sent = port_.sent();
  EXPECT_EQ(sent.statuses.back().latchStation, testing::kTestStation);
  expectEndsAtRestWithinTheLimits(sent.trajectories.back().trajectory);
  EXPECT_EQ(sent.gripperCommands.back().mode, GripperMode::kStop) << "the hand stops where it is (keeps a grip)";
  ASSERT_TRUE(port_.waitFor([](const Record& r) {
    for (const auto& v : r.statuses) {
      if (v.lastRequestId == "1" && v.lastResult == Result::kStopped &&
          v.message.find("the station was lost") != std::string::npos) {
        return true;
      }
    }
    return false;
  }));
  const std::size_t trajectories = port_.sent().trajectories.size();
  // The station comes back: nothing moves without a Resume and a new Confirm.
  beating_.store(true);
  port_.command(CommandAction::kConfirm, "1");
  EXPECT_EQ(port_.sent().statuses.back().latch, Latch::kStationLost);
  EXPECT_EQ(port_.sent().trajectories.size(), trajectories);
}

}  // namespace
}  // namespace pats::executor
