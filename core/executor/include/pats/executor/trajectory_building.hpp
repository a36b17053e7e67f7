#pragma once
/// \file
/// \brief Between the motion layer's types and the driver's messages: timed trajectories →
/// trajectory_msgs/JointTrajectory, sensor_msgs/JointState → a configuration in the model's
/// joint order, and the test of "the arm has reached the end of a segment".
///
/// Units: radians, rad/s, rad/s², seconds. Joint order: the ArmModel's limits() order.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pats/comms/message.hpp"
#include "pats/comms/time_conversion.hpp"
#include "pats/motion/time_parameterization.hpp"

namespace pats::executor {

/// \brief A JointTrajectory message of `trajectory` for the joints `joint_names` (in the
/// trajectory's column order). The first point at t = 0 (the start, where the arm already
/// is) is left out: a driver takes the segment from the measured position to the first point
/// as the first motion, and a t = 0 point a hair away from it would be a jump.
/// An empty trajectory gives an empty message (the driver convention for "stop").
/// \throws std::invalid_argument when a waypoint's size differs from joint_names.
comms::Message<comms::msg::JointTrajectory> toJointTrajectory(
    const motion::Trajectory& trajectory, const std::vector<std::string>& joint_names,
    comms::Clock::time_point stamp, std::string_view frame_id);
/// \brief The same, written into a field of another message (e.g. Plan.trajectory), which must
/// be empty (zero-initialised).
void fillJointTrajectory(comms::msg::JointTrajectory& out, const motion::Trajectory& trajectory,
                         const std::vector<std::string>& joint_names,
                         comms::Clock::time_point stamp, std::string_view frame_id);

/// \brief The empty trajectory: the driver stops the arm where it is.
comms::Message<comms::msg::JointTrajectory> stopTrajectory(comms::Clock::time_point stamp,
                                                           std::string_view frame_id);

/// \brief Positions (and velocities, zero when absent) of `joint_names` in that order, read
/// from a JointState by name; nullopt when a joint is missing, sizes disagree or a value is
/// not finite.
struct ArmState {
  Eigen::VectorXd positions;
  Eigen::VectorXd velocities;
};
std::optional<ArmState> armStateFromJointState(const comms::msg::JointState& message,
                                               const std::vector<std::string>& joint_names);

/// \brief The arm counts as arrived at `goal` when every joint is within `position_tolerance`
/// (rad) and moves slower than `velocity_tolerance` (rad/s).
struct ArrivalTolerance {
  double position = 0.02;
  double velocity = 0.05;
};
bool hasArrived(const ArmState& state, const Eigen::VectorXd& goal, const ArrivalTolerance& tol);

/// \brief Largest |a − b| over the joints (∞ for different sizes).
double maxJointDistance(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

}  // namespace pats::executor
