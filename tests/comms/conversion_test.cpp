#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <cstring>
#include <limits>

#include "pats/comms/dds_error.hpp"
#include "pats/comms/image_conversion.hpp"
#include "pats/comms/point_cloud_conversion.hpp"
#include "pats/comms/pose_conversion.hpp"
#include "pats/comms/time_conversion.hpp"

namespace pats::comms {
namespace {

using namespace std::chrono_literals;

bool sameMat(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int r = 0; r < a.rows; ++r) {
    if (std::memcmp(a.ptr(r), b.ptr(r), a.cols * a.elemSize()) != 0) return false;
  }
  return true;
}

TEST(ImageConversionTest, EveryEncodingRoundTrips) {
  const struct {
    const char* enc;
    int type;
    std::uint32_t bpp;
  } cases[] = {{"rgb8", CV_8UC3, 3},   {"bgr8", CV_8UC3, 3},   {"mono8", CV_8UC1, 1},
               {"16UC1", CV_16UC1, 2}, {"mono16", CV_16UC1, 2}, {"32FC1", CV_32FC1, 4}};
  cv::RNG rng(7);
  for (const auto& c : cases) {
    cv::Mat m(5, 7, c.type);
    rng.fill(m, cv::RNG::UNIFORM, 0, 200);
    const auto stamp = Clock::time_point{} + 1234567890123ns;
    auto msg = toImageMsg(m, c.enc, stamp, "camera_color_optical_frame");
    EXPECT_EQ(msg->width_, 7u);
    EXPECT_EQ(msg->height_, 5u);
    EXPECT_EQ(msg->step_, 7 * c.bpp) << c.enc;
    EXPECT_EQ(msg->data_._length, 5 * 7 * c.bpp);
    EXPECT_EQ(viewString(msg->encoding_), c.enc);
    EXPECT_EQ(msg->header_.stamp_.sec_, 1234);
    EXPECT_EQ(msg->header_.stamp_.nanosec_, 567890123u);
    EXPECT_TRUE(sameMat(toMat(*msg), m)) << c.enc;
    EXPECT_TRUE(sameMat(viewImage(*msg), m)) << c.enc;
  }
}

TEST(ImageConversionTest, RgbBytesKeepTheirOrder) {
  cv::Mat m(1, 1, CV_8UC3, cv::Scalar(1, 2, 3));
  auto msg = toImageMsg(m, "rgb8", Clock::now(), "f");
  EXPECT_EQ(msg->data_._buffer[0], 1);
  EXPECT_EQ(msg->data_._buffer[2], 3);
}

TEST(ImageConversionTest, NonContinuousMatIsPacked) {
  cv::Mat big(10, 10, CV_8UC1);
  for (int i = 0; i < 100; ++i) big.data[i] = static_cast<std::uint8_t>(i);
  const cv::Mat roi = big(cv::Rect(2, 3, 4, 5));
  ASSERT_FALSE(roi.isContinuous());
  auto msg = toImageMsg(roi, "mono8", Clock::now(), "f");
  EXPECT_EQ(msg->step_, 4u);
  EXPECT_EQ(msg->data_._buffer[0], 32);
  EXPECT_TRUE(sameMat(toMat(*msg), roi));
}

TEST(ImageConversionTest, PaddedStepIsReadCorrectly) {
  Message<msg::Image> im;
  im->width_ = 3;
  im->height_ = 2;
  im->step_ = 4;  // one byte of padding per row
  assignString(im->encoding_, "mono8");
  const std::uint8_t data[] = {1, 2, 3, 99, 4, 5, 6, 99};
  assignSequence(im->data_, std::span<const std::uint8_t>(data));
  const cv::Mat m = toMat(*im);
  EXPECT_EQ(m.at<std::uint8_t>(1, 2), 6);
  EXPECT_EQ(m.at<std::uint8_t>(0, 2), 3);
}

TEST(ImageConversionTest, MalformedImagesThrowClearErrors) {
  Message<msg::Image> im;
  im->width_ = 4;
  im->height_ = 2;
  im->step_ = 12;
  assignString(im->encoding_, "rgb8");
  resizeSequence(im->data_, 24);
  EXPECT_NO_THROW(validateImage(*im));

  im->step_ = 11;  // wrong step: less than width * 3
  try {
    toMat(*im);
    FAIL();
  } catch (const MessageError& e) {
    EXPECT_NE(std::string(e.what()).find("step 11 is smaller than width 4"), std::string::npos)
        << e.what();
  }
  im->step_ = 12;
  resizeSequence(im->data_, 23);  // data length disagrees with step * height
  EXPECT_THROW(toMat(*im), MessageError);
  resizeSequence(im->data_, 24);
  assignString(im->encoding_, "yuv422_weird");
  try {
    toMat(*im);
    FAIL();
  } catch (const MessageError& e) {
    EXPECT_NE(std::string(e.what()).find("unsupported image encoding 'yuv422_weird'"),
              std::string::npos);
  }
  assignString(im->encoding_, "16UC1");
  im->width_ = 6;
  im->step_ = 12;
  im->is_bigendian_ = 1;
  EXPECT_THROW(toMat(*im), MessageError);
  im->is_bigendian_ = 0;
  im->step_ = 13;  // not a multiple of the 2-byte channel
  resizeSequence(im->data_, 26);
  EXPECT_THROW(toMat(*im), MessageError);
}

TEST(ImageConversionTest, MatTypeMustMatchEncoding) {
  cv::Mat m(2, 2, CV_8UC3);
  EXPECT_THROW(toImageMsg(m, "mono8", Clock::now(), "f"), MessageError);
  EXPECT_THROW(toImageMsg(m, "nonsense", Clock::now(), "f"), MessageError);
}

OrganizedCloud makeCloud(std::uint32_t w, std::uint32_t h, bool colour) {
  OrganizedCloud c;
  c.width = w;
  c.height = h;
  for (std::uint32_t i = 0; i < w * h; ++i) {
    c.xyz.push_back(0.01f * static_cast<float>(i));
    c.xyz.push_back(-0.5f);
    c.xyz.push_back(i % 5 == 0 ? std::numeric_limits<float>::quiet_NaN() : 1.0f + i);
    if (colour) c.rgb.push_back(0x00102030u + i);
  }
  return c;
}

void expectSameCloud(const OrganizedCloud& a, const OrganizedCloud& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.xyz.size(), b.xyz.size());
  for (std::size_t i = 0; i < a.xyz.size(); ++i) {
    if (std::isnan(a.xyz[i])) {
      EXPECT_TRUE(std::isnan(b.xyz[i]));
    } else {
      EXPECT_EQ(a.xyz[i], b.xyz[i]);
    }
  }
  EXPECT_EQ(a.rgb, b.rgb);
}

