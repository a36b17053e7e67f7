#include "pats/grasp/grasp_planner.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "synthetic_scene.hpp"

namespace pats::grasp {
namespace {

using test::Box;

constexpr std::uint32_t kTable = 1;
constexpr std::uint32_t kObject = 2;
// Pixel quantisation at ~0.9 m with f = 525 px is ~1.7 mm; hull points sit up to one pixel inside.
constexpr double kWidthTolerance = 0.004;

// Camera looking straight down (gravity = +z of camera_optical) on a table at 1.0 m.
const Eigen::Vector3d kGravityTopDown(0.0, 0.0, 9.81);
Box table() { return {{-1.0, -1.0, 1.0}, {1.0, 1.0, 1.05}, kTable}; }

TEST(GraspPlanner, TopGraspOnABoxClosesAcrossItsNarrowSide) {
  // 6 cm × 4 cm × 10 cm box, top at 0.9 m.
  auto cloud = test::renderBoxes({table(), {{-0.03, -0.02, 0.9}, {0.03, 0.02, 1.0}, kObject}});
  test::addDepthNoise(cloud, 0.0015, 7);
  const Mask mask = test::maskOfLabel(cloud, kObject);
  const Pixel tap = test::project({0.012, 0.011, 0.9});  // off-centre tap
  const auto result = GraspPlanner().planGrasp(cloud, mask.view(), tap, kGravityTopDown);
  ASSERT_TRUE(result.ok()) << result.rejection().reason;
  const GraspProposal& g = result.value();
  EXPECT_EQ(g.type, GraspType::Top);
  EXPECT_NEAR(g.width, 0.04, kWidthTolerance);
  EXPECT_NEAR(std::abs(g.closingAxis.y()), 1.0, 0.02);
  EXPECT_NEAR(g.graspPoint.y(), 0.0, 0.003);   // moved to the centre of the minimal extent
  EXPECT_NEAR(g.graspPoint.x(), 0.012, 0.003);  // kept along the long side
  EXPECT_NEAR(g.graspPoint.z(), 0.9, 0.003);
  EXPECT_GT(-g.normal.z(), std::cos(2.0 * M_PI / 180.0));  // towards the camera, up
  EXPECT_NEAR(g.heightAboveBottom, 0.10, 0.005);  // bottom from the table around it
  EXPECT_NEAR(g.tcpPose.translation().z(), 0.9 + GraspParams{}.graspDepth, 0.004);
  EXPECT_NEAR((g.preGraspPoint - g.tcpPose.translation()).norm(), 0.12, 1e-9);
  // Tool frame: z along the approach (into the surface), y along the closing axis.
  EXPECT_NEAR(g.tcpPose.linear().col(2).dot(-g.normal), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(g.tcpPose.linear().col(1).dot(g.closingAxis)), 1.0, 1e-6);
  EXPECT_NEAR(g.tcpPose.linear().determinant(), 1.0, 1e-9);
}

TEST(GraspPlanner, TopGraspFollowsTheObjectsYaw) {
  auto cloud = test::renderBoxes({table(), {{-0.035, -0.0225, 0.92}, {0.035, 0.0225, 1.0}, kObject}});
  const double yaw = 30.0 * M_PI / 180.0;
  const Eigen::Matrix3f rot = Eigen::AngleAxisf(static_cast<float>(yaw), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  for (auto& p : cloud.points) p = rot * p;  // the scene turns about the (vertical) optical axis
  const Mask mask = test::maskOfLabel(cloud, kObject);
  const Pixel tap = test::project(rot.cast<double>() * Eigen::Vector3d(0.0, 0.0, 0.92));
  const auto result = GraspPlanner().planGrasp(cloud, mask.view(), tap, kGravityTopDown);
  ASSERT_TRUE(result.ok()) << result.rejection().reason;
  EXPECT_EQ(result->type, GraspType::Top);
  EXPECT_NEAR(result->width, 0.045, kWidthTolerance);
  const Eigen::Vector3d expected = rot.cast<double>() * Eigen::Vector3d::UnitY();
  EXPECT_GT(std::abs(result->closingAxis.dot(expected)), std::cos(3.0 * M_PI / 180.0));
}

TEST(GraspPlanner, SideGraspOnAFrontFace) {
  // Camera looking horizontally (gravity = +y), table top 30 cm below it, box 5 cm wide, 10 cm tall.
  const Eigen::Vector3d gravity(0.0, 1.0, 0.0);
  auto cloud = test::renderBoxes({{{-1.0, 0.3, 0.3}, {1.0, 0.35, 2.0}, kTable},
                                  {{-0.025, 0.2, 0.7}, {0.025, 0.3, 0.75}, kObject}});
  const Mask mask = test::maskOfLabel(cloud, kObject);
  const auto result = GraspPlanner().planGrasp(cloud, mask.view(), test::project({0.012, 0.25, 0.7}), gravity);
  ASSERT_TRUE(result.ok()) << result.rejection().reason;
  const GraspProposal& g = result.value();
  EXPECT_EQ(g.type, GraspType::Side);
  EXPECT_NEAR(std::abs(g.closingAxis.x()), 1.0, 1e-3);  // jaws perpendicular to gravity
  EXPECT_NEAR(g.closingAxis.dot(gravity), 0.0, 1e-9);
  EXPECT_NEAR(g.width, 0.05, kWidthTolerance);
  EXPECT_NEAR(g.graspPoint.x(), 0.0, 0.003);  // centred between leftmost and rightmost
  EXPECT_NEAR(g.graspPoint.z(), 0.7, 0.003);
  EXPECT_NEAR(g.heightAboveBottom, 0.05, 0.004);
  EXPECT_NEAR(g.normal.z(), -1.0, 1e-3);
  EXPECT_NEAR(g.tcpPose.translation().z(), 0.7 + GraspParams{}.graspDepth, 0.004);  // jaws around it
  EXPECT_NEAR(g.preGraspPoint.z(), 0.7 + GraspParams{}.graspDepth - 0.12, 0.004);
}

TEST(GraspPlanner, TooWideObjectIsRejectedWithTheReason) {
  auto cloud = test::renderBoxes({table(), {{-0.07, -0.0555, 0.9}, {0.07, 0.0555, 1.0}, kObject}});
  const Mask mask = test::maskOfLabel(cloud, kObject);
  const auto result = GraspPlanner().planGrasp(cloud, mask.view(), test::project({0, 0, 0.9}), kGravityTopDown);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.rejection().code, RejectionCode::TooWide);
  EXPECT_EQ(result.rejection().reason, "object 11 cm wide, hand opens 8 cm");
}

TEST(GraspPlanner, NaNCloudIsAClearError) {
  auto cloud = test::renderBoxes({table()});
  for (auto& p : cloud.points) p.setConstant(NAN);
  Mask mask{cloud.width, cloud.height, std::vector<std::uint8_t>(cloud.points.size(), 1)};
  const auto result = GraspPlanner().planGrasp(cloud, mask.view(), {320, 240}, kGravityTopDown);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.rejection().code, RejectionCode::EmptyCloud);
  EXPECT_NE(result.rejection().reason.find("NaN"), std::string::npos);
}

TEST(GraspPlanner, BadInputsAreRejectedNotCrashed) {
  auto cloud = test::renderBoxes({table(), {{-0.03, -0.02, 0.9}, {0.03, 0.02, 1.0}, kObject}});
  const Mask mask = test::maskOfLabel(cloud, kObject);
  const GraspPlanner planner;
  const Pixel centre = test::project({0, 0, 0.9});

  Mask empty{cloud.width, cloud.height, std::vector<std::uint8_t>(cloud.points.size(), 0)};
  auto r = planner.planGrasp(cloud, empty.view(), centre, kGravityTopDown);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.rejection().code, RejectionCode::EmptyMask);

