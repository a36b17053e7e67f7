#include "motion_chunks.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pats::sim::test {

QuinticMotion::QuinticMotion(std::vector<double> start, std::vector<double> goal, double duration_s)
    : start_(std::move(start)), goal_(std::move(goal)), duration_(duration_s) {
  if (start_.size() != goal_.size() || !(duration_ > 0.0))
    throw std::invalid_argument("bad motion");
}

JointSample QuinticMotion::at(double t) const {
  const double s = std::clamp(t / duration_, 0.0, 1.0);
  const double p = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
  const double dp = 30.0 * s * s * (1.0 - 2.0 * s + s * s) / duration_;
  const double ddp = 60.0 * s * (1.0 - 3.0 * s + 2.0 * s * s) / (duration_ * duration_);
  JointSample out;
  for (std::size_t j = 0; j < start_.size(); ++j) {
    const double d = goal_[j] - start_[j];
    out.q.push_back(start_[j] + d * p);
    out.v.push_back(d * dp);
    out.a.push_back(d * ddp);
  }
  return out;
}

std::vector<JointTrajectoryPoint> stopTail(const JointSample& from,
                                           const std::vector<double>& max_acceleration,
                                           double step_s, double acceleration_fraction) {
  const std::size_t n = from.q.size();
  bool moving = false;
  for (std::size_t j = 0; j < n; ++j) moving = moving || from.v[j] != 0.0 || from.a[j] != 0.0;
  if (!moving) return {};
  // The acceleration a(t) = a0 + 2 c2 t + 3 c3 t² is largest at t = 0, at T or at its vertex.
  const auto coefficients = [&](std::size_t j, double T) {
    const double v0 = from.v[j], a0 = from.a[j];
    return std::pair{-(3.0 * v0 + 2.0 * a0 * T) / (T * T), (2.0 * v0 + a0 * T) / (T * T * T)};
  };
  const auto worstAcceleration = [&](std::size_t j, double T) {
    const auto [c2, c3] = coefficients(j, T);
    double worst = std::abs(from.a[j]);
    if (c3 != 0.0) {
      const double vertex = -c2 / (3.0 * c3);
      if (vertex > 0.0 && vertex < T)
        worst = std::max(worst, std::abs(from.a[j] + 2 * c2 * vertex + 3 * c3 * vertex * vertex));
    }
    return worst;
  };
  int steps = 1;
  for (;; ++steps) {
    const double T = steps * step_s;
    bool ok = true;
    for (std::size_t j = 0; j < n && ok; ++j)
      ok = worstAcceleration(j, T) <= acceleration_fraction * max_acceleration[j];
    if (ok) break;
    if (steps > 100000) throw std::invalid_argument("no stop tail within the limits");
  }
  const double T = steps * step_s;
  std::vector<JointTrajectoryPoint> points;
  for (int i = 1; i <= steps; ++i) {
    const double t = i * step_s;
    JointTrajectoryPoint point;
    point.time_from_start = t;
    for (std::size_t j = 0; j < n; ++j) {
      const auto [c2, c3] = coefficients(j, T);
      const double v0 = from.v[j], a0 = from.a[j];
      point.positions.push_back(from.q[j] + v0 * t + 0.5 * a0 * t * t + c2 * t * t * t / 3.0 +
                                c3 * t * t * t * t / 4.0);
      point.velocities.push_back(i == steps ? 0.0 : v0 + a0 * t + c2 * t * t + c3 * t * t * t);
      point.accelerations.push_back(i == steps ? 0.0 : a0 + 2.0 * c2 * t + 3.0 * c3 * t * t);
    }
    points.push_back(std::move(point));
  }
  return points;
}

JointTrajectory chunkOf(const QuinticMotion& motion, const std::vector<std::string>& joint_names,
                        double chunk_start_s, double horizon_s,
                        const std::vector<double>& max_acceleration, double step_s) {
  JointTrajectory chunk;
  chunk.joint_names = joint_names;
  const double end = std::min(chunk_start_s + horizon_s, motion.duration());
  const int count = static_cast<int>(std::lround((end - chunk_start_s) / step_s));
  for (int i = 1; i <= count; ++i) {
    const double tfs = i * step_s;
    const JointSample s = motion.at(chunk_start_s + tfs);
    chunk.points.push_back({s.q, s.v, tfs, s.a});
  }
  const double tail_start = count * step_s;
  for (auto point : stopTail(motion.at(chunk_start_s + tail_start), max_acceleration, step_s)) {
    point.time_from_start += tail_start;
    chunk.points.push_back(std::move(point));
  }
  return chunk;
}

double endOf(const JointTrajectory& trajectory) {
  return trajectory.points.empty() ? 0.0 : trajectory.points.back().time_from_start;
}

}  // namespace pats::sim::test
