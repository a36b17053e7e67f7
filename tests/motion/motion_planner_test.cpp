#include "pats/motion/motion_planner.hpp"

#include <gtest/gtest.h>

#include "robot_fixture.hpp"

namespace pats::motion {
namespace {

PlannerParams seeded() {
  PlannerParams p;
  p.seed = 42;
  return p;
}

Eigen::VectorXd readyWithJoint1(double q1) {
  Eigen::VectorXd q = test::pandaReady();
  q[0] = q1;
  return q;
}

// A tall box in front of the Panda, in the way of a joint-1 swing from one side to the other.
void addWall(CollisionScene& scene) {
  scene.addBox(Eigen::Vector3d(0.1, 0.3, 0.9), Eigen::Isometry3d(Eigen::Translation3d(0.30, 0.0, 0.45)));
}

TEST(MotionPlanner, PathAroundABoxIsCollisionFreeAtFineResolution) {
  PATS_REQUIRE_ROBOTS();
  CollisionScene scene(test::panda());
  addWall(scene);
  MotionPlanner planner(scene, seeded());
  const Eigen::VectorXd start = readyWithJoint1(-1.3), goal = readyWithJoint1(1.3);
  ASSERT_FALSE(scene.inCollision(start));
  ASSERT_FALSE(scene.inCollision(goal));
  // The direct joint-space line hits the box: the planner has to go around.
  ASSERT_FALSE(planner.checkPathFine(JointPath{{start, goal}}).empty());

  const auto path = planner.planToConfiguration(start, goal);
  ASSERT_TRUE(path.ok()) << path.rejection().reason;
  EXPECT_EQ(path->waypoints.front(), start);
  EXPECT_EQ(path->waypoints.back(), goal);
  CollisionReport report;
  EXPECT_EQ(planner.checkPathFine(path.value(), &report), "") << report.describe();
  for (const auto& q : path->waypoints) EXPECT_TRUE(test::panda()->withinLimits(q, 1e-9));
  // Every state at 0.005 rad along the path, checked here independently of the planner.
  for (std::size_t i = 1; i < path->waypoints.size(); ++i) {
    const Eigen::VectorXd& a = path->waypoints[i - 1];
    const Eigen::VectorXd& b = path->waypoints[i];
    const int steps = static_cast<int>(std::ceil((b - a).lpNorm<Eigen::Infinity>() / 0.005)) + 1;
    for (int k = 0; k <= steps; ++k) ASSERT_FALSE(scene.inCollision(a + (b - a) * (double(k) / steps)));
  }
  const Trajectory t = timeParameterize(path.value(), test::panda()->limits());
  const auto [rv, ra] = limitRatios(t, test::panda()->limits());
  EXPECT_LE(rv, 1.0 + 1e-9);
  EXPECT_LE(ra, 1.0 + 1e-9);
  std::printf("around the box: %zu waypoints, %.2f rad, %.2f s\n", path->waypoints.size(), path->length(), t.duration());
}

TEST(CollisionFreeGoals, GoalsAvoidAnObstacleAtTheSeedsElbowAndNameTheFirstCollision) {
  PATS_REQUIRE_ROBOTS();
  const auto model = test::panda();
  CollisionScene scene(model);
  InverseKinematics ik(model, IkParams{});
  ik.reseed(7);
  const Eigen::Isometry3d target = model->forwardKinematics(test::pandaReady());
  // Free space: the seed's own solution first, nothing refused.
  const GoalSearch free = collisionFreeGoals(ik, scene, target, test::pandaReady(), 3);
  ASSERT_FALSE(free.goals.empty());
  EXPECT_TRUE(free.anyIk);
  // (Some random restarts collide with the arm itself: not the box's.)
  EXPECT_EQ(free.firstCollision.find("elbow block"), std::string::npos);
  EXPECT_LT((free.goals.front() - test::pandaReady()).norm(), 1e-3);

  // A box where the seed's elbow is (frame 3: joint 4): its solution and those near it collide; the search goes on
  // to solutions with the elbow swung elsewhere and says what the first refused one hit.
  const std::vector<Eigen::Isometry3d> frames = model->chainFrames(test::pandaReady());
  ASSERT_GE(frames.size(), 4U);
  scene.addBox(Eigen::Vector3d::Constant(0.08), Eigen::Isometry3d(Eigen::Translation3d(frames[3].translation())),
               "elbow block");
  ASSERT_TRUE(scene.inCollision(test::pandaReady()));
  const GoalSearch blocked = collisionFreeGoals(ik, scene, target, test::pandaReady(), 3);
  EXPECT_TRUE(blocked.anyIk);
  EXPECT_NE(blocked.firstCollision.find("elbow block"), std::string::npos) << blocked.firstCollision;
  ASSERT_FALSE(blocked.goals.empty());
  for (const Eigen::VectorXd& q : blocked.goals) {
    EXPECT_FALSE(scene.inCollision(q));
    EXPECT_LT((model->forwardKinematics(q).translation() - target.translation()).norm(), 1e-4);
  }

  // Out of reach: no solution at all, and none refused.
  Eigen::Isometry3d far = target;
  far.translation() = Eigen::Vector3d(3.0, 0.0, 0.5);
  const GoalSearch none = collisionFreeGoals(ik, scene, far, test::pandaReady(), 3);
  EXPECT_TRUE(none.goals.empty());
  EXPECT_FALSE(none.anyIk);
  EXPECT_TRUE(none.firstCollision.empty());
}

TEST(MotionPlanner, SeededPlanningIsDeterministic) {
  PATS_REQUIRE_ROBOTS();
  CollisionScene scene(test::panda());
  addWall(scene);
  MotionPlanner planner(scene, seeded());
  const auto a = planner.planToConfiguration(readyWithJoint1(-1.3), readyWithJoint1(1.3));
  const auto b = planner.planToConfiguration(readyWithJoint1(-1.3), readyWithJoint1(1.3));
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->waypoints.size(), b->waypoints.size());
  for (std::size_t i = 0; i < a->waypoints.size(); ++i) EXPECT_EQ(a->waypoints[i], b->waypoints[i]);
}

TEST(MotionPlanner, GoalInCollisionAndOutOfLimitsAreRejected) {
  PATS_REQUIRE_ROBOTS();
  CollisionScene scene(test::panda());
  addWall(scene);
  MotionPlanner planner(scene, seeded());
  auto r = planner.planToConfiguration(readyWithJoint1(-1.3), readyWithJoint1(0.0));  // hand in the box
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.rejection().code, RejectionCode::GoalInCollision);
  Eigen::VectorXd bad = test::pandaReady();
  bad[3] = 0.0;  // above the official −0.0698 limit
  r = planner.planToConfiguration(test::pandaReady(), bad);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.rejection().code, RejectionCode::OutOfLimits);
}

