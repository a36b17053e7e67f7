#include "pats/grasp/convex_hull_2d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pats::grasp {

namespace {
double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}
// Edges shorter than this (relative to the hull) carry no direction.
constexpr double kMinEdgeLength = 1e-12;
}  // namespace

std::vector<Eigen::Vector2d> convexHull2d(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (const auto& p : points) {  // lower hull
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i > 0; --i) {  // upper hull
    const auto& p = points[i - 1];
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  hull.resize(k - 1);
  return hull;
}

MinimalExtent minimalExtent(const std::vector<Eigen::Vector2d>& hull) {
  MinimalExtent best;
  if (hull.empty()) return best;
  if (hull.size() == 1) {
    best.minProjection = best.maxProjection = best.direction.dot(hull[0]);
    return best;
  }
  if (hull.size() == 2) {
    const Eigen::Vector2d edge = hull[1] - hull[0];
    if (edge.norm() > kMinEdgeLength) best.direction = Eigen::Vector2d(-edge.y(), edge.x()).normalized();
    best.minProjection = best.maxProjection = best.direction.dot(hull[0]);
    return best;
  }
  best.width = std::numeric_limits<double>::infinity();
  const std::size_t n = hull.size();
  std::size_t antipode = 1;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % n];
    const Eigen::Vector2d edge = b - a;
    const double length = edge.norm();
    if (length < kMinEdgeLength) continue;
    // Inward normal of a counter-clockwise edge.
    const Eigen::Vector2d normal(-edge.y() / length, edge.x() / length);
    // Advance the antipodal vertex while it gets farther from the edge (the calipers turn).
    while (normal.dot(hull[(antipode + 1) % n] - a) >= normal.dot(hull[antipode] - a)) {
      antipode = (antipode + 1) % n;
      if (antipode == i) break;
    }
    const double width = normal.dot(hull[antipode] - a);
    if (width < best.width) {
      best.width = width;
      best.direction = normal;
      best.minProjection = normal.dot(a);
      best.maxProjection = best.minProjection + width;
    }
  }
  return best;
}

}  // namespace pats::grasp
