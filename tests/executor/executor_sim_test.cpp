// pats-executor against the simulated robot: pats-sim and pats-executor run as child processes
// on a private loopback domain; this test plays the operator on the pats topics. The mask of
// the object comes from the simulator's ground truth (the same scene and seed loaded here, its
// segmentation rendered from the same camera), the pixel is on the object's front face, the
// snapshot stamp is that of a cloud the executor received.
//
// One scenario (the processes are expensive to start): the cloud preview arrives in the base
// frame; an expired request is rejected and an unknown confirm refused; a grasp
// is proposed, confirmed and stopped during the approach (the arm stands still, status
// STOPPED); the grasp is planned again from there, confirmed, and the simulator's joint states
// and gripper show the object held and lifted away from where it stood; a second grasp while
// holding is refused; the object is placed on a free spot of the table and the camera sees it
// there.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "beating_station.hpp"
#include "pats/common/child_process.hpp"
#include "pats/comms/dds_environment.hpp"
#include "pats/comms/executor_protocol.hpp"
#include "pats/comms/image_conversion.hpp"
#include "pats/comms/message.hpp"
#include "pats/comms/messages.hpp"
#include "pats/comms/participant.hpp"
#include "pats/comms/point_cloud_conversion.hpp"
#include "pats/comms/pose_conversion.hpp"
#include "pats/comms/qos.hpp"
#include "pats/comms/reader.hpp"
#include "pats/comms/time_conversion.hpp"
#include "pats/comms/topic_names.hpp"
#include "pats/comms/writer.hpp"
#include "pats/sim/simulator.hpp"
#include "sim_targets.hpp"

namespace pats::executor {
namespace {

using namespace std::chrono_literals;
using comms::Clock;
using common::ChildProcess;

// Private to this test, outside the operator's pid-chosen 100-199 and the trial's 200-229
// (an OperatorEndToEnd that draws this id would answer this test's commands and vice versa).
constexpr int kDomain = 71;
constexpr const char* kScene = "cabinet1";
constexpr const char* kSeed = "3";
constexpr auto kStartTimeout = 40s;
constexpr auto kPlanTimeout = 30s;
constexpr auto kExecutionTimeout = 45s;
constexpr std::uint8_t kResultNone = pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_NONE_;
constexpr std::uint8_t kResultSucceeded = pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_SUCCEEDED_;
constexpr std::uint8_t kResultStopped = pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_STOPPED_;
constexpr std::uint8_t kResultRejected = pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_REJECTED_;

// Objects tried in this order: the ones nearest the arm's base (y ≈ 0) first. Each is tapped on
// its front face (a top grasp inside the cabinet leaves no room for the wrist under the shelf).
constexpr std::uint64_t kStation = 0x5ea7;

const std::vector<std::string> kCandidates = {"dark_cylinder", "green_cylinder", "rubber_cylinder"};

struct Target {
  std::string name;
  std::vector<std::uint8_t> mask;  // 255 object, 0 elsewhere
  int width = 0;
  int height = 0;
  int u = 0;
  int v = 0;
};

std::string poseFlag(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  const Eigen::Vector3d& t = pose.translation();
  char text[256];
  std::snprintf(text, sizeof text, "%.6f,%.6f,%.6f,%.8f,%.8f,%.8f,%.8f", t.x(), t.y(), t.z(), q.x(),
                q.y(), q.z(), q.w());
  return text;
}

class ExecutorOnSim : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { comms::useLoopbackConfigUnlessUserSet(); }

