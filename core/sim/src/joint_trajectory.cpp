#include "pats/sim/joint_trajectory.hpp"

#include <cmath>
#include <sstream>

#include "pats/sim/sim_error.hpp"

namespace pats::sim {
namespace {

// Round-off allowance on limits, so a trajectory planned exactly at a limit is accepted.
constexpr double kLimitSlackRad = 1e-6;

[[noreturn]] void reject(const std::string& what) { throw SimError("bad trajectory: " + what); }

bool allFinite(const std::vector<double>& values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

void rejectAbove(const std::string& where, const std::string& joint, const char* what, double value,
                 const char* unit, double limit) {
  std::ostringstream msg;
  msg << where << joint << " " << what << " " << value << " " << unit << ", above its limit "
      << limit << " " << unit;
  reject(msg.str());
}

}  // namespace

std::pair<double, double> hermiteEndAccelerations(double q0, double v0, double q1, double v1,
                                                  double duration) {
  const double h = duration;
  const double dq = q1 - q0;
  return {(6.0 * dq - 2.0 * h * (2.0 * v0 + v1)) / (h * h),
          (-6.0 * dq + 2.0 * h * (v0 + 2.0 * v1)) / (h * h)};
}

JointTrajectory normalizeTrajectory(const JointTrajectory& trajectory, const JointLimits& limits,
                                    const TrajectoryJunction& from) {
  const std::size_t n = limits.names.size();
  if (trajectory.points.empty()) reject("no points");
  if (trajectory.joint_names.size() != n) {
    reject(std::to_string(trajectory.joint_names.size()) + " joint names, the arm has " + std::to_string(n));
  }
  if (from.positions.size() != n || (!from.velocities.empty() && from.velocities.size() != n) ||
      !std::isfinite(from.elapsed_s) || from.elapsed_s < 0.0) {
    reject("internal: the junction has the wrong size or time");
  }
  // column[j] = index in the trajectory of limits joint j.
  std::vector<std::size_t> column(n, n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& name = trajectory.joint_names[k];
    std::size_t j = 0;
    while (j < n && limits.names[j] != name) ++j;
    if (j == n) reject("unknown joint '" + name + "'");
    if (column[j] != n) reject("joint '" + name + "' named twice");
    column[j] = k;
  }

  JointTrajectory out;
  out.joint_names = limits.names;
  const bool check_acceleration = limits.max_acceleration.size() == n;
  // The segment each point ends: from the previous point, or for the first point to come from
  // the junction. A skipped first point ends no segment that is followed or sent.
  bool has_previous = false;
  double previous_time = 0.0;
  std::vector<double> previous;
  std::vector<double> previous_velocity;
  for (std::size_t p = 0; p < trajectory.points.size(); ++p) {
    const auto& point = trajectory.points[p];
    const std::string where = "point " + std::to_string(p) + ": ";
    if (point.positions.size() != n) {
      reject(where + std::to_string(point.positions.size()) + " positions for " + std::to_string(n) + " joints");
    }
    if (!point.velocities.empty() && point.velocities.size() != n) {
      reject(where + std::to_string(point.velocities.size()) + " velocities for " + std::to_string(n) + " joints");
    }
    if (!point.accelerations.empty() && point.accelerations.size() != n) {
      reject(where + std::to_string(point.accelerations.size()) + " accelerations for " + std::to_string(n) + " joints");
    }
    if (!allFinite(point.positions) || !allFinite(point.velocities) ||
        !allFinite(point.accelerations) || !std::isfinite(point.time_from_start)) {
      reject(where + "non-finite value");
    }
    if (point.time_from_start < 0.0) reject(where + "negative time_from_start");
    if (p > 0 && point.time_from_start <= previous_time) reject(where + "time_from_start not increasing");
    if (p > 0 && point.velocities.empty() != trajectory.points[0].velocities.empty()) {
      reject(where + "velocities given for some points only");
    }
    const bool to_come = point.time_from_start > from.elapsed_s;
    if (to_come && out.points.empty()) {
      // The first point to come is reached from the junction.
      has_previous = true;
      previous = from.positions;
      previous_velocity = from.velocities.empty() ? std::vector<double>(n, 0.0) : from.velocities;
      previous_time = from.elapsed_s;
    }
    JointTrajectoryPoint reordered;
    reordered.time_from_start = point.time_from_start;
    reordered.positions.resize(n);
    if (!point.velocities.empty()) reordered.velocities.resize(n);
    if (!point.accelerations.empty()) reordered.accelerations.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
      const double q = point.positions[column[j]];
      if (q < limits.lower[j] - kLimitSlackRad || q > limits.upper[j] + kLimitSlackRad) {
        std::ostringstream msg;
        msg << where << limits.names[j] << " = " << q << " rad outside [" << limits.lower[j] << ", "
            << limits.upper[j] << "]";
        reject(msg.str());
      }
      reordered.positions[j] = q;
      if (!point.velocities.empty()) reordered.velocities[j] = point.velocities[column[j]];
      if (!point.accelerations.empty()) reordered.accelerations[j] = point.accelerations[column[j]];
      const double dt = point.time_from_start - previous_time;
      const double speed_limit = limits.max_velocity[j] * (1.0 + kLimitSlack);
      if (has_previous && dt > 0.0 && std::abs(q - previous[j]) / dt > speed_limit) {
        std::ostringstream msg;
        msg << where << limits.names[j] << " would move at " << std::abs(q - previous[j]) / dt
            << " rad/s, above its limit " << limits.max_velocity[j] << " rad/s";
        reject(msg.str());
      }
      if (!point.velocities.empty() && std::abs(reordered.velocities[j]) > speed_limit) {
        rejectAbove(where, limits.names[j], "velocity", reordered.velocities[j], "rad/s",
                    limits.max_velocity[j]);
      }
      if (check_acceleration) {
        const double acceleration_limit = limits.max_acceleration[j] * (1.0 + kLimitSlack);
        if (!point.accelerations.empty() &&
            std::abs(reordered.accelerations[j]) > acceleration_limit) {
          rejectAbove(where, limits.names[j], "acceleration", reordered.accelerations[j],
                      "rad/s²", limits.max_acceleration[j]);
        }
        if (limits.check_interpolated_acceleration && has_previous && !point.velocities.empty() &&
            dt > 0.0) {
          const auto [start, end] = hermiteEndAccelerations(previous[j], previous_velocity[j], q,
                                                            reordered.velocities[j], dt);
          const double worst = std::abs(start) > std::abs(end) ? start : end;
          if (std::abs(worst) > acceleration_limit) {
            rejectAbove(where, limits.names[j], "would accelerate at", worst, "rad/s²",
                        limits.max_acceleration[j]);
          }
        }
      }
    }
    has_previous = true;
    previous = reordered.positions;
    previous_velocity =
        reordered.velocities.empty() ? std::vector<double>(n, 0.0) : reordered.velocities;
    previous_time = point.time_from_start;
    if (to_come) out.points.push_back(std::move(reordered));
  }
  if (out.points.empty()) {
    std::ostringstream msg;
    msg << "every point has passed (the last at " << trajectory.points.back().time_from_start
        << " s, the trajectory is " << from.elapsed_s << " s old)";
    reject(msg.str());
  }
  return out;
}

JointTrajectory normalizeTrajectory(const JointTrajectory& trajectory, const JointLimits& limits,
                                    const std::vector<double>& current) {
  if (current.size() != limits.names.size()) reject("internal: current state has the wrong size");
  return normalizeTrajectory(trajectory, limits, TrajectoryJunction{current, {}, 0.0});
}

}  // namespace pats::sim
