// pats-sim's driver contract over loopback DDS with real physics: the driver status of accepted
// and refused trajectories (a refused one changes nothing), a stream of chunks stamped on the
// wall clock followed without a setpoint jump, coming to rest at the end of the last tail, and
// the measured grip force on the gripper state.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <mutex>
#include <thread>

#include "motion_chunks.hpp"
#include "pats/comms/dds_environment.hpp"
#include "pats/comms/message.hpp"
#include "pats/comms/messages.hpp"
#include "pats/comms/qos.hpp"
#include "pats/comms/reader.hpp"
#include "pats/comms/time_conversion.hpp"
#include "pats/comms/writer.hpp"
#include "pats/sim/joint_log.hpp"
#include "pats/sim/resource_locator.hpp"
#include "scene_ik.hpp"
#include "sim_driver.hpp"

namespace pats::sim {
namespace {

using namespace std::chrono_literals;
using comms::Clock;
using comms::msg::DriverStatus;
constexpr dds_domainid_t kStatusDomain = 94;  // one private domain per case (CTest runs them
constexpr dds_domainid_t kStreamDomain = 95;  // in parallel)
constexpr dds_domainid_t kGripDomain = 96;
constexpr auto kMatchTimeout = 10s;
constexpr auto kStatusTimeout = 10s;
constexpr auto kMotionDeadline = 60s;  // generous: the machine may be loaded
const std::vector<double> kGoal = {2.05, 0.7, 0.2, -1.4, 0.2, 2.2, 1.2};

std::vector<double> armPositions(const Simulator& sim) {
  auto q = sim.jointState().positions;
  q.resize(kArmJointCount);
  return q;
}

// The first driver status for which `accept` holds, within `timeout`.
std::optional<comms::Message<DriverStatus>> waitForStatus(
    comms::Reader<DriverStatus>& reader, const std::function<bool(const DriverStatus&)>& accept,
    std::chrono::nanoseconds timeout = kStatusTimeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    auto status = reader.take(100ms);
    if (status && accept(**status)) return status;
  }
  return std::nullopt;
}

bool sameStamp(const comms::msg::Time& a, const comms::msg::Time& b) {
  return a.sec_ == b.sec_ && a.nanosec_ == b.nanosec_;
}

comms::Message<comms::msg::JointTrajectory> toMessage(const JointTrajectory& trajectory,
                                                      Clock::time_point stamp) {
  comms::Message<comms::msg::JointTrajectory> message;
  comms::setHeader(message->header_, stamp, "base");
  comms::assignStrings(message->joint_names_, trajectory.joint_names);
  comms::allocateStructSequence(message->points_, trajectory.points.size());
  for (std::size_t i = 0; i < trajectory.points.size(); ++i) {
    const auto& point = trajectory.points[i];
    auto& out = message->points_._buffer[i];
    comms::assignSequence(out.positions_, std::span<const double>(point.positions));
    comms::assignSequence(out.velocities_, std::span<const double>(point.velocities));
    comms::assignSequence(out.accelerations_, std::span<const double>(point.accelerations));
    out.time_from_start_ =
        comms::toDurationMsg(std::chrono::duration_cast<std::chrono::nanoseconds>(
            std::chrono::duration<double>(point.time_from_start)));
  }
  return message;
}

// The driver on its own physics thread, a client on the same domain, every step recorded.
struct Rig {
  std::unique_ptr<Simulator> sim = Simulator::loadScene("cabinet1");
  std::mutex samples_mutex;
  std::vector<StepSample> samples;  // guarded by samples_mutex
  comms::Participant robot;
  comms::Participant client;
  comms::TopicCatalog topics;
  std::unique_ptr<SimDriver> driver;
  comms::Writer<comms::msg::JointTrajectory> arm;
  comms::Reader<DriverStatus> status;
  std::thread physics;

