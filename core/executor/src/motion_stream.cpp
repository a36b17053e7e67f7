#include "pats/executor/motion_stream.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pats::executor {

namespace {

Eigen::VectorXd velocityAt(const motion::Trajectory& m, std::size_t k, Eigen::Index dof) {
  return k < m.velocities.size() ? m.velocities[k] : Eigen::VectorXd::Zero(dof);
}

Eigen::VectorXd accelerationAt(const motion::Trajectory& m, std::size_t k, Eigen::Index dof) {
  return k < m.accelerations.size() ? m.accelerations[k] : Eigen::VectorXd::Zero(dof);
}

void append(motion::Trajectory& out, double t, const MotionSample& s) {
  out.times.push_back(t);
  out.positions.push_back(s.position);
  out.velocities.push_back(s.velocity);
  out.accelerations.push_back(s.acceleration);
}

}  // namespace

MotionSample sampleMotion(const motion::Trajectory& m, double t) {
  if (m.positions.empty() || m.times.size() != m.positions.size()) {
    throw std::invalid_argument("sampleMotion: the motion has no timed waypoints");
  }
  const Eigen::Index dof = m.positions.front().size();
  const bool hermite = m.velocities.size() == m.positions.size();
  if (m.positions.size() == 1 || t <= m.times.front()) {
    return {m.positions.front(), velocityAt(m, 0, dof), accelerationAt(m, 0, dof)};
  }
  if (t >= m.times.back()) {
    const std::size_t last = m.positions.size() - 1;
    return {m.positions[last], velocityAt(m, last, dof), accelerationAt(m, last, dof)};
  }
  const auto upper = std::upper_bound(m.times.begin(), m.times.end(), t);
  const auto k = static_cast<std::size_t>(upper - m.times.begin()) - 1;
  const double h = m.times[k + 1] - m.times[k];
  const double s = h > 0.0 ? (t - m.times[k]) / h : 1.0;
  const Eigen::VectorXd& p0 = m.positions[k];
  const Eigen::VectorXd& p1 = m.positions[k + 1];
  MotionSample out;
  out.acceleration = (1.0 - s) * accelerationAt(m, k, dof) + s * accelerationAt(m, k + 1, dof);
  if (!hermite || h <= 0.0) {
    out.position = p0 + s * (p1 - p0);
    out.velocity = h > 0.0 ? Eigen::VectorXd((p1 - p0) / h) : Eigen::VectorXd::Zero(dof);
    return out;
  }
  const Eigen::VectorXd m0 = m.velocities[k] * h;
  const Eigen::VectorXd m1 = m.velocities[k + 1] * h;
  const double s2 = s * s;
  const double s3 = s2 * s;
  out.position = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
  out.velocity =
      ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1) / h;
  return out;
}

motion::Trajectory stopTail(const Eigen::VectorXd& position, const Eigen::VectorXd& velocity,
                            const Eigen::VectorXd& max_deceleration, double sample_period) {
  if (position.size() != velocity.size() || position.size() != max_deceleration.size()) {
    throw std::invalid_argument("stopTail: position, velocity and deceleration sizes differ");
  }
  if ((max_deceleration.array() <= 0.0).any() || !max_deceleration.allFinite()) {
    throw std::invalid_argument("stopTail: every deceleration limit must be positive");
  }
  const Eigen::Index dof = position.size();
  // The time the slowest joint needs; every joint decelerates uniformly over it.
  double duration = 0.0;
  for (Eigen::Index j = 0; j < dof; ++j) duration = std::max(duration, std::abs(velocity[j]) / max_deceleration[j]);
  motion::Trajectory tail;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(dof);
  if (duration < 1e-6) {
    tail.times = {0.0};
    tail.positions = {position};
    tail.velocities = {zero};
    tail.accelerations = {zero};
    return tail;
  }
  const Eigen::VectorXd deceleration = -velocity / duration;
  const int steps = std::max(2, static_cast<int>(std::ceil(duration / std::max(sample_period, 1e-3))));
  for (int i = 0; i <= steps; ++i) {
    const double t = duration * i / steps;
    tail.times.push_back(t);
    tail.positions.push_back(position + velocity * t + 0.5 * deceleration * t * t);
    tail.velocities.push_back(i == steps ? zero : Eigen::VectorXd(velocity + deceleration * t));
    tail.accelerations.push_back(i == steps ? zero : deceleration);
  }
  return tail;
}

MotionChunk motionChunk(const motion::Trajectory& m, double from, const StreamParams& params,
                        const Eigen::VectorXd& max_deceleration) {
  if (m.positions.empty()) throw std::invalid_argument("motionChunk: empty motion");
  if (!(from >= 0.0)) throw std::invalid_argument("motionChunk: negative start");
  const double end = m.duration();
  MotionChunk chunk;
  chunk.from = std::min(from, end);
  chunk.until = std::min(chunk.from + params.horizon, end);
  chunk.reachesEnd = chunk.until >= end;
  motion::Trajectory& out = chunk.trajectory;
  append(out, 0.0, sampleMotion(m, chunk.from));
  for (std::size_t k = 0; k < m.times.size(); ++k) {
    // Waypoints strictly inside, kept off the ends by a millisecond so no two points coincide.
    if (m.times[k] > chunk.from + 1e-3 && m.times[k] < chunk.until - 1e-3) {
      append(out, m.times[k] - chunk.from,
             {m.positions[k], velocityAt(m, k, m.positions[k].size()), accelerationAt(m, k, m.positions[k].size())});
    }
  }
  const MotionSample last = sampleMotion(m, chunk.until);
  if (chunk.until > chunk.from) append(out, chunk.until - chunk.from, last);
  if (chunk.reachesEnd) return chunk;
  const motion::Trajectory tail =
      stopTail(last.position, last.velocity, params.decelerationScale * max_deceleration);
  const double offset = out.times.back();
  for (std::size_t i = 1; i < tail.times.size(); ++i) {
    append(out, offset + tail.times[i], {tail.positions[i], tail.velocities[i], tail.accelerations[i]});
  }
  return chunk;
}

}  // namespace pats::executor
