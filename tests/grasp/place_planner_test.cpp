#include "pats/grasp/place_planner.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "synthetic_scene.hpp"

namespace pats::grasp {
namespace {

const Eigen::Vector3d kGravity(0.0, 0.0, 1.0);  // camera looking straight down

OrganizedCloud tableCloud() { return test::renderBoxes({{{-1.0, -1.0, 1.0}, {1.0, 1.0, 1.05}, 1}}); }

HeldObject topHeld(double tcpHeight) {
  HeldObject held;
  held.type = GraspType::Top;
  held.tcpHeightAboveBottom = tcpHeight;
  return held;
}

void punchHole(OrganizedCloud& cloud, Pixel centre, int half) {
  for (int v = centre.v - half; v <= centre.v + half; ++v)
    for (int u = centre.u - half; u <= centre.u + half; ++u)
      if (cloud.contains(u, v)) cloud.points[cloud.index(u, v)].setConstant(NAN);
}

TEST(PlacePlanner, PointUnderTheTapThroughAHole) {
  auto cloud = tableCloud();
  const Pixel tap = test::project({0.1, -0.05, 1.0});
  punchHole(cloud, tap, 2);  // 5×5 px without depth under the tap
  const Pixel nearest = PlacePlanner::nearestValidPixel(cloud, tap, 6);
  EXPECT_EQ(std::max(std::abs(nearest.u - tap.u), std::abs(nearest.v - tap.v)), 3);
  const auto result = PlacePlanner().planPlace(cloud, tap, kGravity, topHeld(0.07));
  ASSERT_TRUE(result.ok()) << result.rejection().reason;
  const PlaceProposal& place = result.value();
  EXPECT_NEAR(place.targetPoint.z(), 1.0, 1e-6);
  EXPECT_NEAR(place.targetPoint.x(), 0.1, 0.01);
  EXPECT_NEAR(place.targetPoint.y(), -0.05, 0.01);
  EXPECT_LT(place.tiltAngle, 1e-6);
  // Recorded height (+ clearance) above the surface, straight down, retreat back along the tool axis.
  EXPECT_NEAR(place.tcpPose.translation().z(), 1.0 - 0.07 - PlaceParams{}.placeClearance, 1e-6);
  EXPECT_NEAR(place.tcpPose.linear().col(2).dot(kGravity), 1.0, 1e-9);
  EXPECT_NEAR(place.prePlacePoint.z(), place.tcpPose.translation().z() - 0.12, 1e-9);
  EXPECT_NEAR(place.retreatPoint.z(), place.tcpPose.translation().z() - 0.12, 1e-9);
}

TEST(PlacePlanner, NoDepthUnderTheTap) {
  auto cloud = tableCloud();
  const Pixel tap{320, 240};
  punchHole(cloud, tap, 10);
  const auto result = PlacePlanner().planPlace(cloud, tap, kGravity, topHeld(0.05));
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.rejection().code, RejectionCode::NoDepth);
  EXPECT_EQ(result.rejection().reason, "no valid depth under the tap");
}

TEST(PlacePlanner, TiltedSurfaceIsNotAPlaceTarget) {
  auto cloud = tableCloud();
  const Eigen::Matrix3f tilt = Eigen::AngleAxisf(static_cast<float>(30.0 * M_PI / 180.0), Eigen::Vector3f::UnitX()).toRotationMatrix();
  for (auto& p : cloud.points) p = tilt * p;  // the table tilts, gravity does not
  const auto result = PlacePlanner().planPlace(cloud, {320, 240}, kGravity, topHeld(0.05));
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.rejection().code, RejectionCode::NotHorizontal);
  EXPECT_EQ(result.rejection().reason, "target not on a horizontal surface (tilted 30°)");
}

