#include "pats/motion/collision_scene.hpp"

#include <gtest/gtest.h>

#include "robot_fixture.hpp"

namespace pats::motion {
namespace {

TEST(CollisionScene, PandaReadyIsFreeAndAFoldedArmIsNot) {
  PATS_REQUIRE_ROBOTS();
  CollisionScene scene(test::panda());
  CollisionReport report;
  EXPECT_FALSE(scene.inSelfCollision(test::pandaReady(), &report)) << report.describe();
  Eigen::VectorXd folded(7);
  folded << 0.0, 1.5, 0.0, -3.0, 0.0, 0.3, 0.0;  // elbow closed, upper arm tilted forward
  EXPECT_TRUE(scene.inSelfCollision(folded, &report));
  std::printf("folded Panda: %s\n", report.describe().c_str());
}

TEST(CollisionScene, IiwaUprightIsFree) {
  PATS_REQUIRE_ROBOTS();
  CollisionScene scene(test::iiwa());
  CollisionReport report;
  EXPECT_FALSE(scene.inSelfCollision(Eigen::VectorXd::Zero(7), &report)) << report.describe();
  EXPECT_GT(scene.enabledSelfPairs(), 10u);
}

TEST(CollisionScene, BoxAndCloudObstacles) {
  PATS_REQUIRE_ROBOTS();
  CollisionScene scene(test::panda());
  const Eigen::VectorXd q = test::pandaReady();
  const Eigen::Vector3d tcp = test::panda()->forwardKinematics(q).translation();
  EXPECT_FALSE(scene.inCollision(q));
  scene.addBox(Eigen::Vector3d(0.1, 0.1, 0.1), Eigen::Isometry3d(Eigen::Translation3d(tcp)));
  CollisionReport report;
  EXPECT_TRUE(scene.inCollision(q, &report));
  EXPECT_EQ(report.second, "box obstacle");
  scene.clearEnvironment();
  EXPECT_FALSE(scene.inCollision(q));

  // A 10 cm cube of points around the TCP (wider than the open hand), as if seen by the camera.
  EnvironmentCloud cloud;
  for (int i = -5; i <= 5; ++i)
    for (int j = -5; j <= 5; ++j)
      for (int k = -5; k <= 5; ++k) cloud.points.push_back(tcp + 0.01 * Eigen::Vector3d(i, j, k));
  EXPECT_GT(scene.setEnvironmentCloud(cloud, Eigen::Vector3d::Zero()), 0u);
  EXPECT_TRUE(scene.inCollision(q, &report));
  EXPECT_EQ(report.second, "environment");
  // The same points marked as the target and touched at the TCP are not obstacles there.
  cloud.target.assign(cloud.points.size(), true);
  EnvironmentParams params;
  params.targetContactRadius = 0.1;  // covers the whole cube
  EXPECT_EQ(scene.setEnvironmentCloud(cloud, tcp, params), 0u);
  EXPECT_FALSE(scene.inCollision(q));
  // Untouched target points far away stay obstacles.
  EXPECT_GT(scene.setEnvironmentCloud(cloud, tcp + Eigen::Vector3d(0.0, 0.0, 1.0), params), 0u);
  EXPECT_TRUE(scene.inCollision(q, &report));
  EXPECT_EQ(report.second, "target object");
  // Once held, the target is carried along and no longer an obstacle.
  scene.setTargetIgnored(true);
  EXPECT_FALSE(scene.inCollision(q));
}

// The held object is a box fixed to the TCP: it collides with what the bare hand passes, it is
// reported as "held object" with where it touches, and it ignores its own (target) points.
TEST(CollisionScene, HeldBoxMovesWithTheHandAndIgnoresItsOwnPoints) {
  PATS_REQUIRE_ROBOTS();
  CollisionScene scene(test::panda());
  const Eigen::VectorXd q = test::pandaReady();
  const Eigen::Isometry3d tcp = test::panda()->forwardKinematics(q);
  // A 4 cm cube 25 cm below the TCP (in base): clear of the hand, but a tall held object reaches it.
  const Eigen::Vector3d below = tcp.translation() - Eigen::Vector3d(0.0, 0.0, 0.25);
  scene.addBox(Eigen::Vector3d(0.04, 0.04, 0.04), Eigen::Isometry3d(Eigen::Translation3d(below)));
  CollisionReport report;
  EXPECT_FALSE(scene.inCollision(q, &report)) << report.describe();
  HeldBox held;
  held.halfExtents = Eigen::Vector3d(0.03, 0.03, 0.15);  // 30 cm tall, centred under the TCP
  held.tcpFromBox = tcp.inverse() * Eigen::Isometry3d(Eigen::Translation3d(tcp.translation() - Eigen::Vector3d(0, 0, 0.12)));
  scene.setHeldBox(held);
  ASSERT_TRUE(scene.heldBox().has_value());
  EXPECT_TRUE(scene.inCollision(q, &report));
  EXPECT_EQ(report.first, "held object");
  EXPECT_EQ(report.second, "box obstacle");
  EXPECT_LT((report.where - below).norm(), 0.05) << report.describe();
  EXPECT_NE(report.describe().find(" at ("), std::string::npos);
  // A shorter object clears it.
  held.halfExtents.z() = 0.05;
  held.tcpFromBox = tcp.inverse() * Eigen::Isometry3d(Eigen::Translation3d(tcp.translation() - Eigen::Vector3d(0, 0, 0.05)));
  scene.setHeldBox(held);
  EXPECT_FALSE(scene.inCollision(q, &report)) << report.describe();
  // The object's own points (target) are no obstacle to it, other points are.
  scene.clearEnvironment();
  EnvironmentCloud cloud;
  for (int k = 0; k < 8; ++k) cloud.points.push_back(tcp.translation() - Eigen::Vector3d(0.0, 0.0, 0.02 + 0.01 * k));
  cloud.target.assign(cloud.points.size(), true);
  EnvironmentParams params;
  params.targetContactRadius = 0.0;
  scene.setEnvironmentCloud(cloud, tcp.translation(), params);
  scene.setTargetIgnored(true);
  EXPECT_FALSE(scene.inCollision(q, &report)) << report.describe();  // its own points
  scene.setTargetIgnored(false);  // (between the open fingers: not touched by the hand either)
  EXPECT_FALSE(scene.inCollision(q, &report)) << report.describe();
  cloud.target.assign(cloud.points.size(), false);
  scene.setEnvironmentCloud(cloud, tcp.translation(), params);
  EXPECT_TRUE(scene.inCollision(q, &report));
  // Degenerate boxes are refused (no box).
  held.halfExtents = Eigen::Vector3d(0.0, 0.03, 0.03);
  scene.setHeldBox(held);
  EXPECT_FALSE(scene.heldBox().has_value());
  scene.setHeldBox(std::nullopt);
  EXPECT_FALSE(scene.heldBox().has_value());
}

}  // namespace
}  // namespace pats::motion