TEST(PointCloudConversionTest, PclLayoutWithColour) {
  const OrganizedCloud cloud = makeCloud(4, 3, true);
  auto msg = toPointCloud2(cloud.view(), Clock::now(), "camera_depth_optical_frame");
  EXPECT_EQ(msg->width_, 4u);
  EXPECT_EQ(msg->height_, 3u);
  EXPECT_EQ(msg->point_step_, 32u);
  EXPECT_EQ(msg->row_step_, 128u);
  EXPECT_EQ(msg->data_._length, 384u);
  EXPECT_FALSE(msg->is_dense_);
  ASSERT_EQ(msg->fields_._length, 4u);
  const char* names[] = {"x", "y", "z", "rgb"};
  const std::uint32_t offsets[] = {0, 4, 8, 16};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(viewString(msg->fields_._buffer[i].name_), names[i]);
    EXPECT_EQ(msg->fields_._buffer[i].offset_, offsets[i]);
    EXPECT_EQ(msg->fields_._buffer[i].datatype_, 7);
    EXPECT_EQ(msg->fields_._buffer[i].count_, 1u);
  }
  // Point 5 (row 1, column 1) at byte 5*32: its rgb at +16.
  std::uint32_t rgb = 0;
  std::memcpy(&rgb, msg->data_._buffer + 5 * 32 + 16, 4);
  EXPECT_EQ(rgb, 0x00102035u);
  expectSameCloud(fromPointCloud2(*msg), cloud);
}

