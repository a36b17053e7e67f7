#pragma once
/// \file
/// \brief The arm's setpoint generator: trajectories replaced as ros2_control's joint trajectory
/// controller replaces them, the held position between them, and the outcome bookkeeping.

#include <cstddef>
#include <string>
#include <vector>

#include "pats/sim/joint_trajectory.hpp"

namespace pats::sim {

/// \brief State of the most recent execution: one trajectory, or a stream of trajectories each
/// replacing its predecessor before it ended.
enum class TrajectoryStatus {
  kIdle,       ///< no trajectory received yet
  kExecuting,  ///< being followed
  kSucceeded,  ///< the last trajectory ended with every joint within the goal tolerance
  kAborted,    ///< tracking error beyond the path tolerance (e.g. blocked), or goal not reached
  kStopped,    ///< ended by stop(), an empty trajectory or a reset of the arm
};

/// \brief Tolerances of trajectory following (rad, s).
struct TrajectoryTolerances {
  double path_rad = 0.2;     ///< largest tracking error on any joint while executing
  double goal_rad = 0.01;    ///< largest final error on any joint for success
  double goal_time_s = 1.0;  ///< time allowed after the last point to come within goal_rad
};

/// \brief Outcome of the most recent execution.
struct TrajectoryResult {
  TrajectoryStatus status = TrajectoryStatus::kIdle;
  double max_path_error_rad = 0.0;  ///< largest |measured − desired| seen while executing
  double final_error_rad = 0.0;     ///< largest |measured − last point| when it ended
  std::size_t trajectories = 0;     ///< trajectories followed: the first and its replacements
  std::string message;              ///< why it ended, for people
};

/// \brief Setpoints of the arm: a held position, or a trajectory being followed.
///
/// Replacement (replace()): a new trajectory takes over from its start time, or at once when
/// that has passed. Its points up to that instant are skipped; from the setpoint at that instant
/// (the position and velocity being commanded, also when it lies on the trajectory it replaces)
/// the follower interpolates to its first point to come; after its last point it holds the last
/// positions with zero velocity. Until a later start time the current trajectory (or hold) goes
/// on. Interpolation: cubic Hermite between knots when the trajectory has velocities, piecewise
/// linear otherwise. A replacement continues the execution (status kExecuting, `trajectories`
/// counts it); only stop(), holdSetpoint(), hold() while executing, an abort or the end of the
/// last trajectory end it.
///
/// Times are simulation seconds. Not thread-safe; the Simulator calls it under its lock.
class TrajectoryFollower {
 public:
  /// \brief Desired positions (rad) and velocities (rad/s) at one instant.
  struct Setpoint {
    std::vector<double> positions;
    std::vector<double> velocities;
  };

  /// \brief Holds `positions` (rad) with zero velocity from `now` on; an execution in progress
  /// ends as kStopped with `why` (its final error measured against `positions`).
  void hold(const std::vector<double>& positions, double now,
            const std::string& why = "stopped on command");
  /// \brief Replaces what is followed with `trajectory` (from normalizeTrajectory for the
  /// junction at max(start_time, now): only its points to come), whose time_from_start counts
  /// from `start_time`, at simulation time `now`. Requires a hold() before.
  void replace(const JointTrajectory& trajectory, double start_time, double now,
               const TrajectoryTolerances& tolerances);
  /// \brief Holds the setpoint's position at `now` at once (an empty trajectory): zero
  /// velocity; an execution in progress ends as kStopped.
  void holdSetpoint(double now);
  /// \brief Setpoint at time `now` (empty before the first hold()). Before the first knot: the
  /// first knot; after the last: the last positions with zero velocity.
  Setpoint setpoint(double now) const;
  /// \brief Compares `measured` with the setpoint; ends the execution on success or abort (an
  /// abort holds `measured`).
  void update(double now, const std::vector<double>& measured);
  /// \brief Holds `measured` from `now` on and ends an execution in progress as kStopped.
  void stop(const std::vector<double>& measured, double now);
  /// \brief True while a trajectory is being executed (false: holding).
  bool active() const { return result_.status == TrajectoryStatus::kExecuting; }
  /// \brief Outcome of the most recent execution.
  const TrajectoryResult& result() const { return result_; }
  /// \brief Knots kept (bounded: the ones before now are dropped on replacement).
  std::size_t knotCount() const { return times_.size(); }

 private:
  void end(TrajectoryStatus status, const std::vector<double>& measured, const std::string& why);

  // Knots at strictly increasing simulation times; the segment ending at knot k is cubic Hermite
  // when hermite_[k], linear otherwise (hermite_[0] unused).
  std::vector<double> times_;
  std::vector<std::vector<double>> positions_;
  std::vector<std::vector<double>> velocities_;
  std::vector<bool> hermite_;
  TrajectoryTolerances tolerances_;
  TrajectoryResult result_;
};

}  // namespace pats::sim
