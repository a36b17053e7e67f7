#pragma once
// 2-D convex hull and its minimal extent (rotating calipers) for top grasps.

#include <vector>

#include <Eigen/Core>

namespace pats::grasp {

/// \brief Convex hull of 2-D points (Andrew's monotone chain), counter-clockwise, no repeated
/// or collinear vertices. Fewer than 3 distinct points give those points back.
[[nodiscard]] std::vector<Eigen::Vector2d> convexHull2d(std::vector<Eigen::Vector2d> points);

/// \brief The hull's narrowest direction: the jaws close along `direction`.
struct MinimalExtent {
  double width = 0.0;                               ///< extent along `direction` (units of input)
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  ///< unit, perpendicular to a hull edge
  double minProjection = 0.0;  ///< smallest hull projection onto `direction`
  double maxProjection = 0.0;  ///< largest; the centre of the extent is their mean
  [[nodiscard]] double centre() const { return 0.5 * (minProjection + maxProjection); }
};

/// \brief Minimal width of a convex polygon (counter-clockwise, as convexHull2d returns) by
/// rotating calipers: the minimum over edges of the largest distance of a vertex to the edge's
/// line. A hull of one point has width 0; of two points, width 0 across the segment.
[[nodiscard]] MinimalExtent minimalExtent(const std::vector<Eigen::Vector2d>& hull);

}  // namespace pats::grasp
