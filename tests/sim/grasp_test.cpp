// Grasping is physics: a closed hand on an object lifts it by friction, an empty close does not.
#include <gtest/gtest.h>

#include "pats/sim/resource_locator.hpp"
#include "pats/sim/simulator.hpp"
#include "scene_ik.hpp"

namespace pats::sim {
namespace {

constexpr const char* kObject = "green_cylinder";
constexpr double kTableTop = -0.06;
const Eigen::Vector3d kSpot(0.45, 0.56, kTableTop);  // on the table, reachable from above
constexpr double kGraspDepth = 0.035;   // m below the object's top, where the pads close
constexpr double kApproach = 0.12;      // m above the grasp for the pre-grasp
constexpr double kLift = 0.15;          // m
constexpr double kMoveTime = 2.0;       // s per straight joint move
constexpr double kSettle = 0.5;         // s
constexpr double kForce = 40.0;         // N

JointTrajectory moveTo(const Simulator& sim, const std::vector<double>& goal) {
  JointTrajectory t;
  t.joint_names = sim.armJointNames();
  t.points.push_back({goal, {}, kMoveTime});
  return t;
}

struct GraspRun {
  GripperState closed;
  std::optional<std::string> held_after_close;
  std::optional<std::string> held_after_lift;
  std::optional<std::string> held_after_stop;
  double object_rise_m = 0.0;
  TrajectoryResult lift;
};

// Puts the object on the table, brings the open hand above `grasp_xy` (pre-grasp by
// teleport), descends, closes, lifts, and reports what physics made of it.
GraspRun graspAndLift(const Eigen::Vector2d& grasp_xy) {
  auto sim = Simulator::loadScene("cabinet1");
  const test::SceneIk ik(scenePath("cabinet1"));
  const auto object = sim->object(kObject);
  const double height = 2.0 * object.half_extents.z();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = kSpot + Eigen::Vector3d(0, 0, object.half_extents.z() + 0.001);
  sim->setObjectPose(kObject, pose);

  const Eigen::Vector3d grasp(grasp_xy.x(), grasp_xy.y(), kTableTop + height - kGraspDepth);
  const std::vector<double> seed = {1.0, 0.3, 0.0, -2.0, 0.0, 2.3, 0.785};
  const auto q_pre = ik.solve(test::SceneIk::topDown(grasp + Eigen::Vector3d(0, 0, kApproach)), seed);
  EXPECT_TRUE(q_pre.has_value());
  const auto q_grasp = ik.solve(test::SceneIk::topDown(grasp), *q_pre);
  const auto q_lift = ik.solve(test::SceneIk::topDown(grasp + Eigen::Vector3d(0, 0, kLift)), *q_pre);
  EXPECT_TRUE(q_grasp.has_value() && q_lift.has_value());
  if (!q_grasp || !q_lift) return {};

  sim->resetArm(*q_pre);
  sim->gripperMove(kGripperMaxWidth);
  sim->advance(kSettle);
  const double start_z = sim->object(kObject).base_from_object.translation().z();
  sim->followTrajectory(moveTo(*sim, *q_grasp));
  sim->advance(kMoveTime + kSettle);
  EXPECT_EQ(sim->trajectoryResult().status, TrajectoryStatus::kSucceeded) << sim->trajectoryResult().message;
  sim->gripperGrasp(kForce);
  sim->advance(kGripperMaxWidth / kGripperDefaultSpeed + kSettle);
  GraspRun run;
  run.closed = sim->gripperState();
  run.held_after_close = sim->heldObject();
  sim->followTrajectory(moveTo(*sim, *q_lift));
  sim->advance(kMoveTime + kSettle);
  run.lift = sim->trajectoryResult();
  run.held_after_lift = sim->heldObject();
  run.object_rise_m = sim->object(kObject).base_from_object.translation().z() - start_z;
  sim->stop();  // a stop must not drop what the hand holds
  sim->advance(kSettle);
  run.held_after_stop = sim->heldObject();
  return run;
}

TEST(Grasp, AClosedHandOnAnObjectLiftsIt) {
  const auto run = graspAndLift(kSpot.head<2>());
  EXPECT_TRUE(run.closed.grasping);
  EXPECT_FALSE(run.closed.moving);
  EXPECT_NEAR(run.closed.width_m, 2 * 0.033, 0.004);  // the cylinder's diameter
  EXPECT_EQ(run.held_after_close, std::optional<std::string>(kObject));
  EXPECT_EQ(run.lift.status, TrajectoryStatus::kSucceeded) << run.lift.message;
  EXPECT_EQ(run.held_after_lift, std::optional<std::string>(kObject));
  EXPECT_GT(run.object_rise_m, kLift - 0.01);
  EXPECT_EQ(run.held_after_stop, std::optional<std::string>(kObject));
}

TEST(Grasp, AnEmptyCloseDoesNotLift) {
  // Close 9 cm beside the object: nothing between the pads.
  const auto run = graspAndLift(kSpot.head<2>() + Eigen::Vector2d(0.09, 0.0));
  EXPECT_FALSE(run.closed.grasping);
  EXPECT_LT(run.closed.width_m, 0.004);
  EXPECT_FALSE(run.held_after_close.has_value());
  EXPECT_FALSE(run.held_after_lift.has_value());
  EXPECT_NEAR(run.object_rise_m, 0.0, 0.003);
}

}  // namespace
}  // namespace pats::sim
