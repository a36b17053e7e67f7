#include "pats/grasp/plane_fit.hpp"

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

namespace pats::grasp {
namespace {

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180.0 / M_PI;
}

TEST(PlaneFit, NoisyPlaneWithOutliers) {
  const Eigen::Vector3d normal = Eigen::Vector3d(0.2, -0.5, 1.0).normalized();
  const Eigen::Vector3d origin(0.1, 0.05, 0.9);
  const Eigen::Vector3d e1 = normal.unitOrthogonal();
  const Eigen::Vector3d e2 = normal.cross(e1);
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::uniform_real_distribution<double> coord(-0.05, 0.05);
  std::uniform_real_distribution<double> outlier(-0.2, 0.2);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 600; ++i) pts.push_back(origin + coord(rng) * e1 + coord(rng) * e2 + noise(rng) * normal);
  for (int i = 0; i < 300; ++i) pts.push_back(origin + Eigen::Vector3d(outlier(rng), outlier(rng), outlier(rng)));
  pts.emplace_back(NAN, 0.0, 1.0);  // non-finite points are ignored

  const auto fit = fitPlane(pts);
  ASSERT_TRUE(fit.ok()) << fit.rejection().reason;
  EXPECT_LT(angleDeg(fit->plane.normal, normal), 1.0);
  EXPECT_NEAR(std::abs(fit->plane.signedDistance(origin)), 0.0, 0.001);
  EXPECT_GE(fit->inliers.size(), 570u);   // ~99 % of the plane's points lie within 3σ
  EXPECT_LE(fit->inliers.size(), 640u);   // a few outliers fall into the band by chance
  EXPECT_LT(fit->rmsResidual, 0.0025);
}

TEST(PlaneFit, ExactPlaneIsExact) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) pts.emplace_back(i * 0.01, j * 0.01, 0.5 + 0.1 * i * 0.01);
  const auto fit = fitPlane(pts);
  ASSERT_TRUE(fit.ok());
  EXPECT_EQ(fit->inliers.size(), 100u);
  EXPECT_LT(angleDeg(fit->plane.normal, Eigen::Vector3d(-0.1, 0.0, 1.0)), 1e-6);
  EXPECT_LT(fit->rmsResidual, 1e-9);
}

TEST(PlaneFit, DeterministicForAFixedSeed) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> c(-1, 1);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 200; ++i) pts.emplace_back(c(rng), c(rng), 0.01 * c(rng));
  for (int i = 0; i < 200; ++i) pts.emplace_back(c(rng), c(rng), c(rng));
  const auto a = fitPlane(pts);
  const auto b = fitPlane(pts);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->inliers, b->inliers);
  EXPECT_EQ(a->plane.normal, b->plane.normal);
}

TEST(PlaneFit, TooFewPointsIsARejection) {
  const auto fit = fitPlane({{0, 0, 1}, {1, 0, 1}, {NAN, NAN, NAN}});
  ASSERT_FALSE(fit.ok());
  EXPECT_EQ(fit.rejection().code, RejectionCode::TooFewPoints);
  EXPECT_NE(fit.rejection().reason.find("valid points"), std::string::npos);
}

TEST(PlaneFit, OrientTowardsViewpoint) {
  Plane plane{Eigen::Vector3d::UnitZ(), -1.0};  // z = 1, normal away from the origin
  plane.orientTowards(Eigen::Vector3d::Zero());
  EXPECT_EQ(plane.normal, -Eigen::Vector3d::UnitZ());
  EXPECT_DOUBLE_EQ(plane.signedDistance(Eigen::Vector3d::Zero()), 1.0);
}

}  // namespace
}  // namespace pats::grasp
