#include "pats/grasp/convex_hull_2d.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

namespace pats::grasp {
namespace {

std::vector<Eigen::Vector2d> rectangle(double length, double width, double angle,
                                       const Eigen::Vector2d& centre, int perSide) {
  const Eigen::Rotation2Dd rot(angle);
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i <= perSide; ++i) {
    for (int j = 0; j <= perSide; ++j) {  // a filled grid: interior points must vanish from the hull
      const Eigen::Vector2d local(-length / 2 + length * i / perSide, -width / 2 + width * j / perSide);
      pts.push_back(centre + rot * local);
    }
  }
  return pts;
}

TEST(ConvexHull2d, RectangleGridHasFourCorners) {
  const auto hull = convexHull2d(rectangle(0.1, 0.04, 0.0, {0, 0}, 10));
  ASSERT_EQ(hull.size(), 4u);
  double area = 0.0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const auto& a = hull[i];
    const auto& b = hull[(i + 1) % hull.size()];
    area += a.x() * b.y() - b.x() * a.y();
  }
  EXPECT_NEAR(area / 2.0, 0.1 * 0.04, 1e-12);  // positive: counter-clockwise
}

TEST(ConvexHull2d, DegenerateInputs) {
  EXPECT_TRUE(convexHull2d({}).empty());
  EXPECT_EQ(convexHull2d({{1, 1}, {1, 1}}).size(), 1u);
  const auto line = convexHull2d({{0, 0}, {1, 0}, {2, 0}, {3, 0}});
  EXPECT_LE(line.size(), 2u);
  EXPECT_DOUBLE_EQ(minimalExtent(convexHull2d({{0, 0}, {1, 0}, {2, 0}})).width, 0.0);
}

TEST(RotatingCalipers, AxisAlignedRectangle) {
  const auto extent = minimalExtent(convexHull2d(rectangle(0.1, 0.04, 0.0, {0.5, -0.2}, 8)));
  EXPECT_NEAR(extent.width, 0.04, 1e-12);
  EXPECT_NEAR(std::abs(extent.direction.y()), 1.0, 1e-12);
  // Centre of the extent is the rectangle's centre along the closing direction.
  EXPECT_NEAR(extent.centre(), extent.direction.dot(Eigen::Vector2d(0.5, -0.2)), 1e-12);
}

TEST(RotatingCalipers, RotatedRectangle) {
  for (double deg : {17.0, 30.0, 45.0, 100.0, 161.0}) {
    const double angle = deg * M_PI / 180.0;
    const Eigen::Vector2d centre(-0.3, 0.7);
    const auto extent = minimalExtent(convexHull2d(rectangle(0.12, 0.05, angle, centre, 6)));
    EXPECT_NEAR(extent.width, 0.05, 1e-12) << deg;
    const Eigen::Vector2d expected = Eigen::Rotation2Dd(angle) * Eigen::Vector2d::UnitY();
    EXPECT_NEAR(std::abs(extent.direction.dot(expected)), 1.0, 1e-9) << deg;
    EXPECT_NEAR(extent.centre(), extent.direction.dot(centre), 1e-12) << deg;
  }
}

TEST(RotatingCalipers, TriangleWidthIsSmallestAltitude) {
  // Right triangle with legs 3 and 4: altitudes 4, 3 and 12/5.
  const auto extent = minimalExtent(convexHull2d({{0, 0}, {3, 0}, {0, 4}}));
  EXPECT_NEAR(extent.width, 2.4, 1e-12);
}

}  // namespace
}  // namespace pats::grasp