// Table top at z = 0 in front of the robot (the base stands on it).
void addTable(CollisionScene& scene) {
  scene.addBox(Eigen::Vector3d(0.8, 1.2, 0.05), Eigen::Isometry3d(Eigen::Translation3d(0.6, 0.0, -0.025)));
}

Eigen::Isometry3d topGrasp(double x, double y, double z) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // z down
  pose.translation() << x, y, z;
  return pose;
}

TEST(MotionPlanner, TopGraspOnATable) {
  PATS_REQUIRE_ROBOTS();
  CollisionScene scene(test::panda());
  addTable(scene);
  MotionPlanner planner(scene, seeded());
  GraspMotionRequest request;
  request.start = test::pandaReady();
  request.graspPose = topGrasp(0.5, 0.2, 0.04);
  const auto plan = planner.planGrasp(request);
  ASSERT_TRUE(plan.ok()) << plan.rejection().reason;
  const auto& model = *test::panda();
  // The approach ends at the grasp pose and starts 12 cm above it, straight.
  const Eigen::Isometry3d atGrasp = model.forwardKinematics(plan->approach.waypoints.back());
  EXPECT_LT((atGrasp.translation() - plan->graspPose.translation()).norm(), 1e-3);
  const Eigen::Isometry3d atPre = model.forwardKinematics(plan->approach.waypoints.front());
  EXPECT_NEAR((atPre.translation() - atGrasp.translation()).norm(), 0.12, 1e-3);
  for (const auto& q : plan->approach.waypoints) {
    const Eigen::Vector3d p = model.forwardKinematics(q).translation();
    EXPECT_NEAR(p.x(), 0.5, 1e-3);
    EXPECT_NEAR(p.y(), 0.2, 1e-3);
  }
  const Eigen::Isometry3d lifted = model.forwardKinematics(plan->lift.waypoints.back());
  EXPECT_NEAR(lifted.translation().z(), 0.14, 1e-3);
  EXPECT_EQ(plan->transit.waypoints.back(), plan->approach.waypoints.front());
  for (const JointPath* p : {&plan->transit, &plan->approach, &plan->lift}) EXPECT_EQ(planner.checkPathFine(*p), "");
  for (const Trajectory* t : {&plan->transitTrajectory, &plan->approachTrajectory, &plan->liftTrajectory}) {
    const auto [rv, ra] = limitRatios(*t, model.limits());
    EXPECT_LE(rv, 1.0 + 1e-9);
    EXPECT_LE(ra, 1.0 + 1e-9);
  }
  std::printf("top grasp: planned in %.3f s, motion %.2f s, transit %.2f rad\n", plan->planningSeconds,
              plan->duration(), plan->transit.length());
}

