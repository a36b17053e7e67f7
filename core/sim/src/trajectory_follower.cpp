#include "pats/sim/trajectory_follower.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace pats::sim {
namespace {

double maxAbsDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
    worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

}  // namespace

void TrajectoryFollower::end(TrajectoryStatus status, const std::vector<double>& measured,
                             const std::string& why) {
  result_.status = status;
  result_.final_error_rad =
      positions_.empty() ? 0.0 : maxAbsDifference(positions_.back(), measured);
  result_.message = why;
}

void TrajectoryFollower::hold(const std::vector<double>& positions, double now,
                              const std::string& why) {
  if (active()) end(TrajectoryStatus::kStopped, positions, why);
  times_ = {now};
  positions_ = {positions};
  velocities_ = {std::vector<double>(positions.size(), 0.0)};
  hermite_ = {false};
}

void TrajectoryFollower::replace(const JointTrajectory& trajectory, double start_time, double now,
                                 const TrajectoryTolerances& tolerances) {
  if (times_.empty() || trajectory.points.empty()) return;
  const double junction_time = std::max(start_time, now);
  const Setpoint junction = setpoint(junction_time);
  // The segment that ends at the junction keeps the shape of the one it cuts (a cubic or a line
  // is fixed by its end values and slopes); past the last knot the hold is a constant line.
  const auto cut = std::lower_bound(times_.begin(), times_.end(), junction_time);
  const bool inside = cut != times_.begin() && junction_time < times_.back();
  const bool junction_hermite = inside && hermite_[static_cast<std::size_t>(cut - times_.begin())];
  // Keep the knots the setpoint needs from now until the junction: the last one at or before
  // now and the later ones before the junction.
  std::size_t first = 0;
  while (first + 1 < times_.size() && times_[first + 1] <= now) ++first;
  std::vector<double> times;
  std::vector<std::vector<double>> positions, velocities;
  std::vector<bool> hermite;
  for (std::size_t k = first; k < times_.size() && times_[k] < junction_time; ++k) {
    times.push_back(times_[k]);
    positions.push_back(std::move(positions_[k]));
    velocities.push_back(std::move(velocities_[k]));
    hermite.push_back(hermite_[k]);
  }
  times.push_back(junction_time);
  positions.push_back(junction.positions);
  velocities.push_back(junction.velocities);
  hermite.push_back(junction_hermite);
  const bool with_velocities = !trajectory.points.front().velocities.empty();
  for (const auto& point : trajectory.points) {
    const double t = start_time + point.time_from_start;
    if (t <= times.back()) continue;  // passed (normalizeTrajectory leaves none but round-off)
    times.push_back(t);
    positions.push_back(point.positions);
    velocities.push_back(with_velocities ? point.velocities
                                         : std::vector<double>(point.positions.size(), 0.0));
    hermite.push_back(with_velocities);
  }
  times_ = std::move(times);
  positions_ = std::move(positions);
  velocities_ = std::move(velocities);
  hermite_ = std::move(hermite);
  tolerances_ = tolerances;
  if (active()) {
    ++result_.trajectories;
  } else {
    result_ = TrajectoryResult{};
    result_.status = TrajectoryStatus::kExecuting;
    result_.trajectories = 1;
  }
}

void TrajectoryFollower::holdSetpoint(double now) {
  if (times_.empty()) return;
  hold(setpoint(now).positions, now, "held by an empty trajectory");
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
    if (!hermite_[k + 1]) {
      out.positions[j] = p0 + s * (p1 - p0);
      out.velocities[j] = (p1 - p0) / h;
      continue;
    }
    // Cubic Hermite basis on s in [0, 1]; velocities scale with the segment duration h.
    const double m0 = velocities_[k][j] * h;
    const double m1 = velocities_[k + 1][j] * h;
    const double s2 = s * s;
    const double s3 = s2 * s;
    out.positions[j] = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 +
                       (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
    out.velocities[j] = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 +
                         (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1) /
                        h;
  }
  return out;
}

void TrajectoryFollower::update(double now, const std::vector<double>& measured) {
  if (!active()) return;
  const auto desired = setpoint(now);
  const double error = maxAbsDifference(desired.positions, measured);
  result_.max_path_error_rad = std::max(result_.max_path_error_rad, error);
  if (error > tolerances_.path_rad) {
    std::ostringstream msg;
    msg << "tracking error " << error << " rad exceeds the path tolerance " << tolerances_.path_rad
        << " rad (blocked?)";
    end(TrajectoryStatus::kAborted, measured, msg.str());
    hold(measured, now);
    return;
  }
  if (now < times_.back()) return;
  const double goal_error = maxAbsDifference(positions_.back(), measured);
  if (goal_error <= tolerances_.goal_rad) {
    end(TrajectoryStatus::kSucceeded, measured, "goal reached");
  } else if (now > times_.back() + tolerances_.goal_time_s) {
    std::ostringstream msg;
    msg << "goal not reached within " << tolerances_.goal_time_s << " s (error " << goal_error
        << " rad)";
    end(TrajectoryStatus::kAborted, measured, msg.str());
    hold(measured, now);
  }
}

void TrajectoryFollower::stop(const std::vector<double>& measured, double now) {
  hold(measured, now);
}

}  // namespace pats::sim