  void SetUp() override {
    // Ground truth: the same scene, seed and (zero) jitter as the pats-sim child.
    sim::SimulatorOptions options;
    options.seed = 3;
    auto truth = sim::Simulator::loadScene(kScene, options);
    camera_pose_ = truth->cameraInfo().base_from_camera;
    intrinsics_ = truth->cameraInfo().intrinsics;
    if (const auto spot = truth->freeTableSpot(0.08)) table_spot_ = *spot;
    const sim::SegmentationImage labels = truth->renderSegmentation();
    const sim::RgbdFrame frame = truth->renderRgbd();
    for (const auto& name : kCandidates) {
      if (labels.pixelCount(name) < 400) continue;
      Target t;
      t.name = name;
      t.mask = labels.mask(name);
      t.width = labels.width;
      t.height = labels.height;
      const auto tap = testing::frontFacePixel(frame, t.mask, truth->object(name).base_from_object.translation());
      if (!tap) continue;
      t.u = tap->u;
      t.v = tap->v;
      targets_.push_back(std::move(t));
    }
    ASSERT_FALSE(targets_.empty()) << "no candidate object is visible in " << kScene;
  }

  void startProcesses() {
    const std::string domain = std::to_string(kDomain);
    sim_ = std::make_unique<ChildProcess>(std::vector<std::string>{
        PATS_SIM_EXE, "--scene", kScene, "--seed", kSeed, "--jitter", "0", "--jitter-yaw", "0",
        "--domain", domain, "--loopback", "--camera-rate", "5"});
    executor_ = std::make_unique<ChildProcess>(std::vector<std::string>{
        PATS_EXECUTOR_EXE, "--domain", domain, "--loopback", "--robot", "panda", "--seed", "7",
        "--camera-pose", poseFlag(camera_pose_), "--verbose"});
  }

  // The newest status, waiting until `done` holds for it or `timeout` passes.
  template <class Pred>
  std::optional<comms::Message<comms::msg::ExecutorStatus>> statusUntil(Pred done,
                                                                        std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      auto s = status_->take(200ms);
      if (!s) continue;
      if (done(**s)) return s;
    }
    return std::nullopt;
  }

  std::optional<comms::Message<comms::msg::Plan>> planFor(const std::string& id) {
    const auto deadline = std::chrono::steady_clock::now() + kPlanTimeout;
    while (std::chrono::steady_clock::now() < deadline) {
      auto p = plans_->take(200ms);
      if (p && comms::viewString((*p)->request_id_) == id) return p;
    }
    return std::nullopt;
  }

  // A cloud the executor has (the newest one at least a frame old), its stamp.
  comms::msg::Time snapshotStamp() {
    std::optional<comms::msg::Time> stamp;
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (std::chrono::steady_clock::now() < deadline) {
      auto c = clouds_->take(500ms);
      if (!c) continue;
      if (stamp) return *stamp;  // the previous one: surely in the executor's ring by now
      stamp = (*c)->header_.stamp_;
    }
    ADD_FAILURE() << "no camera cloud from pats-sim";
    return stamp.value_or(comms::msg::Time{});
  }

  void sendGrasp(const std::string& id, const Target& t, const comms::msg::Time& snapshot,
                 Clock::time_point expiry) {
    comms::Message<comms::msg::GraspRequest> r;
    comms::setHeader(r->header_, Clock::now(), "");
    r->station_id_ = kStation;
    comms::assignString(r->request_id_, id);
    r->time_to_live_ = comms::toDurationMsg(expiry - Clock::now());
    r->snapshot_stamp_ = snapshot;
    r->pixel_u_ = static_cast<std::uint32_t>(t.u);
    r->pixel_v_ = static_cast<std::uint32_t>(t.v);
    const cv::Mat mask(t.height, t.width, CV_8UC1, const_cast<std::uint8_t*>(t.mask.data()));
    auto image = comms::toImageMsg(mask, comms::encoding::kMono8, Clock::now(), "camera_optical");
    r->mask_ = *image;
    *image = comms::msg::Image{};  // ownership moved into the request
    grasp_writer_->write(*r);
  }

