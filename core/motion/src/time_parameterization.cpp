#include "pats/motion/time_parameterization.hpp"

#include <algorithm>
#include <cmath>

namespace pats::motion {

namespace {
// Waypoints closer than this (∞-norm) are the same configuration.
constexpr double kSamePoint = 1e-9;
// Slow-down factors slightly above the exact ratio so the loop ends in finitely many passes.
constexpr double kSlowDownMargin = 1.0 + 1e-6;
// Largest stretch of a segment per pass (small steps keep the ramps close to time-optimal).
constexpr double kMaxStretch = 1.25;
// Neighbouring segments within this relative difference count as equally fast.
constexpr double kSimilarDurations = 0.01;

// Waypoint accelerations for durations T: a_k = (v_k − v_{k−1}) / ((T_{k−1} + T_k) / 2),
// with rest before the first and after the last segment.
std::vector<Eigen::VectorXd> waypointAccelerations(const std::vector<Eigen::VectorXd>& q,
                                                   const std::vector<double>& T) {
  const std::size_t n = T.size();
  std::vector<Eigen::VectorXd> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = (q[i + 1] - q[i]) / T[i];
  std::vector<Eigen::VectorXd> a(n + 1);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(q.front().size());
  for (std::size_t k = 0; k <= n; ++k) {
    const Eigen::VectorXd& before = k == 0 ? zero : v[k - 1];
    const Eigen::VectorXd& after = k == n ? zero : v[k];
    const double span = 0.5 * ((k == 0 ? 0.0 : T[k - 1]) + (k == n ? 0.0 : T[k]));
    a[k] = (after - before) / span;
  }
  return a;
}

double ratio(const Eigen::VectorXd& value, const Eigen::VectorXd& limit) {
  return value.cwiseAbs().cwiseQuotient(limit).maxCoeff();
}
}  // namespace

double JointPath::length() const {
  double sum = 0.0;
  for (std::size_t i = 1; i < waypoints.size(); ++i) sum += (waypoints[i] - waypoints[i - 1]).norm();
  return sum;
}

Trajectory timeParameterize(const JointPath& path, const std::vector<JointLimit>& limits,
                            const TimingParams& params) {
  Trajectory trajectory;
  if (path.waypoints.empty()) return trajectory;
  const auto dof = static_cast<Eigen::Index>(limits.size());
  Eigen::VectorXd vmax(dof), amax(dof);
  for (Eigen::Index j = 0; j < dof; ++j) {
    vmax[j] = limits[static_cast<std::size_t>(j)].maxVelocity * params.velocityScale;
    amax[j] = limits[static_cast<std::size_t>(j)].maxAcceleration * params.accelerationScale;
  }
  // Densify; drop repeats.
  std::vector<Eigen::VectorXd> q{path.waypoints.front()};
  for (std::size_t i = 1; i < path.waypoints.size(); ++i) {
    const Eigen::VectorXd delta = path.waypoints[i] - q.back();
    const double span = delta.lpNorm<Eigen::Infinity>();
    if (span < kSamePoint) continue;
    const int pieces = std::max(1, static_cast<int>(std::ceil(span / params.maxStep)));
    const Eigen::VectorXd from = q.back();
    for (int k = 1; k <= pieces; ++k) q.push_back(from + delta * (static_cast<double>(k) / pieces));
  }
  if (q.size() == 1) {
    trajectory.times = {0.0};
    trajectory.positions = q;
    trajectory.velocities = {Eigen::VectorXd::Zero(dof)};
    trajectory.accelerations = {Eigen::VectorXd::Zero(dof)};
    return trajectory;
  }
  const std::size_t n = q.size() - 1;
  std::vector<double> T(n);
  for (std::size_t i = 0; i < n; ++i) T[i] = ratio(q[i + 1] - q[i], vmax);  // fastest allowed
  for (int pass = 0;; ++pass) {
    const auto a = waypointAccelerations(q, T);
    bool ok = true;
    double worst = 1.0;
    for (std::size_t k = 0; k <= n; ++k) {
      const double r = ratio(a[k], amax);
      worst = std::max(worst, r);
      if (r <= 1.0) continue;
      ok = false;
      if (pass < params.maxIterations) {
        // Slow the faster neighbour (a speed change: ramp up / down) or, when both are about as
        // fast (a corner), both: stretching both by √r divides the acceleration by r.
        const double s = std::min(std::sqrt(r), kMaxStretch) * kSlowDownMargin;
        const bool hasBefore = k > 0, hasAfter = k < n;
        if (hasBefore && hasAfter && std::abs(T[k - 1] - T[k]) > kSimilarDurations * std::max(T[k - 1], T[k])) {
          T[T[k - 1] < T[k] ? k - 1 : k] *= s;
        } else {
          if (hasBefore) T[k - 1] *= s;
          if (hasAfter) T[k] *= s;
        }
      }
    }
    if (ok) break;
    if (pass >= params.maxIterations) {
      // Uniform slow-down by √worst divides every acceleration by worst: always terminates.
      for (double& t : T) t *= std::sqrt(worst) * kSlowDownMargin;
    }
  }
  const auto a = waypointAccelerations(q, T);
  trajectory.positions = q;
  trajectory.accelerations = a;
  trajectory.times.assign(q.size(), 0.0);
  trajectory.velocities.assign(q.size(), Eigen::VectorXd::Zero(dof));
  for (std::size_t i = 0; i < n; ++i) trajectory.times[i + 1] = trajectory.times[i] + T[i];
  for (std::size_t k = 1; k < n; ++k)
    trajectory.velocities[k] = 0.5 * ((q[k] - q[k - 1]) / T[k - 1] + (q[k + 1] - q[k]) / T[k]);
  return trajectory;
}

std::pair<double, double> limitRatios(const Trajectory& trajectory, const std::vector<JointLimit>& limits) {
  const auto dof = static_cast<Eigen::Index>(limits.size());
  Eigen::VectorXd vmax(dof), amax(dof);
  for (Eigen::Index j = 0; j < dof; ++j) {
    vmax[j] = limits[static_cast<std::size_t>(j)].maxVelocity;
    amax[j] = limits[static_cast<std::size_t>(j)].maxAcceleration;
  }
  if (trajectory.positions.size() < 2) return {0.0, 0.0};
  std::vector<double> T;
  for (std::size_t i = 1; i < trajectory.times.size(); ++i) T.push_back(trajectory.times[i] - trajectory.times[i - 1]);
  double rv = 0.0, ra = 0.0;
  for (std::size_t i = 0; i < T.size(); ++i)
    rv = std::max(rv, ratio((trajectory.positions[i + 1] - trajectory.positions[i]) / T[i], vmax));
  for (const auto& a : waypointAccelerations(trajectory.positions, T)) ra = std::max(ra, ratio(a, amax));
  return {rv, ra};
}

}  // namespace pats::motion
