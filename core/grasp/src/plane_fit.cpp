#include "pats/grasp/plane_fit.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

namespace pats::grasp {

namespace {
// Below this |n| the three samples are collinear and give no plane.
constexpr double kDegenerateNormal = 1e-9;
// Least-squares refinement rounds after RANSAC (re-collect inliers, refit).
constexpr int kRefinementRounds = 2;

std::vector<std::size_t> collectInliers(const std::vector<Eigen::Vector3d>& points,
                                        const Plane& plane, double threshold) {
  std::vector<std::size_t> inliers;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].allFinite() && std::abs(plane.signedDistance(points[i])) <= threshold)
      inliers.push_back(i);
  }
  return inliers;
}
}  // namespace

void Plane::orientTowards(const Eigen::Vector3d& viewpoint) {
  if (signedDistance(viewpoint) < 0.0) {
    normal = -normal;
    offset = -offset;
  }
}

Plane leastSquaresPlane(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  Plane plane;
  plane.normal = solver.eigenvectors().col(0).normalized();
  plane.offset = -plane.normal.dot(mean);
  return plane;
}

Outcome<PlaneFit> fitPlane(const std::vector<Eigen::Vector3d>& points,
                           const PlaneFitParams& params, const Eigen::Vector3d* through) {
  std::vector<std::size_t> finite;
  finite.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].allFinite()) finite.push_back(i);
  }
  const std::size_t needed = std::max<std::size_t>(3, params.minInliers);
  if (finite.size() < needed) {
    return reject(RejectionCode::TooFewPoints,
                  "only " + std::to_string(finite.size()) + " valid points to fit a plane (need " +
                      std::to_string(needed) + ")");
  }
  std::mt19937 rng(params.seed);
  std::uniform_int_distribution<std::size_t> pick(0, finite.size() - 1);
  Plane best;
  std::size_t bestCount = 0;
  int iterationsNeeded = params.maxIterations;
  for (int it = 0; it < iterationsNeeded && it < params.maxIterations; ++it) {
    const std::size_t a = finite[pick(rng)], b = finite[pick(rng)], c = finite[pick(rng)];
    if (a == b || b == c || a == c) continue;
    Eigen::Vector3d n = (points[b] - points[a]).cross(points[c] - points[a]);
    if (n.norm() < kDegenerateNormal) continue;
    Plane candidate;
    candidate.normal = n.normalized();
    candidate.offset = -candidate.normal.dot(points[a]);
    if (through && std::abs(candidate.signedDistance(*through)) > params.inlierDistance) continue;
    std::size_t count = 0;
    for (std::size_t i : finite) {
      if (std::abs(candidate.signedDistance(points[i])) <= params.inlierDistance) ++count;
    }
    if (count > bestCount) {
      bestCount = count;
      best = candidate;
      const double ratio = static_cast<double>(count) / static_cast<double>(finite.size());
      const double pAllInliers = std::pow(ratio, 3.0);
      if (pAllInliers >= 1.0) break;
      const double neededIterations =
          std::log(1.0 - params.confidence) / std::log(1.0 - std::max(pAllInliers, 1e-12));
      iterationsNeeded = static_cast<int>(std::min<double>(neededIterations + 1.0, params.maxIterations));
    }
  }
  if (bestCount < needed) {
    return reject(RejectionCode::PlaneFitFailed,
                  "no plane found: best candidate has " + std::to_string(bestCount) +
                      " supporting points (need " + std::to_string(needed) + ")");
  }
  PlaneFit fit;
  fit.plane = best;
  fit.inliers = collectInliers(points, best, params.inlierDistance);
  for (int round = 0; round < kRefinementRounds && fit.inliers.size() >= 3; ++round) {
    std::vector<Eigen::Vector3d> support;
    support.reserve(fit.inliers.size());
    for (std::size_t i : fit.inliers) support.push_back(points[i]);
    const Plane refined = leastSquaresPlane(support);
    if (through && std::abs(refined.signedDistance(*through)) > params.inlierDistance) break;
    auto refinedInliers = collectInliers(points, refined, params.inlierDistance);
    if (refinedInliers.size() < fit.inliers.size()) break;  // refinement must not lose support
    fit.plane = refined;
    fit.inliers = std::move(refinedInliers);
  }
  double sum = 0.0;
  for (std::size_t i : fit.inliers) sum += std::pow(fit.plane.signedDistance(points[i]), 2);
  fit.rmsResidual = fit.inliers.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(fit.inliers.size()));
  return fit;
}

}  // namespace pats::grasp
