#pragma once
// Robust plane fitting (RANSAC + least-squares refinement) on plain Eigen points.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "pats/grasp/outcome.hpp"

namespace pats::grasp {

/// \brief A plane n·x + d = 0 with |n| = 1 (frame of the points it was fitted to).
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;

  /// \brief Signed distance of p (metres), positive on the side the normal points to.
  [[nodiscard]] double signedDistance(const Eigen::Vector3d& p) const {
    return normal.dot(p) + offset;
  }
  /// \brief p projected onto the plane.
  [[nodiscard]] Eigen::Vector3d project(const Eigen::Vector3d& p) const {
    return p - signedDistance(p) * normal;
  }
  /// \brief Flips the plane so that its normal points towards `viewpoint`.
  void orientTowards(const Eigen::Vector3d& viewpoint);
};

/// \brief RANSAC settings. Defaults suit a Kinect-class sensor at about 1 m.
struct PlaneFitParams {
  double inlierDistance = 0.006;  ///< m, |distance| below which a point supports a plane
  int maxIterations = 300;        ///< RANSAC hypotheses at most
  double confidence = 0.999;      ///< stop early once an all-inlier sample is this likely
  std::size_t minInliers = 12;    ///< fewer supporting points → rejection
  std::uint32_t seed = 1;         ///< fixed seed: the fit is deterministic
};

/// \brief A fitted plane and the indices (into the input) of its inliers.
struct PlaneFit {
  Plane plane;
  std::vector<std::size_t> inliers;
  double rmsResidual = 0.0;  ///< m, over the inliers
};

/// \brief Fits the plane with most support, refined by least squares on its inliers.
/// Non-finite points are ignored. With `through`, only planes passing within inlierDistance of
/// that point are candidates (the grasp plane must hold the grasp point, not a neighbouring face).
/// Rejects (TooFewPoints / PlaneFitFailed) with a reason. Thread-safe (no shared state).
[[nodiscard]] Outcome<PlaneFit> fitPlane(const std::vector<Eigen::Vector3d>& points,
                                         const PlaneFitParams& params = {},
                                         const Eigen::Vector3d* through = nullptr);

/// \brief Least-squares plane through points (smallest principal axis); needs ≥ 3 points.
[[nodiscard]] Plane leastSquaresPlane(const std::vector<Eigen::Vector3d>& points);

}  // namespace pats::grasp