TEST(PlacePlanner, SideGraspKeepsItsHeadingAndTheJawsLevel) {
  // Camera looking horizontally (gravity +y) at a table top 0.3 m below it.
  const Eigen::Vector3d gravity(0.0, 1.0, 0.0);
  auto cloud = test::renderBoxes({{{-1.0, 0.3, 0.3}, {1.0, 0.35, 3.0}, 1}});
  HeldObject held;
  held.type = GraspType::Side;
  held.tcpHeightAboveBottom = 0.05;
  held.tcpOrientation.col(0) = Eigen::Vector3d(0, -1, 0);
  held.tcpOrientation.col(1) = Eigen::Vector3d(1, 0, 0);
  held.tcpOrientation.col(2) = Eigen::Vector3d(0, 0, 1);
  const auto result = PlacePlanner().planPlace(cloud, test::project({0.0, 0.3, 1.2}), gravity, held);
  ASSERT_TRUE(result.ok()) << result.rejection().reason;
  const Eigen::Matrix3d r = result->tcpPose.linear();
  EXPECT_NEAR(r.col(2).z(), 1.0, 1e-6);
  EXPECT_NEAR(r.col(1).dot(gravity), 0.0, 1e-9);
  EXPECT_NEAR(result->tcpPose.translation().y(), 0.3 - 0.05 - PlaceParams{}.placeClearance, 1e-3);
  EXPECT_NEAR(result->retreatPoint.z(), result->tcpPose.translation().z() - 0.12, 1e-9);
}

// The hand held the object pitched (a side grasp on a face seen from above, a top grasp on a face
// tilted towards the camera): the release must hold it the same way, or the object is put down
// tilted by that angle (the trial's "lies on its side"). Its bottom is then the recorded height
// below the TCP along gravity.
TEST(PlacePlanner, ReleaseHoldsTheObjectAsAtTheGrasp) {
  const Eigen::Vector3d gravity(0.0, 1.0, 0.0);  // camera looking horizontally
  auto cloud = test::renderBoxes({{{-1.0, 0.3, 0.3}, {1.0, 0.35, 3.0}, 1}});
  for (const auto type : {GraspType::Side, GraspType::Top}) {
    HeldObject held;
    held.type = type;
    held.tcpHeightAboveBottom = 0.05;
    // Side: tool axis forward (+z) and 20° down (+y); top: tool axis down, 20° forward.
    const double pitch = 20.0 * M_PI / 180.0;
    const Eigen::Vector3d z = type == GraspType::Side
                                  ? Eigen::Vector3d(0, std::sin(pitch), std::cos(pitch))
                                  : Eigen::Vector3d(0, std::cos(pitch), std::sin(pitch));
    const Eigen::Vector3d y(1, 0, 0);
    held.tcpOrientation.col(0) = y.cross(z);
    held.tcpOrientation.col(1) = y;
    held.tcpOrientation.col(2) = z;
    const auto result = PlacePlanner().planPlace(cloud, test::project({0.0, 0.3, 1.2}), gravity, held);
    ASSERT_TRUE(result.ok()) << result.rejection().reason;
    const Eigen::Matrix3d r = result->tcpPose.linear();
    // The object's up direction, seen from the hand, is the same as at the grasp.
    const Eigen::Vector3d up = -gravity;
    EXPECT_LT((r.transpose() * up - held.tcpOrientation.transpose() * up).norm(), 1e-9)
        << (type == GraspType::Side ? "side" : "top");
    EXPECT_NEAR(result->tcpPose.translation().y(), 0.3 - 0.05 - PlaceParams{}.placeClearance, 1e-3);
    // Retreat backwards along the tool axis.
    EXPECT_LT((result->retreatPoint - (result->tcpPose.translation() - 0.12 * z)).norm(), 1e-9);
  }
}

TEST(PlacePlanner, HeldOrientationMustBeARotation) {
  auto cloud = tableCloud();
  HeldObject held = topHeld(0.05);
  held.tcpOrientation = Eigen::Vector3d(1.0, 1.0, -1.0).asDiagonal();  // a mirror, not a rotation
  const auto result = PlacePlanner().planPlace(cloud, {320, 240}, kGravity, held);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.rejection().code, RejectionCode::InvalidInput);
}

}  // namespace
}  // namespace pats::grasp
