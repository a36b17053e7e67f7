// The chunked motion stream: samples, stop tails and chunks, checked against their definitions
// (continuity with the motion, rest at the end of every tail, decelerations within the limits).
#include "pats/executor/motion_stream.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace pats::executor {
namespace {

// Two joints moving from 0 to (1, −0.5) rad and back to rest over 2 s, sampled every 0.1 s from
// a smooth (cosine) profile, with exact velocities and accelerations.
motion::Trajectory smoothMotion() {
  motion::Trajectory m;
  const Eigen::Vector2d span(1.0, -0.5);
  const double duration = 2.0;
  for (int i = 0; i <= 20; ++i) {
    const double t = duration * i / 20;
    const double w = M_PI / duration;
    m.times.push_back(t);
    m.positions.push_back(span * 0.5 * (1 - std::cos(w * t)));
    m.velocities.push_back(span * 0.5 * w * std::sin(w * t));
    m.accelerations.push_back(span * 0.5 * w * w * std::cos(w * t));
  }
  return m;
}

const Eigen::Vector2d kDeceleration(2.0, 1.0);

TEST(MotionStream, ASampleOnAWaypointIsTheWaypointAndBetweenIsClose) {
  const auto m = smoothMotion();
  const auto at = sampleMotion(m, 0.5);
  EXPECT_TRUE(at.position.isApprox(m.positions[5], 1e-12));
  EXPECT_TRUE(at.velocity.isApprox(m.velocities[5], 1e-12));
  const auto between = sampleMotion(m, 0.55);
  const double w = M_PI / 2.0;
  EXPECT_NEAR(between.position[0], 0.5 * (1 - std::cos(w * 0.55)), 1e-5);
  EXPECT_NEAR(between.velocity[0], 0.5 * w * std::sin(w * 0.55), 1e-3);
  EXPECT_TRUE(sampleMotion(m, 5.0).position.isApprox(m.positions.back()));
  EXPECT_THROW(sampleMotion(motion::Trajectory{}, 0.0), std::invalid_argument);
}

TEST(MotionStream, AStopTailEndsAtRestWithinTheDecelerationLimits) {
  const Eigen::Vector2d q(0.3, 0.1);
  const Eigen::Vector2d v(1.0, -0.8);
  const auto tail = stopTail(q, v, kDeceleration);
  // Joint 2 needs 0.8 s at 1 rad/s², joint 1 would need 0.5 s: both stop together at 0.8 s.
  EXPECT_NEAR(tail.duration(), 0.8, 1e-12);
  EXPECT_TRUE(tail.velocities.back().isZero());
  EXPECT_TRUE(tail.positions.front().isApprox(q));
  EXPECT_TRUE(tail.velocities.front().isApprox(v));
  for (const auto& a : tail.accelerations) {
    EXPECT_LE(std::abs(a[0]), kDeceleration[0] + 1e-12);
    EXPECT_LE(std::abs(a[1]), kDeceleration[1] + 1e-12);
  }
  // Uniform deceleration: it stops v·T/2 further on.
  EXPECT_TRUE(tail.positions.back().isApprox(q + v * 0.4, 1e-12));
  // At rest already: one point.
  EXPECT_EQ(stopTail(q, Eigen::Vector2d::Zero(), kDeceleration).positions.size(), 1U);
  EXPECT_THROW(stopTail(q, v, Eigen::Vector2d(1.0, 0.0)), std::invalid_argument);
}

TEST(MotionStream, AChunkFollowsTheMotionForItsHorizonThenStops) {
  const auto m = smoothMotion();
  const StreamParams params;
  const MotionChunk chunk = motionChunk(m, 0.42, params, kDeceleration);
  EXPECT_DOUBLE_EQ(chunk.from, 0.42);
  EXPECT_NEAR(chunk.until, 0.72, 1e-12);
  EXPECT_FALSE(chunk.reachesEnd);
  const auto& c = chunk.trajectory;
  EXPECT_DOUBLE_EQ(c.times.front(), 0.0);
  for (std::size_t i = 1; i < c.times.size(); ++i) EXPECT_GT(c.times[i], c.times[i - 1]);
  // Its own part is the motion, shifted in time.
  for (const double t : {0.0, 0.1, 0.25, 0.3}) {
    EXPECT_TRUE(sampleMotion(c, t).position.isApprox(sampleMotion(m, 0.42 + t).position, 1e-6)) << t;
  }
  // Then it comes to rest within the limits (scaled by the stream's fraction).
  EXPECT_TRUE(c.velocities.back().isZero());
  for (std::size_t i = 0; i < c.times.size(); ++i) {
    if (c.times[i] <= 0.3 + 1e-9) continue;
    EXPECT_LE(std::abs(c.accelerations[i][0]), params.decelerationScale * kDeceleration[0] + 1e-9);
    EXPECT_LE(std::abs(c.accelerations[i][1]), params.decelerationScale * kDeceleration[1] + 1e-9);
  }
  // Successive chunks agree where they overlap: the next one starts on this one's path.
  const MotionChunk next = motionChunk(m, 0.52, params, kDeceleration);
  EXPECT_TRUE(sampleMotion(next.trajectory, 0.0).position.isApprox(sampleMotion(c, 0.10).position, 1e-6));
  EXPECT_TRUE(sampleMotion(next.trajectory, 0.0).velocity.isApprox(sampleMotion(c, 0.10).velocity, 1e-3));
}

TEST(MotionStream, TheLastChunkEndsWhereTheMotionEndsWithoutATail) {
  const auto m = smoothMotion();
  const MotionChunk last = motionChunk(m, 1.85, StreamParams{}, kDeceleration);
  EXPECT_TRUE(last.reachesEnd);
  EXPECT_DOUBLE_EQ(last.until, 2.0);
  EXPECT_NEAR(last.trajectory.duration(), 0.15, 1e-12);
  EXPECT_TRUE(last.trajectory.positions.back().isApprox(m.positions.back()));
  EXPECT_THROW(motionChunk(m, -0.1, StreamParams{}, kDeceleration), std::invalid_argument);
}

}  // namespace
}  // namespace pats::executor
