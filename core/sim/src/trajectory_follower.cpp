#include "pats/sim/trajectory_follower.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace pats::sim {
namespace {

double maxAbsDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

}  // namespace

void TrajectoryFollower::start(const JointTrajectory& trajectory, const std::vector<double>& current,
                               double now, const TrajectoryTolerances& tolerances) {
  tolerances_ = tolerances;
  times_.clear();
  positions_.clear();
  velocities_.clear();
  hermite_ = !trajectory.points.front().velocities.empty();
  const std::vector<double> zero(current.size(), 0.0);
  if (trajectory.points.front().time_from_start > 0.0) {
    times_.push_back(now);
    positions_.push_back(current);
    velocities_.push_back(zero);
  }
  for (const auto& point : trajectory.points) {
    times_.push_back(now + point.time_from_start);
    positions_.push_back(point.positions);
    velocities_.push_back(hermite_ ? point.velocities : zero);
  }
  result_ = TrajectoryResult{};
  result_.status = TrajectoryStatus::kExecuting;
}

TrajectoryFollower::Setpoint TrajectoryFollower::setpoint(double now) const {
  Setpoint out;
  if (times_.empty()) return out;
  const std::size_t n = positions_.front().size();
  if (now >= times_.back() || times_.size() == 1) {
    out.positions = positions_.back();
    out.velocities.assign(n, 0.0);
    return out;
  }
  if (now <= times_.front()) {
    out.positions = positions_.front();
    out.velocities = velocities_.front();
    return out;
  }
  const auto upper = std::upper_bound(times_.begin(), times_.end(), now);
  const auto k = static_cast<std::size_t>(upper - times_.begin()) - 1;
  const double t0 = times_[k];
  const double h = times_[k + 1] - t0;
  const double s = (now - t0) / h;
  out.positions.resize(n);
  out.velocities.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double p0 = positions_[k][j];
    const double p1 = positions_[k + 1][j];
    if (!hermite_) {
      out.positions[j] = p0 + s * (p1 - p0);
      out.velocities[j] = (p1 - p0) / h;
      continue;
    }
    // Cubic Hermite basis on s in [0, 1]; velocities scale with the segment duration h.
    const double m0 = velocities_[k][j] * h;
    const double m1 = velocities_[k + 1][j] * h;
    const double s2 = s * s;
    const double s3 = s2 * s;
    out.positions[j] = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 +
                       (s3 - s2) * m1;
    out.velocities[j] = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 +
                         (3 * s2 - 2 * s) * m1) / h;
  }
  return out;
}

void TrajectoryFollower::update(double now, const std::vector<double>& measured) {
  if (!active()) return;
  const auto desired = setpoint(now);
  const double error = maxAbsDifference(desired.positions, measured);
  result_.max_path_error_rad = std::max(result_.max_path_error_rad, error);
  const double goal_error = maxAbsDifference(positions_.back(), measured);
  if (error > tolerances_.path_rad) {
    result_.status = TrajectoryStatus::kAborted;
    result_.final_error_rad = goal_error;
    std::ostringstream msg;
    msg << "tracking error " << error << " rad exceeds the path tolerance " << tolerances_.path_rad
        << " rad (blocked?)";
    result_.message = msg.str();
    return;
  }
  if (now < times_.back()) return;
  if (goal_error <= tolerances_.goal_rad) {
    result_.status = TrajectoryStatus::kSucceeded;
    result_.final_error_rad = goal_error;
    result_.message = "goal reached";
  } else if (now > times_.back() + tolerances_.goal_time_s) {
    result_.status = TrajectoryStatus::kAborted;
    result_.final_error_rad = goal_error;
    std::ostringstream msg;
    msg << "goal not reached within " << tolerances_.goal_time_s << " s (error " << goal_error << " rad)";
    result_.message = msg.str();
  }
}

void TrajectoryFollower::stop(const std::vector<double>& measured) {
  if (!active()) return;
  result_.status = TrajectoryStatus::kStopped;
  result_.final_error_rad = maxAbsDifference(positions_.back(), measured);
  result_.message = "stopped on command";
}

}  // namespace pats::sim
