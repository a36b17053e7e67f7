#pragma once
/// \file
/// \brief Test input for the driver's replacement rule: a smooth rest-to-rest motion of the arm
/// (a minimum-jerk quintic per joint) cut into the overlapping chunks the executor streams — the
/// next `horizon` of the motion followed by a stop tail that brings every joint to rest.
/// Units rad, rad/s, rad/s², s; times on the motion's own clock (0 = its start).

#include <vector>

#include "pats/sim/joint_trajectory.hpp"

namespace pats::sim::test {

/// \brief Position, velocity and acceleration of every joint at one instant.
struct JointSample {
  std::vector<double> q, v, a;
};

/// \brief q_j(t) = start_j + (goal_j − start_j) · (10 s³ − 15 s⁴ + 6 s⁵), s = t / duration.
class QuinticMotion {
 public:
  QuinticMotion(std::vector<double> start, std::vector<double> goal, double duration_s);
  /// \brief The motion at time t (clamped to [0, duration]).
  JointSample at(double t) const;
  double duration() const { return duration_; }

 private:
  std::vector<double> start_, goal_;
  double duration_;
};

/// \brief A stop tail from `from` (with its acceleration): per joint v(t) = v0 + a0 t + c2 t² +
/// c3 t³ with v(T) = a(T) = 0, T the shortest multiple of `step_s` at which every joint's
/// acceleration stays within `acceleration_fraction` of `max_acceleration`. Points at step_s,
/// 2 step_s, … T after the tail's start (time_from_start relative to it).
std::vector<JointTrajectoryPoint> stopTail(const JointSample& from,
                                           const std::vector<double>& max_acceleration,
                                           double step_s = 0.01,
                                           double acceleration_fraction = 0.8);

/// \brief The chunk that starts at motion time `chunk_start_s`: points every `step_s` up to
/// chunk_start + horizon (or the motion's end), then a stop tail; time_from_start relative to
/// chunk_start.
JointTrajectory chunkOf(const QuinticMotion& motion, const std::vector<std::string>& joint_names,
                        double chunk_start_s, double horizon_s,
                        const std::vector<double>& max_acceleration, double step_s = 0.01);

/// \brief The time_from_start of a trajectory's last point (s).
double endOf(const JointTrajectory& trajectory);

}  // namespace pats::sim::test