  r = planner.planGrasp(cloud, mask.view(), {5, 5}, kGravityTopDown);  // tap far from the object
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.rejection().code, RejectionCode::NoDepth);
  EXPECT_NE(r.rejection().reason.find("no valid depth under the tap"), std::string::npos);

  r = planner.planGrasp(cloud, mask.view(), {-1, 900}, kGravityTopDown);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.rejection().code, RejectionCode::InvalidInput);

  r = planner.planGrasp(cloud, mask.view(), centre, Eigen::Vector3d::Zero());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.rejection().code, RejectionCode::InvalidInput);

  Mask small{10, 10, std::vector<std::uint8_t>(100, 1)};
  r = planner.planGrasp(cloud, small.view(), centre, kGravityTopDown);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.rejection().code, RejectionCode::InvalidInput);

  // Mask pixels all without depth.
  auto holes = cloud;
  for (std::size_t i = 0; i < holes.points.size(); ++i)
    if (mask.data[i]) holes.points[i].setConstant(NAN);
  r = planner.planGrasp(holes, mask.view(), centre, kGravityTopDown);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.rejection().code, RejectionCode::NoDepth);
}

TEST(GraspPlanner, CentimetreFormatting) {
  EXPECT_EQ(formatCentimetres(0.11), "11 cm");
  EXPECT_EQ(formatCentimetres(0.08), "8 cm");
  EXPECT_EQ(formatCentimetres(0.0754), "7.5 cm");
}

}  // namespace
}  // namespace pats::grasp
