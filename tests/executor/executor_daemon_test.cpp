// pats-executor as a child process with the test as its driver and operator (no simulator):
// the camera pose comes from /tf_static (no --camera-pose), the preview cloud is the camera cloud
// decimated by 4 and moved into the base frame with that pose, and bad input — a malformed
// cloud, an all-NaN cloud, masks of the wrong size or encoding, an unknown snapshot, an unknown
// cancel — is answered with reasons while the daemon keeps running; SIGTERM ends it with 0.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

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

namespace pats::executor {
namespace {

using namespace std::chrono_literals;
using comms::Clock;
using common::ChildProcess;

constexpr std::uint64_t kStation = 0x5ea7;
constexpr int kDomain = 72;  // private to this test, outside the operator's 100-199 and the trial's 200-229
constexpr std::uint32_t kW = 64;
constexpr std::uint32_t kH = 48;
constexpr const char* kCameraFrame = "camera_color_optical_frame";

// A tilted camera 1 m above the base, looking forward and down.
Eigen::Isometry3d cameraPose() {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(-0.5, 0.1, 1.0);
  pose.linear() = (Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(-2.2, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  return pose;
}

std::vector<float> planeCloud(float depth) {
  std::vector<float> xyz;
  for (std::uint32_t v = 0; v < kH; ++v) {
    for (std::uint32_t u = 0; u < kW; ++u) {
      xyz.insert(xyz.end(), {0.01F * static_cast<float>(u) - 0.3F, 0.01F * static_cast<float>(v) - 0.2F, depth});
    }
  }
  return xyz;
}

class ExecutorDaemon : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { comms::useLoopbackConfigUnlessUserSet(); }

  void SetUp() override {
    participant_ = std::make_unique<comms::Participant>(kDomain);
    status_ = std::make_unique<comms::Reader<comms::msg::ExecutorStatus>>(*participant_, topics_.status(),
                                                                          comms::statusQos());
    plans_ = std::make_unique<comms::Reader<comms::msg::Plan>>(*participant_, topics_.plan(), comms::reliableQos());
    previews_ = std::make_unique<comms::Reader<comms::msg::PointCloud2>>(*participant_, topics_.cloudPreview(),
                                                                         comms::sensorQos());
    tf_ = std::make_unique<comms::Writer<comms::msg::TFMessage>>(*participant_, topics_.tfStatic(),
                                                                 comms::latchedQos());
    clouds_ = std::make_unique<comms::Writer<comms::msg::PointCloud2>>(*participant_, topics_.depthPoints(),
                                                                       comms::sensorQos());
    joints_ = std::make_unique<comms::Writer<comms::msg::JointState>>(*participant_, topics_.jointStates(),
                                                                      comms::sensorQos());
    grasps_ = std::make_unique<comms::Writer<comms::msg::GraspRequest>>(*participant_, topics_.graspRequest(),
                                                                        comms::commandQos());
    commands_ = std::make_unique<comms::Writer<comms::msg::Command>>(*participant_, topics_.command(),
                                                                     comms::commandQos());
    publishTf();
    executor_ = std::make_unique<ChildProcess>(std::vector<std::string>{
        PATS_EXECUTOR_EXE, "--domain", std::to_string(kDomain), "--loopback", "--robot", "panda"});
    driver_ = std::thread([this] {
      // Joint states at 50 Hz: the Panda at its SRDF "ready" pose.
      const std::vector<std::string> names = {"panda_joint1", "panda_joint2", "panda_joint3", "panda_joint4",
                                              "panda_joint5", "panda_joint6", "panda_joint7"};
      const std::vector<double> q = {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785};
      while (running_.load()) {
        comms::Message<comms::msg::JointState> js;
        comms::setHeader(js->header_, Clock::now(), "");
        comms::assignStrings(js->name_, names);
        comms::assignSequence(js->position_, std::span<const double>(q));
        joints_->write(*js);
        std::this_thread::sleep_for(20ms);
      }
    });
  }

  void TearDown() override {
    running_.store(false);
    driver_.join();
    executor_.reset();
  }

  void publishTf() {
    comms::Message<comms::msg::TFMessage> tf;
    comms::allocateStructSequence(tf->transforms_, 1);
    auto& t = tf->transforms_._buffer[0];
    comms::setHeader(t.header_, Clock::now(), comms::protocol::kBaseFrame);
    comms::assignString(t.child_frame_id_, kCameraFrame);
    t.transform_ = comms::toTransformMsg(cameraPose());
    tf_->write(*tf);
  }

  // Publishes a cloud and returns its stamp.
  comms::msg::Time publishCloud(const std::vector<float>& xyz) {
    const auto stamp = Clock::now();
    const comms::CloudView view{kW, kH, xyz, {}};
    auto message = comms::toPointCloud2(view, stamp, kCameraFrame);
    clouds_->write(*message);
    return message->header_.stamp_;
  }

  void sendGrasp(const std::string& id, const comms::msg::Time& snapshot, const cv::Mat& mask,
                 std::string_view encoding, std::uint32_t u, std::uint32_t v) {
    comms::Message<comms::msg::GraspRequest> r;
    comms::setHeader(r->header_, Clock::now(), "");
    r->station_id_ = kStation;
    comms::assignString(r->request_id_, id);
    r->time_to_live_ = comms::toDurationMsg(30s);
    r->snapshot_stamp_ = snapshot;
    r->pixel_u_ = u;
    r->pixel_v_ = v;
    auto image = comms::toImageMsg(mask, encoding, Clock::now(), kCameraFrame);
    r->mask_ = *image;
    *image = comms::msg::Image{};  // ownership moved into the request
    grasps_->write(*r);
  }

  // The plan answering `id`. Answers come in any order (a malformed request is answered where
  // it is read, before the requests waiting to be planned): the others are kept for later calls.
  std::optional<comms::Message<comms::msg::Plan>> planFor(const std::string& id) {
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (true) {
      if (auto kept = other_plans_.find(id); kept != other_plans_.end()) {
        auto p = std::move(kept->second);
        other_plans_.erase(kept);
        return p;
      }
      if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
      if (auto p = plans_->take(200ms)) {
        other_plans_.emplace(std::string(comms::viewString((*p)->request_id_)), std::move(*p));
      }
    }
  }
  std::map<std::string, comms::Message<comms::msg::Plan>> other_plans_;

  comms::TopicCatalog topics_;
  std::unique_ptr<comms::Participant> participant_;
  std::unique_ptr<comms::Reader<comms::msg::ExecutorStatus>> status_;
  std::unique_ptr<comms::Reader<comms::msg::Plan>> plans_;
  std::unique_ptr<comms::Reader<comms::msg::PointCloud2>> previews_;
  std::unique_ptr<comms::Writer<comms::msg::TFMessage>> tf_;
  std::unique_ptr<comms::Writer<comms::msg::PointCloud2>> clouds_;
  std::unique_ptr<comms::Writer<comms::msg::JointState>> joints_;
  std::unique_ptr<comms::Writer<comms::msg::GraspRequest>> grasps_;
  std::unique_ptr<comms::Writer<comms::msg::Command>> commands_;
  std::unique_ptr<ChildProcess> executor_;
  std::atomic<bool> running_{true};
  std::thread driver_;
};

TEST_F(ExecutorDaemon, TakesTheCameraPoseFromTfStaticAndAnswersBadInputWithReasons) {
  ASSERT_TRUE(grasps_->waitForReaders(1, 20s)) << "pats-executor did not come up";
  ASSERT_TRUE(clouds_->waitForReaders(1, 10s));
  ASSERT_TRUE(commands_->waitForReaders(1, 10s));

  // A malformed cloud (data shorter than width × height points) is dropped, not fatal.
  {
    const std::vector<float> xyz = planeCloud(1.0F);
    auto bad = comms::toPointCloud2(comms::CloudView{kW, kH, xyz, {}}, Clock::now(), kCameraFrame);
    bad->data_._length /= 2;
    clouds_->write(*bad);
    bad->data_._length *= 2;  // the message frees its full buffer
  }

  // A plane 1.2 m in front of the camera: the preview is it, decimated by 4, in the base frame.
  const std::vector<float> plane = planeCloud(1.2F);
  std::optional<comms::Message<comms::msg::PointCloud2>> preview;
  comms::msg::Time plane_stamp{};
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (!preview && std::chrono::steady_clock::now() < deadline) {
    plane_stamp = publishCloud(plane);
    preview = previews_->take(500ms);
  }
  ASSERT_TRUE(preview.has_value()) << "no cloud preview (is the /tf_static camera pose used?)";
  EXPECT_EQ(comms::viewString((*preview)->header_.frame_id_), comms::protocol::kBaseFrame);
  const comms::OrganizedCloud p = comms::fromPointCloud2(**preview);
  ASSERT_EQ(p.width, kW / 4);
  ASSERT_EQ(p.height, kH / 4);
  for (const auto& [row, col] : {std::pair{0U, 0U}, std::pair{5U, 7U}, std::pair{11U, 15U}}) {
    const std::size_t src = (4 * row) * kW + 4 * col;
    const Eigen::Vector3d camera_point(plane[3 * src], plane[3 * src + 1], plane[3 * src + 2]);
    const Eigen::Vector3d expected = cameraPose() * camera_point;
    const std::size_t dst = row * p.width + col;
    const Eigen::Vector3d got(p.xyz[3 * dst], p.xyz[3 * dst + 1], p.xyz[3 * dst + 2]);
    EXPECT_LT((got - expected).norm(), 1e-4) << "preview point " << row << "," << col;
  }

  // The executor says "ready" once it has a cloud, the camera pose and the arm's joint states;
  // a request before that is (rightly) refused for the missing joint states on a loaded host.
  bool ready = false;
  const auto ready_deadline = std::chrono::steady_clock::now() + 20s;
  while (!ready && std::chrono::steady_clock::now() < ready_deadline) {
    auto s = status_->take(200ms);
    ready = s && comms::viewString((*s)->message_) == "ready";
  }
  ASSERT_TRUE(ready) << "the executor never said ready";

  cv::Mat mask(static_cast<int>(kH), static_cast<int>(kW), CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(20, 15, 20, 15)).setTo(255);

  // An unknown snapshot.
  comms::msg::Time unknown = plane_stamp;
  unknown.sec_ -= 100;
  sendGrasp("11", unknown, mask, comms::encoding::kMono8, 30, 20);
  // A mask of the wrong size.
  const cv::Mat small(10, 10, CV_8UC1, cv::Scalar(255));
  sendGrasp("12", plane_stamp, small, comms::encoding::kMono8, 5, 5);
  // A mask that is not mono8.
  cv::Mat colour(static_cast<int>(kH), static_cast<int>(kW), CV_8UC3, cv::Scalar(255, 255, 255));
  sendGrasp("13", plane_stamp, colour, comms::encoding::kRgb8, 30, 20);
  // A cloud without a single valid point.
  const std::vector<float> nan_cloud(3 * kW * kH, std::nanf(""));
  const comms::msg::Time nan_stamp = publishCloud(nan_cloud);
  std::this_thread::sleep_for(300ms);
  sendGrasp("14", nan_stamp, mask, comms::encoding::kMono8, 30, 20);

  struct Expect {
    const char* id;
    std::uint8_t code;
  };
  for (const Expect& e : {Expect{"11", pats_msgs_msg_dds__Plan_Constants_REJECT_NO_SNAPSHOT_},
                          Expect{"12", pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_},
                          Expect{"13", pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_},
                          Expect{"14", pats_msgs_msg_dds__Plan_Constants_REJECT_NO_GRASP_}}) {
    auto plan = planFor(e.id);
    ASSERT_TRUE(plan.has_value()) << "no answer to request " << e.id;
    EXPECT_FALSE((*plan)->accepted_) << e.id;
    EXPECT_EQ((*plan)->reject_code_, e.code) << e.id << ": " << comms::viewString((*plan)->reason_);
    EXPECT_FALSE(comms::viewString((*plan)->reason_).empty()) << e.id;
    std::printf("request %s rejected: %s\n", e.id, std::string(comms::viewString((*plan)->reason_)).c_str());
  }

  // Each rejection also ends in the status (after its Plan): wait for the last one, so that it
  // cannot overwrite the cancel's answer in this keep-last-1 reader.
  bool last_rejected = false;
  const auto settle = std::chrono::steady_clock::now() + 10s;
  while (!last_rejected && std::chrono::steady_clock::now() < settle) {
    auto s = status_->take(200ms);
    last_rejected = s && comms::viewString((*s)->last_request_id_) == "14";
  }
  ASSERT_TRUE(last_rejected);
  // A cancel of a request nobody knows: refused in the status, and the daemon is still there.
  comms::Message<comms::msg::Command> cancel;
  comms::setHeader(cancel->header_, Clock::now(), "");
  cancel->station_id_ = kStation;
  cancel->command_id_ = 1;
  comms::assignString(cancel->request_id_, "77");
  cancel->action_ = pats_msgs_msg_dds__Command_Constants_ACTION_CANCEL_;
  cancel->time_to_live_ = comms::toDurationMsg(10s);
  commands_->write(*cancel);
  bool refused = false;
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (!refused && std::chrono::steady_clock::now() < until) {
    auto s = status_->take(200ms);
    refused = s && comms::viewString((*s)->last_request_id_) == "77" &&
              (*s)->last_result_ == pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_REJECTED_;
  }
  EXPECT_TRUE(refused);
  EXPECT_EQ(executor_->wait(100ms), -1) << "pats-executor exited";
  EXPECT_EQ(status_->livelinessStatus().alive_count, 1U);

  // SIGTERM (systemd's stop) ends it cleanly.
  ::kill(executor_->pid(), SIGTERM);
  EXPECT_EQ(executor_->wait(10s), 0);
}

}  // namespace
}  // namespace pats::executor