// Straight ahead at shoulder height the Panda cannot point its tool along its forearm: a level
// side grasp there has no IK solution, the same grasp tilted 15° down has; the alternative is
// planned and reported as the grasp used.
TEST(MotionPlanner, AlternativeGraspReachesWhereTheLevelOneCannot) {
  PATS_REQUIRE_ROBOTS();
  CollisionScene scene(test::panda());
  MotionPlanner planner(scene, seeded());
  Eigen::Isometry3d level = Eigen::Isometry3d::Identity();
  level.linear().col(0) = -Eigen::Vector3d::UnitZ();
  level.linear().col(1) = Eigen::Vector3d::UnitY();  // jaws close along y
  level.linear().col(2) = Eigen::Vector3d::UnitX();  // approach straight ahead
  level.translation() = Eigen::Vector3d(0.58, 0.0, 0.30);
  GraspMotionRequest request;
  request.start = test::pandaReady();
  request.graspPose = level;
  const auto without = planner.planGrasp(request);
  ASSERT_FALSE(without.ok());
  EXPECT_EQ(without.rejection().code, RejectionCode::Unreachable) << without.rejection().reason;
  const Eigen::Isometry3d tilted = level * Eigen::AngleAxisd(0.26, Eigen::Vector3d::UnitY());
  ASSERT_LT(tilted.linear().col(2).z(), -0.2);  // pointing down
  request.alternativeGrasps = {tilted};
  const auto with = planner.planGrasp(request);
  ASSERT_TRUE(with.ok()) << with.rejection().reason;
  const Eigen::Vector3d used = with->graspPose.linear().col(2);
  EXPECT_LT((used - tilted.linear().col(2)).norm(), 1e-9);
  EXPECT_LT((test::panda()->forwardKinematics(with->approach.waypoints.back()).translation() - level.translation()).norm(), 1e-3);
}