TEST(PointCloudConversionTest, XyzOnly) {
  const OrganizedCloud cloud = makeCloud(3, 2, false);
  auto msg = toPointCloud2(cloud.view(), Clock::now(), "f");
  EXPECT_EQ(msg->fields_._length, 3u);
  EXPECT_EQ(msg->point_step_, 32u);
  expectSameCloud(fromPointCloud2(*msg), cloud);
}

TEST(PointCloudConversionTest, ForeignFieldOrderIsRead) {
  // A driver writing z, y, x at 0/4/8 with point_step 12 and padded rows.
  Message<msg::PointCloud2> m;
  m->width_ = 2;
  m->height_ = 1;
  m->point_step_ = 12;
  m->row_step_ = 28;
  allocateStructSequence(m->fields_, 3);
  const char* names[] = {"z", "y", "x"};
  for (std::uint32_t i = 0; i < 3; ++i) {
    assignString(m->fields_._buffer[i].name_, names[i]);
    m->fields_._buffer[i].offset_ = 4 * i;
    m->fields_._buffer[i].datatype_ = 7;
    m->fields_._buffer[i].count_ = 1;
  }
  const float values[7] = {3, 2, 1, 6, 5, 4, 0};
  resizeSequence(m->data_, 28);
  std::memcpy(m->data_._buffer, values, 28);
  const OrganizedCloud c = fromPointCloud2(*m);
  ASSERT_EQ(c.xyz.size(), 6u);
  EXPECT_EQ(c.xyz[0], 1);
  EXPECT_EQ(c.xyz[2], 3);
  EXPECT_EQ(c.xyz[3], 4);
  EXPECT_TRUE(c.rgb.empty());
}

TEST(PointCloudConversionTest, MalformedCloudsThrowClearErrors) {
  const OrganizedCloud cloud = makeCloud(4, 3, true);
  {
    auto msg = toPointCloud2(cloud.view(), Clock::now(), "f");
    resizeSequence(msg->data_, 383);  // data length ≠ width·height·point_step
    try {
      fromPointCloud2(*msg);
      FAIL();
    } catch (const MessageError& e) {
      EXPECT_NE(std::string(e.what()).find("data has 383 bytes, row_step x height = 384"),
                std::string::npos)
          << e.what();
    }
  }
  {
    auto msg = toPointCloud2(cloud.view(), Clock::now(), "f");
    msg->row_step_ = 100;
    EXPECT_THROW(fromPointCloud2(*msg), MessageError);
  }
  {
    auto msg = toPointCloud2(cloud.view(), Clock::now(), "f");
    msg->point_step_ = 0;
    EXPECT_THROW(fromPointCloud2(*msg), MessageError);
  }
  {
    auto msg = toPointCloud2(cloud.view(), Clock::now(), "f");
    assignString(msg->fields_._buffer[2].name_, "depth");
    EXPECT_THROW(fromPointCloud2(*msg), MessageError);  // no z
  }
  {
    auto msg = toPointCloud2(cloud.view(), Clock::now(), "f");
    msg->fields_._buffer[1].datatype_ = 8;  // y as FLOAT64
    EXPECT_THROW(fromPointCloud2(*msg), MessageError);
  }
  {
    auto msg = toPointCloud2(cloud.view(), Clock::now(), "f");
    msg->fields_._buffer[3].offset_ = 30;  // rgb crosses the point's end
    EXPECT_THROW(fromPointCloud2(*msg), MessageError);
  }
  {
    auto msg = toPointCloud2(cloud.view(), Clock::now(), "f");
    msg->is_bigendian_ = true;
    EXPECT_THROW(fromPointCloud2(*msg), MessageError);
  }
  OrganizedCloud bad = cloud;
  bad.xyz.pop_back();
  EXPECT_THROW(toPointCloud2(bad.view(), Clock::now(), "f"), MessageError);
  bad = cloud;
  bad.rgb.pop_back();
  EXPECT_THROW(toPointCloud2(bad.view(), Clock::now(), "f"), MessageError);
}

