#include "pats/executor/request_intake.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>

namespace pats::executor {
namespace {

using namespace std::chrono_literals;

constexpr int kW = 16;
constexpr int kH = 12;

GraspRequest graspRequest() {
  GraspRequest r;
  r.id = "42";
  r.pixel = {5, 6};
  r.mask.width = kW;
  r.mask.height = kH;
  r.mask.data.assign(static_cast<std::size_t>(kW * kH), 0);
  r.mask.data[static_cast<std::size_t>(6 * kW + 5)] = 255;
  return r;
}

std::shared_ptr<const CameraCloud> cloudAt(std::int64_t stamp, int w = kW, int h = kH) {
  auto c = std::make_shared<CameraCloud>();
  c->stampNs = stamp;
  c->frameId = "camera_optical";
  c->cloud.width = w;
  c->cloud.height = h;
  c->cloud.points.assign(static_cast<std::size_t>(w * h), Eigen::Vector3f(0.0F, 0.0F, 1.0F));
  return c;
}

TEST(RequestIntake, ExpiryIsExactToTheTick) {
  const auto now = Clock::now();
  EXPECT_FALSE(checkNotExpired(now, now).has_value());
  EXPECT_EQ(checkNotExpired(now, now + 1ms)->code, RejectCode::kExpired);
}

TEST(RequestIntake, PairsByStampOrSaysWhyNot) {
  CloudRing ring;
  auto none = pairWithCloud(5, ring);
  ASSERT_TRUE(none.rejection.has_value());
  EXPECT_EQ(none.rejection->code, RejectCode::kNoSnapshot);
  EXPECT_NE(none.rejection->reason.find("no camera cloud"), std::string::npos);
  ring.push(cloudAt(1'000'000'000));
  auto found = pairWithCloud(1'000'000'000, ring);
  EXPECT_FALSE(found.rejection.has_value());
  EXPECT_NE(found.cloud, nullptr);
  auto old = pairWithCloud(10, ring);
  ASSERT_TRUE(old.rejection.has_value());
  EXPECT_NE(old.rejection->reason.find("too old"), std::string::npos);
}

TEST(RequestIntake, AMaskOfAnotherSizeIsInvalid) {
  const GraspRequest job = graspRequest();
  EXPECT_FALSE(checkAgainstCloud(job, *cloudAt(1)).has_value());
  const auto bad = checkAgainstCloud(job, *cloudAt(1, 640, 480));
  ASSERT_TRUE(bad.has_value());
  EXPECT_EQ(bad->code, RejectCode::kInvalid);
  EXPECT_NE(bad->reason.find("640x480"), std::string::npos);
  PlaceRequest place;
  place.pixel = {kW + 3, 0};
  EXPECT_EQ(checkAgainstCloud(place, *cloudAt(1))->code, RejectCode::kInvalid);
}

}  // namespace
}  // namespace pats::executor
