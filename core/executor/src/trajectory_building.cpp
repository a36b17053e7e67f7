#include "pats/executor/trajectory_building.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>

namespace pats::executor {

namespace {
void assignVector(dds_sequence_double& seq, const Eigen::VectorXd& v) {
  comms::assignSequence(seq, std::span<const double>(v.data(), static_cast<std::size_t>(v.size())));
}
}  // namespace

comms::Message<comms::msg::JointTrajectory> toJointTrajectory(
    const motion::Trajectory& trajectory, const std::vector<std::string>& joint_names,
    comms::Clock::time_point stamp, std::string_view frame_id) {
  comms::Message<comms::msg::JointTrajectory> message;
  fillJointTrajectory(*message, trajectory, joint_names, stamp, frame_id);
  return message;
}

void fillJointTrajectory(comms::msg::JointTrajectory& out, const motion::Trajectory& trajectory,
                         const std::vector<std::string>& joint_names,
                         comms::Clock::time_point stamp, std::string_view frame_id) {
  comms::msg::JointTrajectory* message = &out;
  comms::setHeader(message->header_, stamp, frame_id);
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < trajectory.positions.size(); ++i) {
    if (static_cast<std::size_t>(trajectory.positions[i].size()) != joint_names.size()) {
      throw std::invalid_argument("trajectory waypoint " + std::to_string(i) + " has " +
                                  std::to_string(trajectory.positions[i].size()) +
                                  " joints, expected " + std::to_string(joint_names.size()));
    }
    if (i < trajectory.times.size() && trajectory.times[i] > 0.0) kept.push_back(i);
  }
  if (kept.empty()) return;
  comms::assignStrings(message->joint_names_, joint_names);
  comms::allocateStructSequence(message->points_, kept.size());
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const std::size_t i = kept[k];
    auto& point = message->points_._buffer[k];
    assignVector(point.positions_, trajectory.positions[i]);
    if (i < trajectory.velocities.size()) assignVector(point.velocities_, trajectory.velocities[i]);
    if (i < trajectory.accelerations.size()) {
      assignVector(point.accelerations_, trajectory.accelerations[i]);
    }
    point.time_from_start_ = comms::toDurationMsg(std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(trajectory.times[i])));
  }
}

comms::Message<comms::msg::JointTrajectory> stopTrajectory(comms::Clock::time_point stamp,
                                                           std::string_view frame_id) {
  comms::Message<comms::msg::JointTrajectory> message;
  comms::setHeader(message->header_, stamp, frame_id);
  return message;
}

std::optional<ArmState> armStateFromJointState(const comms::msg::JointState& message,
                                               const std::vector<std::string>& joint_names) {
  const std::vector<std::string> names = comms::viewStrings(message.name_);
  const auto positions = comms::viewSequence(message.position_);
  const auto velocities = comms::viewSequence(message.velocity_);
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