TEST(PoseConversionTest, IsometryRoundTrips) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(0.4, -0.1, 0.25));
  t.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const msg::Pose p = toPoseMsg(t);
  const double qn = std::sqrt(p.orientation_.x_ * p.orientation_.x_ +
                              p.orientation_.y_ * p.orientation_.y_ +
                              p.orientation_.z_ * p.orientation_.z_ +
                              p.orientation_.w_ * p.orientation_.w_);
  EXPECT_NEAR(qn, 1.0, 1e-12);
  EXPECT_EQ(p.position_.x_, 0.4);
  EXPECT_TRUE(toIsometry(p).isApprox(t, 1e-12));
}

TEST(PoseConversionTest, QuaternionIsNormalisedAndValidated) {
  msg::Pose p{};
  p.orientation_ = {0, 0, 0, 2};
  EXPECT_TRUE(toIsometry(p).linear().isIdentity(1e-12));
  p.orientation_ = {0, 0, 0, 0};
  EXPECT_THROW(toIsometry(p), MessageError);
  p.orientation_ = {0, 0, 0, std::numeric_limits<double>::quiet_NaN()};
  EXPECT_THROW(toIsometry(p), MessageError);
  p.orientation_ = {0, 0, 0, 1};
  p.position_.x_ = std::numeric_limits<double>::infinity();
  EXPECT_THROW(toIsometry(p), MessageError);
  EXPECT_EQ(toEigen(toVector3Msg(Eigen::Vector3d(1, 2, 3))), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(toEigen(toPointMsg(Eigen::Vector3d(4, 5, 6))), Eigen::Vector3d(4, 5, 6));
}

TEST(TimeConversionTest, SplitsIntoSecondsAndNanoseconds) {
  const auto t = Clock::time_point{} + 1700000000s + 250ms;
  const msg::Time m = toTimeMsg(t);
  EXPECT_EQ(m.sec_, 1700000000);
  EXPECT_EQ(m.nanosec_, 250000000u);
  EXPECT_EQ(toTimePoint(m), t);
  const msg::Duration d = toDurationMsg(-1500ms);
  EXPECT_EQ(d.sec_, -2);
  EXPECT_EQ(d.nanosec_, 500000000u);
  EXPECT_EQ(toDuration(d), -1500ms);
}

// A duration beyond builtin Duration's int32 seconds saturates, keeping its sign: a time-to-live
// of 2^32 s + 5 s must not read as 5 s, nor one 2^32 s − 10 s in the past as 10 s ahead.
TEST(TimeConversionTest, DurationsOutOfRangeSaturate) {
  constexpr std::chrono::seconds k2To32{std::int64_t{1} << 32};
  const msg::Duration far = toDurationMsg(k2To32 + 5s);
  EXPECT_EQ(far.sec_, std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(far.nanosec_, 999'999'999u);
  const msg::Duration past = toDurationMsg(-k2To32 + 10s);
  EXPECT_EQ(past.sec_, std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(past.nanosec_, 0u);
  EXPECT_LT(toDuration(past), 0s);
  // The extremes themselves still convert exactly.
  const auto largest =
      std::chrono::seconds(std::numeric_limits<std::int32_t>::max()) + 999'999'999ns;
  EXPECT_EQ(toDuration(toDurationMsg(largest)), largest);
  const auto smallest = std::chrono::seconds(std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(toDuration(toDurationMsg(smallest)), smallest);
  EXPECT_EQ(toDuration(toDurationMsg(smallest - 1ns)), smallest);
}

}  // namespace
}  // namespace pats::comms
