#pragma once
/// \file
/// \brief The arm's measured state in the model's joint order, read by name from the driver's
/// joint states, and the test of "the arm has reached the end of a segment".
///
/// Units: radians, rad/s. Joint order: the ArmModel's limits() order.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace pats::executor {

/// \brief Joint states as the driver publishes them: by name, in its own order (velocities
/// may be absent).
struct JointStateReading {
  std::vector<std::string> names;
  std::vector<double> positions;   ///< rad
  std::vector<double> velocities;  ///< rad/s; empty or one per name
};

/// \brief Positions (and velocities, zero when absent) of `joint_names` in that order, read
/// from a JointStateReading by name; nullopt when a joint is missing, sizes disagree or a value
/// is not finite.
struct ArmState {
  Eigen::VectorXd positions;
  Eigen::VectorXd velocities;
};
std::optional<ArmState> armStateFromJointState(const JointStateReading& reading,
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
