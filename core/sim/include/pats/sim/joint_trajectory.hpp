#pragma once

#include <string>
#include <vector>

namespace pats::sim {

/// \brief One waypoint, like trajectory_msgs/JointTrajectoryPoint.
struct JointTrajectoryPoint {
  std::vector<double> positions;   ///< rad, one per joint name
  std::vector<double> velocities;  ///< rad/s, empty (then derived) or one per joint name
  double time_from_start = 0.0;    ///< s after the trajectory's start, strictly increasing
};

/// \brief A joint-space trajectory, like trajectory_msgs/JointTrajectory.
struct JointTrajectory {
  std::vector<std::string> joint_names;  ///< any order of the arm's joint names, each once
  std::vector<JointTrajectoryPoint> points;
};

/// \brief Position and velocity limits of the joints a trajectory may command.
struct JointLimits {
  std::vector<std::string> names;
  std::vector<double> lower;         ///< rad
  std::vector<double> upper;         ///< rad
  std::vector<double> max_velocity;  ///< rad/s
};

/// \brief Checks a trajectory and returns it with its columns in the order of `limits.names`.
///
/// Rejected (SimError with the first problem found): no points, a joint name that is unknown or
/// repeated or missing, a point with the wrong number of positions or velocities, a non-finite
/// value, a negative or non-increasing time_from_start, a position outside the limits, or a
/// segment (including the one from `current` to the first point) whose mean speed exceeds a
/// joint's maximum velocity. `current` holds the measured positions in `limits.names` order.
JointTrajectory normalizeTrajectory(const JointTrajectory& trajectory, const JointLimits& limits,
                                    const std::vector<double>& current);

}  // namespace pats::sim