  explicit Rig(dds_domainid_t domain)
      : robot(domain),
        client(domain),
        arm(client, topics.armTrajectory(), comms::reliableQos()),
        status(client, topics.driverStatus(), comms::latchedQos()) {
    sim->setStepObserver([this](const StepSample& s) {
      std::lock_guard<std::mutex> lock(samples_mutex);
      samples.push_back(s);
    });
    SimDriverOptions options;
    options.camera_rate_hz = 1.0;
    options.publish_cloud = false;
    driver = std::make_unique<SimDriver>(*sim, robot, topics, options);
    physics = std::thread([this] { driver->run(); });
  }
  ~Rig() {
    driver->requestStop();
    physics.join();
    sim->setStepObserver(nullptr);
  }
  std::vector<StepSample> recorded() {
    std::lock_guard<std::mutex> lock(samples_mutex);
    return samples;
  }
};

// Largest |Δv| / (a_max · Δt) of the commanded setpoint over consecutive steps.
double velocityStepRatio(const std::vector<StepSample>& samples, const JointLimits& limits) {
  double worst = 0.0;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const double dt = samples[i].sim_time_s - samples[i - 1].sim_time_s;
    for (std::size_t j = 0; j < kArmJointCount; ++j) {
      const double dv = samples[i].commanded_velocity[j] - samples[i - 1].commanded_velocity[j];
      worst = std::max(worst, std::abs(dv) / (limits.max_acceleration[j] * dt));
    }
  }
  return worst;
}

TEST(SimDriverContract, ARefusedTrajectoryIsReportedOnTheDriverStatusAndTheFollowedOneGoesOn) {
  comms::useLoopbackConfigUnlessUserSet();
  Rig rig(kStatusDomain);
  ASSERT_TRUE(rig.arm.waitForReaders(1, kMatchTimeout));
  // The latched status from the start: nothing received, holding.
  auto initial = waitForStatus(rig.status, [](const DriverStatus& s) {
    return comms::isZero(s.trajectory_stamp_) && !s.executing_;
  });
  ASSERT_TRUE(initial.has_value());

  // A 3 s smooth move, all of it in one trajectory.
  const test::QuinticMotion motion(armPositions(*rig.sim), kGoal, 3.0);
  const auto names = rig.sim->armJointNames();
  const auto& limits = rig.sim->armLimits();
  const auto move = test::chunkOf(motion, names, 0.0, 3.0, limits.max_acceleration);
  const auto sent = toMessage(move, Clock::now());
  rig.arm.write(*sent);
  auto accepted = waitForStatus(rig.status, [&](const DriverStatus& s) {
    return sameStamp(s.trajectory_stamp_, sent->header_.stamp_);
  });
  ASSERT_TRUE(accepted.has_value());
  EXPECT_TRUE((*accepted)->trajectory_accepted_);
  EXPECT_EQ(comms::viewString((*accepted)->reason_), "");
  EXPECT_TRUE((*accepted)->executing_);

  // Refused: a point's velocity above the limits file, a stamp 2 s old, one 1 s ahead.
  struct Case {
    const char* what;
    Clock::duration offset;
    const char* reason;
  };
  // Each a chunk of the same motion from where it is now (so only the fault refuses it).
  const auto move_start = comms::toTimePoint(sent->header_.stamp_);
  const auto chunkNow = [&](Clock::time_point now) {
    const double elapsed = std::chrono::duration<double>(now - move_start).count();
    return test::chunkOf(motion, names, elapsed, 0.3, limits.max_acceleration);
  };
  const std::vector<Case> cases = {
      {"velocity above the limit", 0s, "point 5: panda_joint1 velocity"},
      {"old stamp", -2s, "2.000 s old"},
      {"stamp ahead", 1s, "1.000 s ahead"},
  };
  for (const auto& c : cases) {
    const auto now = Clock::now();
    auto chunk = chunkNow(now);
    if (c.offset == 0s) chunk.points[5].velocities[0] = 1.2 * limits.max_velocity[0];
    const auto refused = toMessage(chunk, now + c.offset);
    rig.arm.write(*refused);
    auto status = waitForStatus(rig.status, [&](const DriverStatus& s) {
      return sameStamp(s.trajectory_stamp_, refused->header_.stamp_);
    });
    ASSERT_TRUE(status.has_value()) << c.what;
    EXPECT_FALSE((*status)->trajectory_accepted_) << c.what;
    const std::string reason(comms::viewString((*status)->reason_));
    EXPECT_NE(reason.find(c.reason), std::string::npos) << c.what << ": " << reason;
    EXPECT_TRUE((*status)->executing_) << c.what;
  }

  // The first trajectory goes on to its goal; the status says when it stops executing.
  auto done = waitForStatus(
      rig.status, [](const DriverStatus& s) { return !s.executing_; }, kMotionDeadline);
  ASSERT_TRUE(done.has_value());
  EXPECT_EQ(comms::viewString((*done)->fault_), "");
  const auto reached = armPositions(*rig.sim);
  for (std::size_t j = 0; j < kArmJointCount; ++j)
    EXPECT_NEAR(reached[j], kGoal[j], 0.01) << names[j];
  EXPECT_EQ(rig.sim->trajectoryResult().status, TrajectoryStatus::kSucceeded);
  EXPECT_EQ(rig.sim->trajectoryResult().trajectories, 1U);
  // The refusals did not disturb the setpoint.
  EXPECT_LT(velocityStepRatio(rig.recorded(), limits), 1.0);
}

