#pragma once

#include <string>
#include <vector>

#include "pats/sim/joint_trajectory.hpp"

namespace pats::sim {

/// \brief State of the most recent trajectory.
enum class TrajectoryStatus {
  kIdle,       ///< no trajectory received yet
  kExecuting,  ///< being followed
  kSucceeded,  ///< ended with every joint within the goal tolerance
  kAborted,    ///< tracking error beyond the path tolerance (e.g. blocked), or goal not reached
  kStopped,    ///< preempted by stop()
};

/// \brief Tolerances of trajectory following (rad, s).
struct TrajectoryTolerances {
  double path_rad = 0.2;     ///< largest tracking error on any joint while executing
  double goal_rad = 0.01;    ///< largest final error on any joint for success
  double goal_time_s = 1.0;  ///< time allowed after the last point to come within goal_rad
};

/// \brief Outcome of the most recent trajectory.
struct TrajectoryResult {
  TrajectoryStatus status = TrajectoryStatus::kIdle;
  double max_path_error_rad = 0.0;  ///< largest |measured − desired| seen while executing
  double final_error_rad = 0.0;     ///< largest |measured − last point| when it ended
  std::string message;              ///< why it ended, for people
};

/// \brief Setpoints along a normalized trajectory and the bookkeeping of its tolerances.
///
/// Interpolation: cubic Hermite between points when velocities are given, piecewise linear
/// otherwise; a point at time_from_start > 0 is reached from the positions measured at start().
/// Not thread-safe; the Simulator calls it under its lock.
class TrajectoryFollower {
 public:
  /// \brief Desired positions (rad) and velocities (rad/s) at one instant.
  struct Setpoint {
    std::vector<double> positions;
    std::vector<double> velocities;
  };

  /// \brief Starts following `trajectory` (from normalizeTrajectory) at simulation time `now`.
  void start(const JointTrajectory& trajectory, const std::vector<double>& current, double now,
             const TrajectoryTolerances& tolerances);
  /// \brief Setpoint at time `now`; after the last point, the last point with zero velocity.
  /// Only meaningful while active().
  Setpoint setpoint(double now) const;
  /// \brief Compares `measured` with the setpoint; ends the trajectory on success or abort.
  void update(double now, const std::vector<double>& measured);
  /// \brief Ends the trajectory as stopped (no-op when not active).
  void stop(const std::vector<double>& measured);
  /// \brief True while a trajectory is being executed.
  bool active() const { return result_.status == TrajectoryStatus::kExecuting; }
  /// \brief Outcome of the most recent trajectory.
  const TrajectoryResult& result() const { return result_; }

 private:
  std::vector<double> times_;                   // absolute simulation times (s)
  std::vector<std::vector<double>> positions_;  // per knot
  std::vector<std::vector<double>> velocities_; // per knot
  bool hermite_ = false;
  TrajectoryTolerances tolerances_;
  TrajectoryResult result_;
};

}  // namespace pats::sim
