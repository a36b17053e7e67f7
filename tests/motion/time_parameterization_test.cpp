#include "pats/motion/time_parameterization.hpp"

#include <random>

#include <gtest/gtest.h>

namespace pats::motion {
namespace {

std::vector<JointLimit> limits() {
  return {{"a", -3, 3, 2.0, 4.0}, {"b", -3, 3, 1.0, 1.5}, {"c", -3, 3, 2.5, 10.0}};
}

TEST(TimeParameterization, RespectsVelocityAndAccelerationLimits) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> step(-0.8, 0.8);
  JointPath path;
  path.waypoints.push_back(Eigen::Vector3d::Zero());
  for (int i = 0; i < 12; ++i) path.waypoints.push_back(path.waypoints.back() + Eigen::Vector3d(step(rng), step(rng), step(rng)));
  const Trajectory t = timeParameterize(path, limits());
  ASSERT_GE(t.positions.size(), path.waypoints.size());
  const auto [rv, ra] = limitRatios(t, limits());
  EXPECT_LE(rv, 1.0 + 1e-9);
  EXPECT_LE(ra, 1.0 + 1e-9);
  EXPECT_GT(ra, 0.5) << "the limits should be used, not wasted";
  // Starts and ends at rest, passes through every original waypoint, times increase.
  EXPECT_EQ(t.velocities.front().norm(), 0.0);
  EXPECT_EQ(t.velocities.back().norm(), 0.0);
  EXPECT_EQ(t.positions.back(), path.waypoints.back());
  for (std::size_t i = 1; i < t.times.size(); ++i) EXPECT_GT(t.times[i], t.times[i - 1]);
  for (const auto& w : path.waypoints) {
    bool found = false;
    for (const auto& p : t.positions) found = found || (p - w).norm() < 1e-12;
    EXPECT_TRUE(found);
  }
  for (const auto& v : t.velocities) {
    EXPECT_LE(std::abs(v[0]), 2.0 + 1e-9);
    EXPECT_LE(std::abs(v[1]), 1.0 + 1e-9);
  }
}

TEST(TimeParameterization, SingleJointMoveTakesAtLeastTheTrapezoidTime) {
  // Joint b moves 2 rad: vmax 1, amax 1.5 → trapezoid time d/v + v/a = 2 + 0.667 s.
  JointPath path{{Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 2.0, 0.0)}};
  const Trajectory t = timeParameterize(path, limits());
  EXPECT_GE(t.duration(), 2.0 + 1.0 / 1.5 - 0.1);
  EXPECT_LE(t.duration(), 1.5 * (2.0 + 1.0 / 1.5));
  const auto [rv, ra] = limitRatios(t, limits());
  EXPECT_LE(rv, 1.0 + 1e-9);
  EXPECT_LE(ra, 1.0 + 1e-9);
}

TEST(TimeParameterization, ScaledLimitsAreSlower) {
  JointPath path{{Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 0.5, -1.0)}};
  TimingParams half;
  half.velocityScale = 0.5;
  half.accelerationScale = 0.5;
  EXPECT_GT(timeParameterize(path, limits(), half).duration(), timeParameterize(path, limits()).duration());
}

TEST(TimeParameterization, DegeneratePaths) {
  EXPECT_TRUE(timeParameterize(JointPath{}, limits()).positions.empty());
  const Trajectory still = timeParameterize(JointPath{{Eigen::Vector3d::Ones(), Eigen::Vector3d::Ones()}}, limits());
  EXPECT_EQ(still.positions.size(), 1u);
  EXPECT_EQ(still.duration(), 0.0);
}

}  // namespace
}  // namespace pats::motion
