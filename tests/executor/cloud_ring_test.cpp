#include "pats/executor/cloud_ring.hpp"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include <cmath>

namespace pats::executor {
namespace {

std::shared_ptr<const CameraCloud> flatCloud(std::int64_t stamp, float depth, int w = 8, int h = 6) {
  auto c = std::make_shared<CameraCloud>();
  c->stampNs = stamp;
  c->frameId = "camera_optical";
  c->cloud.width = w;
  c->cloud.height = h;
  c->cloud.points.assign(static_cast<std::size_t>(w * h), Eigen::Vector3f(0.0F, 0.0F, depth));
  return c;
}

TEST(CloudRing, FindsACloudByItsExactStamp) {
  CloudRing ring;
  EXPECT_EQ(ring.find(1), nullptr);
  EXPECT_TRUE(ring.push(flatCloud(100, 1.0F)));
  EXPECT_TRUE(ring.push(flatCloud(200, 2.0F)));
  ASSERT_NE(ring.find(100), nullptr);
  EXPECT_FLOAT_EQ(ring.find(100)->cloud.points[0].z(), 1.0F);
  EXPECT_FLOAT_EQ(ring.find(200)->cloud.points[0].z(), 2.0F);
  EXPECT_EQ(ring.find(150), nullptr);  // no rounding to a neighbour
  EXPECT_EQ(ring.latest()->stampNs, 200);
}

TEST(CloudRing, EvictsTheOldestBeyondItsCapacity) {
  CloudRingParams params;
  params.capacity = 3;
  CloudRing ring(params);
  for (int i = 0; i < 5; ++i) ring.push(flatCloud(i, 1.0F + static_cast<float>(i)));
  EXPECT_EQ(ring.size(), 3U);
  EXPECT_EQ(ring.find(0), nullptr);
  EXPECT_EQ(ring.find(1), nullptr);
  EXPECT_NE(ring.find(2), nullptr);
  EXPECT_NE(ring.find(4), nullptr);
  const auto range = ring.stampRange();
  ASSERT_TRUE(range.has_value());
  EXPECT_EQ(range->first, 2);
  EXPECT_EQ(range->second, 4);
}

TEST(CloudRing, AStillSceneKeepsOneCloudForEveryStamp) {
  CloudRingParams params;
  params.capacity = 2;
  CloudRing ring(params);
  EXPECT_TRUE(ring.push(flatCloud(10, 1.0F)));
  for (std::int64_t s = 11; s < 100; ++s) EXPECT_FALSE(ring.push(flatCloud(s, 1.0F + 0.001F)));
  EXPECT_EQ(ring.size(), 1U);
  ASSERT_NE(ring.find(10), nullptr);
  ASSERT_NE(ring.find(57), nullptr);
  EXPECT_EQ(ring.find(57), ring.find(10));
  // A changed scene is a new entry; the still one stays findable until evicted.
  EXPECT_TRUE(ring.push(flatCloud(100, 1.5F)));
  EXPECT_NE(ring.find(57), nullptr);
  EXPECT_TRUE(ring.push(flatCloud(101, 2.5F)));
  EXPECT_EQ(ring.find(57), nullptr);
  EXPECT_EQ(ring.latest()->stampNs, 101);
}

TEST(CloudRing, BoundsTheStampsOfOneEntry) {
  CloudRingParams params;
  params.maxStampsPerEntry = 4;
  CloudRing ring(params);
  for (std::int64_t s = 0; s < 10; ++s) ring.push(flatCloud(s, 1.0F));
  EXPECT_EQ(ring.find(5), nullptr);
  EXPECT_NE(ring.find(6), nullptr);
  EXPECT_NE(ring.find(9), nullptr);
}

TEST(CloudRing, NaNCloudsAndNullAreHandled) {
  CloudRing ring;
  EXPECT_FALSE(ring.push(nullptr));
  auto nan = std::make_shared<CameraCloud>(*flatCloud(5, std::nanf("")));
  EXPECT_TRUE(ring.push(nan));
  EXPECT_FALSE(ring.push(flatCloud(6, std::nanf(""))));  // all-NaN twice: the same (empty) view
  EXPECT_TRUE(ring.push(flatCloud(7, 1.0F)));             // depth appeared: a new scene
  EXPECT_TRUE(ring.push(flatCloud(8, 1.0F, 4, 4)));       // another size: never a duplicate
}

// A request can overtake its cloud: waitFor waits for it, and gives up as soon as a newer
// cloud came without it (it was lost) or the time is up.
TEST(CloudRing, WaitForWaitsForACloudOnItsWayAndNoLonger) {
  using std::chrono::milliseconds;
  CloudRing ring;
  ring.push(flatCloud(100, 1.0F));
  EXPECT_NE(ring.waitFor(100, milliseconds(0)), nullptr) << "already there";

  std::thread later([&] {
    std::this_thread::sleep_for(milliseconds(100));
    ring.push(flatCloud(200, 1.5F));
  });
  const auto t0 = std::chrono::steady_clock::now();
  const auto found = ring.waitFor(200, milliseconds(5000));
  const auto waited = std::chrono::steady_clock::now() - t0;
  later.join();
  ASSERT_NE(found, nullptr);
  EXPECT_EQ(found->stampNs, 200);
  EXPECT_LT(waited, milliseconds(3000)) << "returned when the cloud came, not at the timeout";

  // 250 never comes, 300 does: no point waiting on.
  std::thread newer([&] {
    std::this_thread::sleep_for(milliseconds(100));
    ring.push(flatCloud(300, 2.0F));
  });
  const auto t1 = std::chrono::steady_clock::now();
  EXPECT_EQ(ring.waitFor(250, milliseconds(5000)), nullptr);
  EXPECT_LT(std::chrono::steady_clock::now() - t1, milliseconds(3000));
  newer.join();

  // An old stamp that is gone: no wait at all; a future one: the timeout.
  EXPECT_EQ(ring.waitFor(50, milliseconds(5000)), nullptr);
  const auto t2 = std::chrono::steady_clock::now();
  EXPECT_EQ(ring.waitFor(400, milliseconds(150)), nullptr);
  EXPECT_GE(std::chrono::steady_clock::now() - t2, milliseconds(140));
}

}  // namespace
}  // namespace pats::executor