TEST(SimDriverContract, ChunksStampedOnTheWallClockAreFollowedWithoutAJumpAndEndAtRest) {
  comms::useLoopbackConfigUnlessUserSet();
  Rig rig(kStreamDomain);
  ASSERT_TRUE(rig.arm.waitForReaders(1, kMatchTimeout));
  ASSERT_TRUE(waitForStatus(rig.status, [](const DriverStatus&) { return true; }).has_value());
  const test::QuinticMotion motion(armPositions(*rig.sim), kGoal, 2.0);
  const auto names = rig.sim->armJointNames();
  const auto& limits = rig.sim->armLimits();
  // Ten chunks (the first second of the motion), one every 100 ms of wall time, each stamped
  // with its start; then nothing: the arm stops at the end of the tenth chunk's tail.
  constexpr int kChunks = 10;
  const auto first = Clock::now() + 50ms;
  Clock::time_point last_stamp;
  for (int k = 0; k < kChunks; ++k) {
    last_stamp = first + k * 100ms;
    std::this_thread::sleep_until(last_stamp);  // the stream's own pace (test input)
    rig.arm.write(*toMessage(test::chunkOf(motion, names, 0.1 * k, 0.3, limits.max_acceleration),
                             last_stamp));
  }
  auto done = waitForStatus(
      rig.status,
      [&](const DriverStatus& s) {
        return !s.executing_ && sameStamp(s.trajectory_stamp_, comms::toTimeMsg(last_stamp));
      },
      kMotionDeadline);
  ASSERT_TRUE(done.has_value());
  EXPECT_TRUE((*done)->trajectory_accepted_) << comms::viewString((*done)->reason_);
  EXPECT_EQ(rig.sim->trajectoryResult().status, TrajectoryStatus::kSucceeded)
      << rig.sim->trajectoryResult().message;
  EXPECT_EQ(rig.sim->trajectoryResult().trajectories, static_cast<std::size_t>(kChunks));
  // Let it hold for a second of simulated time, then judge the record.
  const double held_from = rig.sim->time();
  const auto hold_deadline = std::chrono::steady_clock::now() + kMotionDeadline;
  while (rig.sim->time() < held_from + 1.0 && std::chrono::steady_clock::now() < hold_deadline) {
    std::this_thread::sleep_for(10ms);  // polling the condition, not a wait before an assertion
  }
  const auto samples = rig.recorded();
  ASSERT_GT(samples.size(), 500U);
  const double ratio = velocityStepRatio(samples, limits);
  // Where the setpoint stopped changing: the end of the last tail.
  const auto& final_command = samples.back().commanded;
  double tail_end = samples.front().sim_time_s;
  for (const auto& s : samples) {
    if (s.commanded != final_command) tail_end = s.sim_time_s;
  }
  JointLog log;
  log.joint_names = names;
  for (const auto& s : samples) {
    log.rows.push_back({s.sim_time_s,
                        s.sim_time_s,
                        {s.commanded.begin(), s.commanded.end()},
                        {s.measured.begin(), s.measured.end()}});
  }
  const auto rested = lastMotionWallTime(log, 1e-3);
  ASSERT_TRUE(rested.has_value());
  double moved = 0.0;
  for (std::size_t j = 0; j < kArmJointCount; ++j) {
    moved = std::max(moved, std::abs(samples.back().measured[j] - samples.front().measured[j]));
  }
  std::printf(
      "stream over DDS: |dv|/(a_max dt) %.3f; moved %.3f rad; at rest (1 mrad) %.3f s "
      "after the setpoint stopped\n",
      ratio, moved, *rested - tail_end);
  EXPECT_LT(ratio, 1.0);
  EXPECT_GT(moved, 0.3);
  EXPECT_LE(*rested, tail_end);
}

