// Across processes on loopback: a killed status writer is seen as not alive within its
// liveliness lease; a grasp request sent past its time-to-live or without a station id is
// rejected by the executor side, the answers addressed to the sending station.
#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <opencv2/core.hpp>
#include "pats/common/child_process.hpp"
#include "pats/common/station_id.hpp"

#include "pats/comms/dds_environment.hpp"
#include "pats/comms/image_conversion.hpp"
#include "pats/comms/point_cloud_conversion.hpp"
#include "pats/comms/participant.hpp"
#include "pats/comms/reader.hpp"
#include "pats/comms/request_validation.hpp"
#include "pats/comms/topic_names.hpp"
#include "pats/comms/writer.hpp"

namespace pats::comms {
namespace {

using common::ChildProcess;
using namespace std::chrono_literals;

TEST(CrossProcessTest, KilledWriterLosesLivelinessWithinLease) {
  useLoopbackConfigUnlessUserSet();
  constexpr dds_domainid_t kDomain = 43;
  Participant participant(kDomain);
  const TopicCatalog topics;
  Reader<msg::ExecutorStatus> reader(participant, topics.status(), statusQos());
  ChildProcess child({PATS_COMMS_TEST_PEER, "status-writer", std::to_string(kDomain)});
  ASSERT_TRUE(child.waitForLine("ready", 20s));
  auto first = reader.take(20s);
  ASSERT_TRUE(first.has_value()) << "no status from the child process";
  EXPECT_EQ(viewString((*first)->message_).substr(0, 5), "alive");
  ASSERT_EQ(reader.livelinessStatus().alive_count, 1u);

  child.killNow();
  const auto killed = std::chrono::steady_clock::now();
  // The lease is 1 s; allow generous scheduling slack on a loaded machine, but far less than
  // the participant lease (which would also notice, after ~10 s).
  const auto limit = kStatusLivelinessLease + 4s;
  std::uint32_t alive = 1;
  while (std::chrono::steady_clock::now() - killed < limit + 2s) {
    alive = reader.livelinessStatus().alive_count;
    if (alive == 0) break;
    std::this_thread::sleep_for(20ms);
  }
  const auto noticed = std::chrono::steady_clock::now() - killed;
  EXPECT_EQ(alive, 0u) << "writer still alive after the child was killed";
  EXPECT_LT(noticed, limit) << "liveliness lost only after "
                            << std::chrono::duration_cast<std::chrono::milliseconds>(noticed).count()
                            << " ms";
}

TEST(CrossProcessTest, RemoteSamplesReachTheCallbackOnACycloneThread) {
  useLoopbackConfigUnlessUserSet();
  constexpr dds_domainid_t kDomain = 52;
  Participant participant(kDomain);
  const TopicCatalog topics;
  std::mutex mutex;
  std::condition_variable cv;
  std::optional<std::thread::id> callback_thread;
  std::string text;
  Reader<msg::ExecutorStatus> reader(
      participant, topics.status(), statusQos(),
      [&](const msg::ExecutorStatus& s, const SampleMeta&) {
        std::lock_guard lock(mutex);
        callback_thread = std::this_thread::get_id();
        text = std::string(viewString(s.message_));
        cv.notify_all();
      });
  ChildProcess child({PATS_COMMS_TEST_PEER, "status-writer", std::to_string(kDomain)});
  ASSERT_TRUE(child.waitForLine("ready", 20s));
  std::unique_lock lock(mutex);
  ASSERT_TRUE(cv.wait_for(lock, 20s, [&] { return callback_thread.has_value(); }));
  EXPECT_NE(*callback_thread, std::this_thread::get_id());
  EXPECT_EQ(text.substr(0, 5), "alive");
}

constexpr std::uint64_t kStation = 0x51a710f00d5eed01ULL;

Message<msg::GraspRequest> request(const std::string& id, std::chrono::nanoseconds time_to_live,
                                   std::uint64_t station = kStation) {
  Message<msg::GraspRequest> r;
  setHeader(r->header_, Clock::now(), "camera_color_optical_frame");
  r->station_id_ = station;
  assignString(r->request_id_, id);
  r->time_to_live_ = toDurationMsg(time_to_live);
  r->snapshot_stamp_ = toTimeMsg(Clock::now() - 100ms);
  r->mask_.width_ = 8;
  r->mask_.height_ = 4;
  r->mask_.step_ = 8;
  assignString(r->mask_.encoding_, "mono8");
  resizeSequence(r->mask_.data_, 32);
  r->mask_.data_._buffer[13] = 255;
  r->pixel_u_ = 5;
  r->pixel_v_ = 1;
  return r;
}

TEST(CrossProcessTest, ExpiredAndAnonymousRequestsAreRejectedValidOneAccepted) {
  useLoopbackConfigUnlessUserSet();
  constexpr dds_domainid_t kDomain = 44;
  Participant participant(kDomain);
  const TopicCatalog topics;
  Reader<msg::Plan> plans(participant, topics.plan(), reliableQos());
  Writer<msg::GraspRequest> requests(participant, topics.graspRequest(), commandQos());
  ChildProcess executor({PATS_COMMS_TEST_PEER, "grasp-executor", std::to_string(kDomain), "3"});
  ASSERT_TRUE(executor.waitForLine("ready", 20s));
  ASSERT_TRUE(requests.waitForReaders(1, 20s));
  ASSERT_TRUE(plans.waitForWriters(1, 20s));

  requests.write(*request("1", -2s));
  requests.write(*request("2", 30s, common::kNoStation));
  requests.write(*request("3", 30s));

  auto p1 = plans.take(20s);
  ASSERT_TRUE(p1.has_value());
  EXPECT_EQ(viewString((*p1)->request_id_), "1");
  EXPECT_EQ((*p1)->station_id_, kStation);
  EXPECT_FALSE((*p1)->accepted_);
  EXPECT_EQ((*p1)->reject_code_, pats_msgs_msg_dds__Plan_Constants_REJECT_EXPIRED_);
  EXPECT_EQ(viewString((*p1)->reason_), "request expired 2000 ms before it was sent");

  auto p2 = plans.take(20s);
  ASSERT_TRUE(p2.has_value());
  EXPECT_EQ(viewString((*p2)->request_id_), "2");
  EXPECT_FALSE((*p2)->accepted_);
  EXPECT_EQ((*p2)->reject_code_, pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_);
  EXPECT_NE(viewString((*p2)->reason_).find("station id is 0"), std::string_view::npos);

  auto p3 = plans.take(20s);
  ASSERT_TRUE(p3.has_value());
  EXPECT_EQ(viewString((*p3)->request_id_), "3");
  EXPECT_EQ((*p3)->station_id_, kStation);
  EXPECT_TRUE((*p3)->accepted_);
  EXPECT_EQ(executor.wait(20s), 0);
}

// Full-size sensor samples (921.6 kB image, 9.8 MB organized cloud) cross to another process
// and back bit for bit, through the conversions on both ends.
TEST(CrossProcessTest, FullSizeImageAndCloudRoundTripThroughAnotherProcess) {
  useLoopbackConfigUnlessUserSet();
  constexpr dds_domainid_t kDomain = 51;
  Participant participant(kDomain);
  Writer<msg::Image> image_out(participant, "rt/test/echo/image_in", reliableQos());
  Reader<msg::Image> image_back(participant, "rt/test/echo/image_out", reliableQos());
  Writer<msg::PointCloud2> cloud_out(participant, "rt/test/echo/cloud_in", reliableQos());
  Reader<msg::PointCloud2> cloud_back(participant, "rt/test/echo/cloud_out", reliableQos());
  ChildProcess peer({PATS_COMMS_TEST_PEER, "echo", std::to_string(kDomain), "1"});
  ASSERT_TRUE(peer.waitForLine("ready", 20s));
  ASSERT_TRUE(image_out.waitForReaders(1, 20s));
  ASSERT_TRUE(cloud_out.waitForReaders(1, 20s));
  ASSERT_TRUE(image_back.waitForWriters(1, 20s));
  ASSERT_TRUE(cloud_back.waitForWriters(1, 20s));

  cv::Mat rgb(480, 640, CV_8UC3);
  cv::randu(rgb, cv::Scalar::all(0), cv::Scalar::all(255));
  const auto stamp = Clock::now();
  image_out.write(*toImageMsg(rgb, "rgb8", stamp, "camera_color_optical_frame"));

  OrganizedCloud cloud;
  cloud.width = 640;
  cloud.height = 480;
  for (std::uint32_t i = 0; i < cloud.width * cloud.height; ++i) {
    cloud.xyz.push_back(0.001f * static_cast<float>(i % 640));
    cloud.xyz.push_back(0.001f * static_cast<float>(i / 640));
    cloud.xyz.push_back(0.5f + 1e-6f * static_cast<float>(i));
    cloud.rgb.push_back(i & 0x00ffffffu);
  }
  auto cloud_msg = toPointCloud2(cloud.view(), stamp, "camera_depth_optical_frame");
  ASSERT_EQ(cloud_msg->data_._length, 640u * 480u * 32u);
  cloud_out.write(*cloud_msg);

  auto image_echo = image_back.take(60s);
  ASSERT_TRUE(image_echo.has_value()) << "image did not come back";
  const cv::Mat rgb_back = toMat(**image_echo);
  ASSERT_EQ(rgb_back.size(), rgb.size());
  EXPECT_EQ(cv::norm(rgb_back, rgb, cv::NORM_INF), 0.0);
  EXPECT_EQ(toTimePoint((*image_echo)->header_.stamp_),
            std::chrono::time_point_cast<Clock::duration>(stamp));

  auto cloud_echo = cloud_back.take(60s);
  ASSERT_TRUE(cloud_echo.has_value()) << "cloud did not come back";
  const OrganizedCloud back = fromPointCloud2(**cloud_echo);
  EXPECT_EQ(back.width, 640u);
  EXPECT_EQ(back.height, 480u);
  EXPECT_EQ(back.xyz, cloud.xyz);
  EXPECT_EQ(back.rgb, cloud.rgb);
  EXPECT_EQ(viewString((*cloud_echo)->header_.frame_id_), "camera_depth_optical_frame");
  EXPECT_TRUE(peer.waitForLine("echoed 0", 20s));
  EXPECT_EQ(peer.wait(30s), 0);
}

}  // namespace
}  // namespace pats::comms