// A tall object under a board, grasped from the side: the full lift would push its top into the
// board (the hand alone would not touch it), so the lift is shortened; with no room at all the
// grasp is rejected, naming the held object.
TEST(MotionPlanner, TheLiftStopsShortOfABoardAboveTheHeldObject) {
  PATS_REQUIRE_ROBOTS();
  CollisionScene scene(test::panda());
  MotionPlanner planner(scene, seeded());
  Eigen::Isometry3d side = Eigen::Isometry3d::Identity();
  side.linear().col(0) = -Eigen::Vector3d::UnitZ();
  side.linear().col(1) = Eigen::Vector3d::UnitY();
  side.linear().col(2) = Eigen::Vector3d::UnitX();
  side.translation() = Eigen::Vector3d(0.45, 0.25, 0.20);
  GraspMotionRequest request;
  request.start = test::pandaReady();
  request.graspPose = side;
  // The object: 4 cm wide, from z 0.02 to 8 cm above the TCP.
  request.objectHalfExtents = Eigen::Vector3d(0.02, 0.02, 0.13);
  request.objectPose = Eigen::Isometry3d(Eigen::Translation3d(0.45, 0.25, 0.15));
  // A board `gap` above the object's top, over the object only (ahead of the hand).
  const auto addBoard = [&](double gap) {
    scene.clearEnvironment();
    scene.addBox(Eigen::Vector3d(0.12, 0.12, 0.02), Eigen::Isometry3d(Eigen::Translation3d(0.45 + 0.04, 0.25, 0.28 + gap + 0.01)));
  };
  addBoard(0.06);
  const auto plan = planner.planGrasp(request);
  ASSERT_TRUE(plan.ok()) << plan.rejection().reason;
  const double rise = test::panda()->forwardKinematics(plan->lift.waypoints.back()).translation().z() - 0.20;
  EXPECT_LT(rise, 0.06);
  EXPECT_GE(rise, request.minLiftDistance - 1e-3);
  request.objectHalfExtents = Eigen::Vector3d::Zero();  // not modelled: the full lift
  const auto unmodelled = planner.planGrasp(request);
  ASSERT_TRUE(unmodelled.ok()) << unmodelled.rejection().reason;
  EXPECT_NEAR(test::panda()->forwardKinematics(unmodelled->lift.waypoints.back()).translation().z() - 0.20, 0.10, 1e-3);
  request.objectHalfExtents = Eigen::Vector3d(0.02, 0.02, 0.13);
  addBoard(0.01);
  const auto none = planner.planGrasp(request);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.rejection().reason.find("held object"), std::string::npos) << none.rejection().reason;
}

TEST(MotionPlanner, UnreachableTargetIsRejectedWithTheReason) {
  PATS_REQUIRE_ROBOTS();
  CollisionScene scene(test::panda());
  addTable(scene);
  MotionPlanner planner(scene, seeded());
  GraspMotionRequest request;
  request.start = test::pandaReady();
  request.graspPose = topGrasp(1.4, 0.0, 0.05);
  const auto plan = planner.planGrasp(request);
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.rejection().code, RejectionCode::Unreachable);
  EXPECT_NE(plan.rejection().reason.find("unreachable"), std::string::npos) << plan.rejection().reason;
  // Under the table: reachable by IK maybe, but never collision-free.
  request.graspPose = topGrasp(0.5, 0.0, -0.1);
  const auto below = planner.planGrasp(request);
  ASSERT_FALSE(below.ok());
  std::printf("grasp under the table: %s\n", below.rejection().reason.c_str());
}

TEST(MotionPlanner, IiwaPlansToo) {
  PATS_REQUIRE_ROBOTS();
  CollisionScene scene(test::iiwa());
  scene.addBox(Eigen::Vector3d(0.15, 0.4, 1.2), Eigen::Isometry3d(Eigen::Translation3d(0.55, 0.0, 0.6)));
  MotionPlanner planner(scene, seeded());
  Eigen::VectorXd start(7), goal(7);
  start << -1.2, 0.6, 0.0, -1.2, 0.0, 0.8, 0.0;
  goal << 1.2, 0.6, 0.0, -1.2, 0.0, 0.8, 0.0;
  const auto path = planner.planToConfiguration(start, goal);
  ASSERT_TRUE(path.ok()) << path.rejection().reason;
  EXPECT_EQ(planner.checkPathFine(path.value()), "");
}

}  // namespace
}  // namespace pats::motion
