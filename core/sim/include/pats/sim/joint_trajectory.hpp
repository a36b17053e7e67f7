#pragma once
/// \file
/// \brief Joint trajectories as the driver receives them, the arm's limits, and their checks.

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

/// \brief Relative allowance on the velocity and acceleration limits (round-off of a planner
/// that plans at the limit, and of the mean speed of a segment).
inline constexpr double kLimitSlack = 0.05;

/// \brief The accelerations (rad/s²) at the start and the end of the cubic Hermite segment from
/// (q0, v0) to (q1, v1) over `duration` s; the acceleration is linear in between.
std::pair<double, double> hermiteEndAccelerations(double q0, double v0, double q1, double v1,
                                                  double duration);

/// \brief Where a new trajectory joins the setpoint it replaces (the replacement rule of
/// ros2_control's joint trajectory controller).
struct TrajectoryJunction {
  std::vector<double> positions;   ///< rad, in `limits.names` order: the setpoint at the junction
  std::vector<double> velocities;  ///< rad/s, same order; empty = at rest
  /// The junction's time on the trajectory's own clock (s, ≥ 0): how much of it has already
  /// passed when it takes over. Points with time_from_start ≤ elapsed_s are skipped.
  double elapsed_s = 0.0;
};

/// \brief Checks a trajectory and returns its points still to come (time_from_start >
/// `from.elapsed_s`), columns in the order of `limits.names`, times unchanged (relative to the
/// trajectory's start).
///
/// Rejected (SimError with the first problem found): no points, a joint name that is unknown or
/// repeated or missing, a point with the wrong number of positions, velocities or
/// accelerations, a non-finite value, a negative or non-increasing time_from_start, velocities
/// on some points only, a position outside the limits, a point's velocity above the maximum
/// velocity, a point's acceleration above the maximum acceleration (every point, skipped ones
/// included); no point after the junction; a segment whose mean speed exceeds a joint's maximum
/// velocity (between consecutive points, and from the junction to the first point to come);
/// and — with velocities and `check_interpolated_acceleration` — a segment of the follower's
/// cubic Hermite interpolation (the first from the junction's position and velocity) whose
/// acceleration (largest at one of its ends) exceeds the maximum acceleration. Velocity and
/// acceleration limits get a relative slack of kLimitSlack.
JointTrajectory normalizeTrajectory(const JointTrajectory& trajectory, const JointLimits& limits,
                                    const TrajectoryJunction& from);

/// \brief The same for a trajectory that starts now from rest at `current` (rad).
JointTrajectory normalizeTrajectory(const JointTrajectory& trajectory, const JointLimits& limits,
                                    const std::vector<double>& current);

}  // namespace pats::sim