// The grip force on /gripper/state: the grasp's squeeze while the hand holds an object, about
// nothing once it has opened again.
TEST(SimDriverContract, TheGripperStateReportsTheMeasuredGripForce) {
  comms::useLoopbackConfigUnlessUserSet();
  Rig rig(kGripDomain);
  comms::Reader<comms::msg::GripperState> gripper(rig.client, rig.topics.gripperState(),
                                                  comms::reliableQos());
  comms::Writer<comms::msg::GripperCommand> commands(rig.client, rig.topics.gripperCommand(),
                                                     comms::commandQos());
  ASSERT_TRUE(commands.waitForReaders(1, kMatchTimeout));
  ASSERT_TRUE(gripper.waitForWriters(1, kMatchTimeout));
  // The open hand around a cylinder on the table, as Grasp.AClosedHandOnAnObjectLiftsIt sets
  // it up (arm and object placed, not commanded).
  constexpr const char* kObject = "green_cylinder";
  constexpr double kTableTop = 0.02;
  constexpr double kGraspDepth = 0.035;
  constexpr double kForce = 40.0;
  const Eigen::Vector3d spot(0.45, 0.56, kTableTop);
  const test::SceneIk ik(scenePath("cabinet1"));
  const auto object = rig.sim->object(kObject);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = spot + Eigen::Vector3d(0, 0, object.half_extents.z() + 0.001);
  rig.sim->setObjectPose(kObject, pose);
  const Eigen::Vector3d grasp =
      spot + Eigen::Vector3d(0, 0, 2.0 * object.half_extents.z() - kGraspDepth);
  const auto q = ik.solve(test::SceneIk::topDown(grasp), {1.0, 0.3, 0.0, -2.0, 0.0, 2.3, 0.785});
  ASSERT_TRUE(q.has_value());
  rig.sim->resetArm(*q);

  const auto command = [&](const std::string& id, std::uint8_t mode) {
    comms::Message<comms::msg::GripperCommand> message;
    comms::assignString(message->request_id_, id);
    message->mode_ = mode;
    message->width_ = kGripperMaxWidth;
    message->speed_ = kGripperDefaultSpeed;
    message->force_ = kForce;
    message->expiry_ = comms::toTimeMsg(Clock::now() + 10s);
    comms::setHeader(message->header_, Clock::now(), "");
    commands.write(*message);
  };
  // The state that reports `id`'s final result.
  const auto finished =
      [&](const std::string& id) -> std::optional<comms::Message<comms::msg::GripperState>> {
    const auto deadline = std::chrono::steady_clock::now() + kMotionDeadline;
    while (std::chrono::steady_clock::now() < deadline) {
      auto state = gripper.take(100ms);
      if (state && comms::viewString((*state)->last_request_id_) == id &&
          (*state)->last_result_ != pats_msgs_msg_dds__GripperState_Constants_RESULT_NONE_) {
        return state;
      }
    }
    return std::nullopt;
  };
  command("open", pats_msgs_msg_dds__GripperCommand_Constants_MODE_MOVE_);
  auto open = finished("open");
  ASSERT_TRUE(open.has_value());
  command("grasp", pats_msgs_msg_dds__GripperCommand_Constants_MODE_GRASP_);
  auto held = finished("grasp");
  ASSERT_TRUE(held.has_value());
  EXPECT_EQ((*held)->last_result_, pats_msgs_msg_dds__GripperState_Constants_RESULT_SUCCEEDED_);
  EXPECT_TRUE((*held)->grasped_);
  command("release", pats_msgs_msg_dds__GripperCommand_Constants_MODE_MOVE_);
  auto released = finished("release");
  ASSERT_TRUE(released.has_value());
  std::printf("grip force on /gripper/state: open %.3f N, holding %.2f N, released %.3f N\n",
              (*open)->force_, (*held)->force_, (*released)->force_);
  EXPECT_LT((*open)->force_, 0.5);
  EXPECT_GT((*held)->force_, 0.5 * kForce);
  EXPECT_LT((*released)->force_, 0.5);
}

}  // namespace
}  // namespace pats::sim