  void sendCommand(const std::string& id, std::uint8_t action) {
    comms::Message<comms::msg::Command> c;
    comms::setHeader(c->header_, Clock::now(), "");
    c->station_id_ = kStation;
    c->command_id_ = ++next_command_;
    comms::assignString(c->request_id_, id);
    c->action_ = action;
    c->time_to_live_ = comms::toDurationMsg(10s);
    command_writer_->write(*c);
  }

  std::vector<double> arm() {
    std::optional<comms::Message<comms::msg::JointState>> last;
    const auto deadline = std::chrono::steady_clock::now() + 3s;
    while (std::chrono::steady_clock::now() < deadline) {
      auto j = joints_->take(100ms);
      if (j) last = std::move(j);
      if (last && !j) break;
    }
    if (!last) return {};
    const auto p = comms::viewSequence((*last)->position_);
    return std::vector<double>(p.begin(), p.begin() + std::min<std::size_t>(7, p.size()));
  }

  std::optional<comms::Message<comms::msg::GripperState>> gripper() {
    std::optional<comms::Message<comms::msg::GripperState>> last;
    const auto deadline = std::chrono::steady_clock::now() + 2s;
    while (std::chrono::steady_clock::now() < deadline) {
      auto g = gripper_->take(300ms);
      if (g) last = std::move(g);
      if (last && !g) break;
    }
    return last;
  }

  static double maxDifference(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size() || a.empty()) return 1e9;
    double m = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
    return m;
  }

  Eigen::Isometry3d camera_pose_ = Eigen::Isometry3d::Identity();
  sim::CameraIntrinsics intrinsics_;
  std::optional<Eigen::Vector3d> table_spot_;
  std::vector<Target> targets_;
  std::unique_ptr<ChildProcess> sim_, executor_;
  std::unique_ptr<comms::Participant> participant_;
  std::unique_ptr<comms::Reader<comms::msg::ExecutorStatus>> status_;
  std::unique_ptr<comms::Reader<comms::msg::Plan>> plans_;
  std::unique_ptr<comms::Reader<comms::msg::PointCloud2>> clouds_;
  std::unique_ptr<comms::Reader<comms::msg::JointState>> joints_;
  std::unique_ptr<comms::Reader<comms::msg::GripperState>> gripper_;
  std::unique_ptr<comms::Writer<comms::msg::GraspRequest>> grasp_writer_;
  std::unique_ptr<comms::Writer<comms::msg::PlaceRequest>> place_writer_;
  std::unique_ptr<comms::Writer<comms::msg::Command>> command_writer_;
  std::unique_ptr<testing::BeatingStation> station_;
  std::uint64_t next_command_ = 0;
};

