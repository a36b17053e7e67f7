#include "pats/executor/trajectory_building.hpp"

#include <cmath>
#include <limits>

namespace pats::executor {

std::optional<ArmState> armStateFromJointState(const JointStateReading& reading,
                                               const std::vector<std::string>& joint_names) {
  const std::vector<std::string>& names = reading.names;
  const std::vector<double>& positions = reading.positions;
  const std::vector<double>& velocities = reading.velocities;
  if (positions.size() != names.size()) return std::nullopt;
  const bool with_velocity = velocities.size() == names.size();
  ArmState state;
  const auto n = static_cast<Eigen::Index>(joint_names.size());
  state.positions = Eigen::VectorXd::Zero(n);
  state.velocities = Eigen::VectorXd::Zero(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    bool found = false;
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] != joint_names[static_cast<std::size_t>(j)]) continue;
      state.positions[j] = positions[i];
      if (with_velocity) state.velocities[j] = velocities[i];
      found = true;
      break;
    }
    if (!found) return std::nullopt;
  }
  if (!state.positions.allFinite() || !state.velocities.allFinite()) return std::nullopt;
  return state;
}

bool hasArrived(const ArmState& state, const Eigen::VectorXd& goal, const ArrivalTolerance& tol) {
  if (state.positions.size() != goal.size()) return false;
  return maxJointDistance(state.positions, goal) <= tol.position &&
         (state.velocities.size() == 0 || state.velocities.cwiseAbs().maxCoeff() <= tol.velocity);
}

double maxJointDistance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  if (a.size() == 0) return 0.0;
  return (a - b).cwiseAbs().maxCoeff();
}

}  // namespace pats::executor
