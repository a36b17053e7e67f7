#pragma once
// Time parameterisation of a joint path within velocity and acceleration limits.

#include <vector>

#include <Eigen/Core>

#include "pats/motion/arm_model.hpp"

namespace pats::motion {

/// \brief A joint path: configurations to pass through, in order (radians / metres).
struct JointPath {
  std::vector<Eigen::VectorXd> waypoints;
  /// \brief Sum of the joint-space (Euclidean) segment lengths.
  [[nodiscard]] double length() const;
};

/// \brief A timed trajectory starting and ending at rest. Between waypoints the joints move
/// linearly at the segment velocity; `velocities` are the waypoint averages of the adjacent
/// segment velocities and `accelerations` the velocity change at each waypoint divided by the
/// mean of the adjacent segment durations (a trajectory follower interpolates between them).
struct Trajectory {
  std::vector<double> times;  ///< s, from 0
  std::vector<Eigen::VectorXd> positions;
  std::vector<Eigen::VectorXd> velocities;
  std::vector<Eigen::VectorXd> accelerations;
  [[nodiscard]] double duration() const { return times.empty() ? 0.0 : times.back(); }
};

/// \brief Settings: scaling of the model's limits and path densification.
struct TimingParams {
  double velocityScale = 1.0;      ///< fraction of each joint's maximum velocity
  double accelerationScale = 1.0;  ///< fraction of each joint's maximum acceleration
  double maxStep = 0.05;           ///< rad, segments are split so no joint moves more per waypoint
  int maxIterations = 2000;        ///< local slow-down passes before a uniform slow-down
};

/// \brief Times for `path` such that every segment velocity and every waypoint acceleration (as
/// Trajectory defines them) stays within the scaled limits; rest at both ends. The path is
/// densified first (maxStep). Repeated waypoints are dropped. Thread-safe.
[[nodiscard]] Trajectory timeParameterize(const JointPath& path, const std::vector<JointLimit>& limits,
                                          const TimingParams& params = {});

/// \brief Largest ratio |value| / limit over the trajectory's segment velocities (first) and
/// waypoint accelerations (second), recomputed from times and positions; ≤ 1 means within limits.
[[nodiscard]] std::pair<double, double> limitRatios(const Trajectory& trajectory,
                                                    const std::vector<JointLimit>& limits);

}  // namespace pats::motion