TEST_F(ExecutorOnSim, RejectsStopsGraspsAndPlacesAnObjectOfTheSimulatedScene) {
  startProcesses();
  participant_ = std::make_unique<comms::Participant>(kDomain);
  const comms::TopicCatalog topics;
  status_ = std::make_unique<comms::Reader<comms::msg::ExecutorStatus>>(*participant_, topics.status(),
                                                                        comms::statusQos());
  plans_ = std::make_unique<comms::Reader<comms::msg::Plan>>(*participant_, topics.plan(), comms::reliableQos());
  clouds_ = std::make_unique<comms::Reader<comms::msg::PointCloud2>>(*participant_, topics.depthPoints(),
                                                                     comms::sensorQos());
  joints_ = std::make_unique<comms::Reader<comms::msg::JointState>>(*participant_, topics.jointStates(),
                                                                    comms::sensorQos());
  gripper_ = std::make_unique<comms::Reader<comms::msg::GripperState>>(*participant_, topics.gripperState(),
                                                                       comms::reliableQos());
  grasp_writer_ = std::make_unique<comms::Writer<comms::msg::GraspRequest>>(
      *participant_, topics.graspRequest(), comms::commandQos());
  place_writer_ = std::make_unique<comms::Writer<comms::msg::PlaceRequest>>(
      *participant_, topics.placeRequest(), comms::commandQos());
  command_writer_ =
      std::make_unique<comms::Writer<comms::msg::Command>>(*participant_, topics.command(), comms::commandQos());
  station_ = std::make_unique<testing::BeatingStation>(*participant_, topics, kStation);

  // The executor says "ready" once it has joint states, a cloud and the camera pose.
  const auto ready = statusUntil(
      [](const comms::msg::ExecutorStatus& s) { return comms::viewString(s.message_) == "ready"; },
      std::chrono::duration_cast<std::chrono::seconds>(kStartTimeout));
  ASSERT_TRUE(ready.has_value()) << "pats-executor never became ready";
  // The operator's 3D view: the decimated cloud (stride 4) in the base frame.
  comms::Reader<comms::msg::PointCloud2> previews(*participant_, topics.cloudPreview(), comms::sensorQos());
  auto preview = previews.take(10s);
  ASSERT_TRUE(preview.has_value()) << "no cloud preview";
  EXPECT_EQ((*preview)->width_, 160U);
  EXPECT_EQ((*preview)->height_, 120U);
  EXPECT_EQ(comms::viewString((*preview)->header_.frame_id_), comms::protocol::kBaseFrame);
  ASSERT_TRUE(grasp_writer_->waitForReaders(1, 10s));
  ASSERT_TRUE(command_writer_->waitForReaders(1, 10s));

  // 1. An expired request: a rejection with its code, nothing planned.
  const comms::msg::Time snapshot = snapshotStamp();
  sendGrasp("1", targets_.front(), snapshot, Clock::now() - 1s);
  auto expired = planFor("1");
  ASSERT_TRUE(expired.has_value()) << "no answer to an expired request";
  EXPECT_FALSE((*expired)->accepted_);
  EXPECT_EQ((*expired)->reject_code_, pats_msgs_msg_dds__Plan_Constants_REJECT_EXPIRED_);
  EXPECT_FALSE(comms::viewString((*expired)->reason_).empty());
  // The request ends with a status naming it (the Plan comes first; wait for the status, or it
  // could overwrite the next one in this keep-last-1 reader).
  ASSERT_TRUE(statusUntil(
                  [](const comms::msg::ExecutorStatus& s) {
                    return comms::viewString(s.last_request_id_) == "1" && s.last_result_ == kResultRejected;
                  },
                  10s)
                  .has_value());
  // A confirm of a request the executor does not know is refused.
  sendCommand("99", pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_);
  auto unknown = statusUntil(
      [](const comms::msg::ExecutorStatus& s) { return comms::viewString(s.last_request_id_) == "99"; }, 10s);
  ASSERT_TRUE(unknown.has_value());
  EXPECT_EQ((*unknown)->last_result_, kResultRejected);

  // 2. A grasp proposal for the first candidate that plans.
  std::uint64_t next_id = 2;
  const Target* target = nullptr;
  std::string id;
  for (const auto& t : targets_) {
    id = std::to_string(next_id++);
    sendGrasp(id, t, snapshotStamp(), Clock::now() + 60s);
    auto plan = planFor(id);
    ASSERT_TRUE(plan.has_value()) << "no plan for " << t.name;
    std::printf("grasp of %s: %s %s\n", t.name.c_str(), (*plan)->accepted_ ? "proposed" : "rejected:",
                std::string(comms::viewString((*plan)->reason_)).c_str());
    if (!(*plan)->accepted_) continue;
    EXPECT_EQ(comms::viewString((*plan)->header_.frame_id_), comms::protocol::kBaseFrame);
    EXPECT_GT((*plan)->trajectory_.points_._length, 1U);
    EXPECT_GT((*plan)->width_, 0.0);
    EXPECT_LE((*plan)->width_, 0.08);
    target = &t;
    break;
  }
  ASSERT_NE(target, nullptr) << "no candidate object could be planned";

  // 3. Confirm, then stop during the approach: the arm must stand still, status STOPPED.
  sendCommand(id, pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_);
  auto moving = statusUntil(
      [&](const comms::msg::ExecutorStatus& s) {
        return comms::viewString(s.current_request_id_) == id && s.progress_ > 0.05F;
      },
      20s);
  ASSERT_TRUE(moving.has_value()) << "the confirmed grasp did not start moving";
  sendCommand(id, pats_msgs_msg_dds__Command_Constants_ACTION_STOP_);
  auto stopped = statusUntil(
      [&](const comms::msg::ExecutorStatus& s) {
        return comms::viewString(s.last_request_id_) == id && s.last_result_ != kResultNone;
      },
      10s);
  ASSERT_TRUE(stopped.has_value());
  EXPECT_EQ((*stopped)->last_result_, kResultStopped) << comms::viewString((*stopped)->message_);
  const auto after_stop = arm();
  std::this_thread::sleep_for(1s);
  EXPECT_LT(maxDifference(after_stop, arm()), 0.01) << "the arm kept moving after STOP";

  // The STOP latched the executor: planning again needs a deliberate RESUME first.
  EXPECT_EQ((*stopped)->latch_, pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_STOP_);
  EXPECT_EQ((*stopped)->latch_station_id_, kStation);
  sendCommand("", pats_msgs_msg_dds__Command_Constants_ACTION_RESUME_);
  ASSERT_TRUE(statusUntil(
                  [](const comms::msg::ExecutorStatus& s) {
                    return s.latch_ == pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_NONE_;
                  },
                  10s)
                  .has_value());

  // 4. Plan again from where the arm stopped, confirm, and let it run to the end.
  id = std::to_string(next_id++);
  sendGrasp(id, *target, snapshotStamp(), Clock::now() + 60s);
  auto plan = planFor(id);
  ASSERT_TRUE(plan.has_value());
  ASSERT_TRUE((*plan)->accepted_) << "re-plan after the stop: " << comms::viewString((*plan)->reason_);
  const Eigen::Vector3d grasp_point = comms::toEigen((*plan)->pose_.position_);
  sendCommand(id, pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_);
  auto done = statusUntil(
      [&](const comms::msg::ExecutorStatus& s) {
        return comms::viewString(s.last_request_id_) == id && s.last_result_ != kResultNone;
      },
      std::chrono::duration_cast<std::chrono::seconds>(kExecutionTimeout));
  ASSERT_TRUE(done.has_value()) << "the grasp did not finish";
  EXPECT_EQ((*done)->last_result_, kResultSucceeded) << comms::viewString((*done)->message_);
  EXPECT_TRUE((*done)->holding_);
  EXPECT_EQ(comms::viewString((*done)->phase_), comms::protocol::kHoldingPhase);

  // The simulator agrees: the hand is closed on something and the object left its place
  // (the mask's pixels now show what was behind it, farther from the camera).
  const auto hand = gripper();
  ASSERT_TRUE(hand.has_value());
  EXPECT_TRUE((*hand)->grasped_);
  EXPECT_GT((*hand)->width_, 0.005);
  EXPECT_LT((*hand)->width_, 0.079);
  auto cloud_msg = clouds_->take(5s);
  ASSERT_TRUE(cloud_msg.has_value());
  const comms::OrganizedCloud cloud = comms::fromPointCloud2(**cloud_msg);
  const Eigen::Vector3d camera_origin = camera_pose_.translation();
  const double grasp_range = (grasp_point - camera_origin).norm();
  std::size_t object_pixels = 0, still_there = 0;
  for (std::size_t i = 0; i < target->mask.size(); ++i) {
    if (target->mask[i] == 0) continue;
    ++object_pixels;
    const Eigen::Vector3f p(cloud.xyz[3 * i], cloud.xyz[3 * i + 1], cloud.xyz[3 * i + 2]);
    if (p.allFinite() && std::abs(p.cast<double>().norm() - grasp_range) < 0.05) ++still_there;
  }
  EXPECT_LT(static_cast<double>(still_there), 0.3 * static_cast<double>(object_pixels))
      << target->name << " still seen where it stood";

  const std::string grasp_id = id;

  // 5. A grasp while holding: refused with a reason.
  id = std::to_string(next_id++);
  sendGrasp(id, *target, snapshotStamp(), Clock::now() + 60s);
  auto busy = planFor(id);
  ASSERT_TRUE(busy.has_value());
  EXPECT_FALSE((*busy)->accepted_);
  EXPECT_EQ((*busy)->reject_code_, pats_msgs_msg_dds__Plan_Constants_REJECT_HAND_FULL_);

  // 6. Place it on a free spot of the table (tapped in the camera image), and let go.
  ASSERT_TRUE(table_spot_.has_value());
  ASSERT_TRUE(place_writer_->waitForReaders(1, 10s));
  const Eigen::Vector3d spot_camera = camera_pose_.inverse() * *table_spot_;
  const int tap_u = static_cast<int>(std::lround(intrinsics_.cx + intrinsics_.fx * spot_camera.x() / spot_camera.z()));
  const int tap_v = static_cast<int>(std::lround(intrinsics_.cy + intrinsics_.fy * spot_camera.y() / spot_camera.z()));
  id = std::to_string(next_id++);
  {
    comms::Message<comms::msg::PlaceRequest> r;
    comms::setHeader(r->header_, Clock::now(), "");
    comms::assignString(r->request_id_, id);
    comms::assignString(r->grasp_request_id_, grasp_id);
    r->station_id_ = kStation;
    r->time_to_live_ = comms::toDurationMsg(60s);
    r->snapshot_stamp_ = snapshotStamp();
    r->pixel_u_ = static_cast<std::uint32_t>(tap_u);
    r->pixel_v_ = static_cast<std::uint32_t>(tap_v);
    place_writer_->write(*r);
  }
  auto place = planFor(id);
  ASSERT_TRUE(place.has_value());
  ASSERT_TRUE((*place)->accepted_) << "place: " << comms::viewString((*place)->reason_);
  EXPECT_EQ((*place)->kind_, pats_msgs_msg_dds__Plan_Constants_KIND_PLACE_);
  sendCommand(id, pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_);
  auto placed = statusUntil(
      [&](const comms::msg::ExecutorStatus& s) {
        return comms::viewString(s.last_request_id_) == id && s.last_result_ != kResultNone;
      },
      std::chrono::duration_cast<std::chrono::seconds>(kExecutionTimeout));
  ASSERT_TRUE(placed.has_value()) << "the place did not finish";
  EXPECT_EQ((*placed)->last_result_, kResultSucceeded) << comms::viewString((*placed)->message_);
  EXPECT_FALSE((*placed)->holding_);
  EXPECT_EQ(comms::viewString((*placed)->phase_), comms::protocol::kDonePhase);
  const auto released = gripper();
  ASSERT_TRUE(released.has_value());
  EXPECT_FALSE((*released)->grasped_);
  // The simulator shows the object standing where the operator tapped: the surface under the
  // tap is now well above the table top.
  auto after = clouds_->take(5s);
  ASSERT_TRUE(after.has_value());
  const comms::OrganizedCloud now = comms::fromPointCloud2(**after);
  const std::size_t at = static_cast<std::size_t>(tap_v) * now.width + static_cast<std::size_t>(tap_u);
  const Eigen::Vector3d seen = camera_pose_ * Eigen::Vector3d(now.xyz[3 * at], now.xyz[3 * at + 1], now.xyz[3 * at + 2]);
  EXPECT_TRUE(seen.allFinite());
  EXPECT_GT(seen.z(), table_spot_->z() + 0.03) << target->name << " is not on the tapped spot";

  executor_.reset();
  sim_.reset();
}

}  // namespace
}  // namespace pats::executor
