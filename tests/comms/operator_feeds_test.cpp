// OperatorFeeds on real Cyclone (a driver / executor participant in the same process): colour frames in rgb8 and bgr8, the cloud preview with any point_step,
// joint states, malformed samples dropped with a reason, topic health (counts, rate, age, and
// "stale" once the writer is gone).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <optional>
#include <string>
#include <thread>

#include "pats/comms/dds_environment.hpp"
#include "pats/comms/image_conversion.hpp"
#include "pats/comms/operator_feeds.hpp"
#include "pats/comms/point_cloud_conversion.hpp"
#include "pats/comms/qos.hpp"
#include "pats/comms/session_conversion.hpp"
#include "pats/comms/writer.hpp"

namespace pats::comms {
namespace {

using namespace std::chrono_literals;
constexpr std::chrono::seconds kDeadline{30};

template <class Pred>
bool eventually(Pred pred) {
  const auto deadline = std::chrono::steady_clock::now() + kDeadline;
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return pred();
}

const TopicHealth& healthOf(const std::vector<TopicHealth>& all, const std::string& topic) {
  for (const TopicHealth& h : all) {
    if (h.topic == topic) return h;
  }
  throw std::runtime_error("no health entry for " + topic);
}

/// 4 × 3 colour test image: pixel (x, y) = (R, G, B) = (10x, 20y, 99) in RGB order.
cv::Mat rgbPattern() {
  cv::Mat rgb(3, 4, CV_8UC3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) rgb.at<cv::Vec3b>(y, x) = cv::Vec3b(10 * x, 20 * y, 99);
  return rgb;
}

/// A w × h organized cloud written by hand with point_step 20 (x, y, z at 0/4/8, rgb at 16).
Message<msg::PointCloud2> handPackedCloud(std::uint32_t w, std::uint32_t h) {
  Message<msg::PointCloud2> m;
  setHeader(m->header_, Clock::now(), "base");
  m->width_ = w;
  m->height_ = h;
  allocateStructSequence(m->fields_, 4);
  const char* names[4] = {"x", "y", "z", "rgb"};
  const std::uint32_t offsets[4] = {0, 4, 8, 16};
  for (int i = 0; i < 4; ++i) {
    assignString(m->fields_._buffer[i].name_, names[i]);
    m->fields_._buffer[i].offset_ = offsets[i];
    m->fields_._buffer[i].datatype_ = sensor_msgs_msg_dds__PointField_Constants_FLOAT32_;
    m->fields_._buffer[i].count_ = 1;
  }
  m->point_step_ = 20;
  m->row_step_ = 20 * w;
  resizeSequence(m->data_, static_cast<std::size_t>(20) * w * h);
  for (std::uint32_t i = 0; i < w * h; ++i) {
    const float xyz[3] = {0.1f * static_cast<float>(i), 1.0f, i == 1 ? NAN : 2.0f};
    const std::uint32_t rgb = 0x00102030u + i;
    std::memcpy(m->data_._buffer + 20 * i, xyz, sizeof xyz);
    std::memcpy(m->data_._buffer + 20 * i + 16, &rgb, sizeof rgb);
  }
  return m;
}

class OperatorFeedsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { useLoopbackConfigUnlessUserSet(); }
  const TopicCatalog topics;
};

TEST_F(OperatorFeedsTest, ColourFramesBecomeBgr) {
  Participant driver(85);
  Participant station(85);
  OperatorFeeds feeds(station, topics);
  std::atomic<int> wakeups{0};
  feeds.setWakeup([&] { ++wakeups; });
  Writer<msg::Image> images(driver, topics.colorImage(), sensorQos());
  ASSERT_TRUE(images.waitForReaders(1, kDeadline));
  EXPECT_FALSE(feeds.latestColor().has_value());

  const cv::Mat rgb = rgbPattern();
  images.write(*toImageMsg(rgb, encoding::kRgb8, Clock::now(), "camera_color_optical_frame"));
  ASSERT_TRUE(eventually([&] { return feeds.latestColor().has_value(); }));
  const ColorFrame first = *feeds.latestColor();
  EXPECT_EQ(first.frameId, "camera_color_optical_frame");
  ASSERT_EQ(first.image.type(), CV_8UC3);
  ASSERT_EQ(first.image.size(), rgb.size());
  EXPECT_EQ(first.image.at<cv::Vec3b>(2, 3), cv::Vec3b(99, 40, 30));  // B, G, R

  cv::Mat bgr = first.image.clone();
  const auto stamp = Clock::now();
  images.write(*toImageMsg(bgr, encoding::kBgr8, stamp, "camera_color_optical_frame"));
  ASSERT_TRUE(eventually([&] { return feeds.latestColor()->stamp != first.stamp; }));
  EXPECT_EQ(cv::norm(feeds.latestColor()->image, bgr, cv::NORM_INF), 0.0);
  EXPECT_EQ(feeds.latestColor()->stamp, timeNsFromMsg(toTimeMsg(stamp)));

  // A mono8 image is no colour frame: dropped, the last frame stays.
  images.write(*toImageMsg(cv::Mat1b(3, 4, uchar{7}), encoding::kMono8, Clock::now(), "x"));
  ASSERT_TRUE(eventually([&] {
    return healthOf(feeds.health(), "/camera/color/image_raw").dropped == 1;
  }));
  const TopicHealth h = healthOf(feeds.health(), "/camera/color/image_raw");
  EXPECT_EQ(h.samples, 2u);
  EXPECT_NE(h.lastDropReason.find("mono8"), std::string::npos) << h.lastDropReason;
  EXPECT_EQ(feeds.latestColor()->image.size(), rgb.size());
  feeds.setWakeup({});
  EXPECT_EQ(wakeups.load(), 2);
}

TEST_F(OperatorFeedsTest, CloudPreviewWithAnyPointStep) {
  Participant executor(86);
  Participant station(86);
  OperatorFeeds feeds(station, topics);
  Writer<msg::PointCloud2> clouds(executor, topics.cloudPreview(), sensorQos());
  ASSERT_TRUE(clouds.waitForReaders(1, kDeadline));
  EXPECT_EQ(feeds.latestCloud(), nullptr);

  clouds.write(*handPackedCloud(3, 2));
  ASSERT_TRUE(eventually([&] { return feeds.latestCloud() != nullptr; }));
  const auto cloud = feeds.latestCloud();
  EXPECT_EQ(cloud->frameId, "base");
  EXPECT_EQ(cloud->width, 3);
  EXPECT_EQ(cloud->height, 2);
  ASSERT_TRUE(cloud->consistent());
  EXPECT_FLOAT_EQ(cloud->xyz[3 * 4 + 0], 0.4f);
  EXPECT_TRUE(std::isnan(cloud->xyz[3 * 1 + 2]));
  ASSERT_EQ(cloud->rgb.size(), 18u);
  EXPECT_EQ(cloud->rgb[3 * 5 + 0], 0x10);
  EXPECT_EQ(cloud->rgb[3 * 5 + 1], 0x20);
  EXPECT_EQ(cloud->rgb[3 * 5 + 2], 0x35);

  // The layout pats itself writes (point_step 32, no colour) too.
  OrganizedCloud plain;
  plain.width = 2;
  plain.height = 1;
  plain.xyz = {1, 2, 3, 4, 5, 6};
  clouds.write(*toPointCloud2(plain.view(), Clock::now(), "base"));
  ASSERT_TRUE(eventually([&] { return feeds.latestCloud()->width == 2; }));
  EXPECT_TRUE(feeds.latestCloud()->rgb.empty());
  EXPECT_EQ(feeds.latestCloud()->xyz, plain.xyz);

  // Inconsistent sizes: dropped with the reason; the previous preview stays.
  auto broken = handPackedCloud(3, 2);
  broken->height_ = 3;
  clouds.write(*broken);
  ASSERT_TRUE(eventually([&] {
    return healthOf(feeds.health(), "/pats/cloud_preview").dropped == 1;
  }));
  const TopicHealth h = healthOf(feeds.health(), "/pats/cloud_preview");
  EXPECT_NE(h.lastDropReason.find("bytes"), std::string::npos) << h.lastDropReason;
  EXPECT_EQ(h.samples, 2u);
  EXPECT_EQ(feeds.latestCloud()->width, 2);
  // And it keeps working.
  clouds.write(*handPackedCloud(3, 2));
  ASSERT_TRUE(eventually([&] { return feeds.latestCloud()->width == 3; }));
}

TEST_F(OperatorFeedsTest, JointStatesAndHealthOfEveryTopic) {
  Participant driver(87);
  Participant station(87);
  OperatorFeedsOptions patient;
  patient.staleAfter = 1e6;  // never stale within the test: checks counts, not timing
  OperatorFeeds feeds(station, topics, patient);
  OperatorFeedsOptions impatient;
  impatient.staleAfter = 0.2;
  OperatorFeeds watchdog(station, topics, impatient);

  const std::vector<TopicHealth> none = feeds.health();
  ASSERT_EQ(none.size(), 5u);
  EXPECT_EQ(none[0].topic, "/camera/color/image_raw");
  EXPECT_EQ(none[1].topic, "/camera/color/camera_info");
  EXPECT_EQ(none[2].topic, "/joint_states");
  EXPECT_EQ(none[3].topic, "/pats/cloud_preview");
  EXPECT_EQ(none[4].topic, "/pats/status");
  for (const TopicHealth& h : none) {
    EXPECT_TRUE(h.stale) << h.topic;
    EXPECT_TRUE(std::isinf(h.ageSeconds)) << h.topic;
    EXPECT_EQ(h.samples, 0u);
    EXPECT_EQ(h.rateHz, 0.0);
  }

  {
    auto joints = std::make_unique<Writer<msg::JointState>>(driver, topics.jointStates(),
                                                             sensorQos());
    Writer<msg::CameraInfo> info(driver, topics.colorCameraInfo(), latchedQos());
    Writer<msg::ExecutorStatus> status(driver, topics.status(), statusQos());
    ASSERT_TRUE(joints->waitForReaders(2, kDeadline));
    ASSERT_TRUE(info.waitForReaders(2, kDeadline));
    ASSERT_TRUE(status.waitForReaders(2, kDeadline));
    const std::vector<std::string> names{"panda_joint1", "panda_joint2"};
    for (int i = 0; i < 10; ++i) {
      Message<msg::JointState> m;
      setHeader(m->header_, Clock::now(), "");
      assignStrings(m->name_, names);
      const std::vector<double> q{0.1 * i, -0.5};
      assignSequence(m->position_, std::span<const double>(q));
      joints->write(*m);
      std::this_thread::sleep_for(5ms);
    }
    Message<msg::CameraInfo> ci;
    ci->width_ = 640;
    info.write(*ci);
    status.write(*toStatusMsg(session::RobotStatus{}, std::nullopt, common::kNoStation));
    // Names and positions of different lengths: dropped.
    Message<msg::JointState> bad;
    assignStrings(bad->name_, names);
    joints->write(*bad);

    ASSERT_TRUE(eventually([&] {
      const auto h = feeds.health();
      return h[2].samples == 10 && h[2].dropped == 1 && h[1].samples == 1 && h[4].samples == 1;
    }));
    const auto h = feeds.health();
    EXPECT_GT(h[2].rateHz, 0.0);
    EXPECT_TRUE(std::isfinite(h[2].ageSeconds));
    EXPECT_FALSE(h[2].stale);
    EXPECT_FALSE(h[1].stale);
    EXPECT_TRUE(h[0].stale);  // no image ever
    EXPECT_NE(h[2].lastDropReason.find("2 names but 0 positions"), std::string::npos);
    const auto latest = feeds.latestJoints();
    ASSERT_TRUE(latest.has_value());
    EXPECT_EQ(latest->names, names);
    EXPECT_DOUBLE_EQ(latest->positions[0], 0.9);
    joints.reset();  // the joint state writer is gone
    ASSERT_TRUE(eventually([&] { return watchdog.health()[2].stale; }));
    EXPECT_EQ(watchdog.health()[2].samples, 10u);
  }
  EXPECT_TRUE(eventually([&] { return watchdog.health()[2].rateHz == 0.0; }));
}

}  // namespace
}  // namespace pats::comms
