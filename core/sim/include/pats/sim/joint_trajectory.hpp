#pragma once

#include <string>
#include <utility>
#include <vector>

namespace pats::sim {

/// \brief One waypoint, like trajectory_msgs/JointTrajectoryPoint.
struct JointTrajectoryPoint {
  std::vector<double> positions;   ///< rad, one per joint name
  std::vector<double> velocities;  ///< rad/s, empty (then derived) or one per joint name
  double time_from_start = 0.0;    ///< s after the trajectory's start, strictly increasing
  std::vector<double> accelerations;  ///< rad/s², empty or one per joint name (checked only)
};

/// \brief A joint-space trajectory, like trajectory_msgs/JointTrajectory.
struct JointTrajectory {
  std::vector<std::string> joint_names;  ///< any order of the arm's joint names, each once
  std::vector<JointTrajectoryPoint> points;
};

/// \brief Position, velocity and acceleration limits of the joints a trajectory may command.
struct JointLimits {
  std::vector<std::string> names;
  std::vector<double> lower;             ///< rad
  std::vector<double> upper;             ///< rad
  std::vector<double> max_velocity;      ///< rad/s
  std::vector<double> max_acceleration;  ///< rad/s²; empty: not checked
  /// Also check the acceleration the follower's cubic Hermite interpolation implies between
  /// points (not only the points' own values).
  bool check_interpolated_acceleration = false;
};

/// \brief Checks a trajectory and returns it with its columns in the order of `limits.names`.
///
/// Rejected (SimError with the first problem found): no points, a joint name that is unknown or
/// repeated or missing, a point with the wrong number of positions, velocities or
/// accelerations, a non-finite value, a negative or non-increasing time_from_start, a position
/// outside the limits, a segment (including the one from `current` to the first point) whose
/// mean speed exceeds a joint's maximum velocity, a point's velocity above the maximum velocity,
/// a point's acceleration above the maximum acceleration, or — with velocities and
/// `check_interpolated_acceleration`, where the follower interpolates cubic Hermite segments
/// starting at rest from `current` — a segment whose acceleration (largest at one of its ends)
/// exceeds the maximum acceleration. Velocity
/// and acceleration limits get a relative slack of kLimitSlack. `current` holds the measured
/// positions in `limits.names` order.
/// \brief Relative allowance on the velocity and acceleration limits (round-off of a planner
/// that plans at the limit, and of the mean speed of a segment).
inline constexpr double kLimitSlack = 0.05;

/// \brief The accelerations (rad/s²) at the start and the end of the cubic Hermite segment from
/// (q0, v0) to (q1, v1) over `duration` s; the acceleration is linear in between.
std::pair<double, double> hermiteEndAccelerations(double q0, double v0, double q1, double v1,
                                                  double duration);

JointTrajectory normalizeTrajectory(const JointTrajectory& trajectory, const JointLimits& limits,
                                    const std::vector<double>& current);

}  // namespace pats::sim
