#include "pats/executor/execution_steps.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "pats/executor/task_planner.hpp"

namespace pats::executor {
namespace {

motion::Trajectory seconds(double d) {
  motion::Trajectory t;
  t.times = {0.0, d};
  t.positions = {Eigen::VectorXd::Zero(7), Eigen::VectorXd::Ones(7)};
  return t;
}

std::vector<std::string> phasesOf(const std::vector<ExecutionStep>& steps) {
  std::vector<std::string> out;
  for (const auto& s : steps) out.emplace_back(toString(s.phase));
  return out;
}

TEST(ExecutionSteps, GraspOpensApproachesClosesLiftsAndCarries) {
  PlannedGrasp plan;
  plan.motion.transitTrajectory = seconds(3.0);
  plan.motion.approachTrajectory = seconds(1.0);
  plan.motion.liftTrajectory = seconds(1.0);
  plan.withdraw = seconds(1.5);
  plan.carry = seconds(2.0);
  GripperSettings gripper;
  gripper.graspForce = 30.0;
  const auto steps = graspSteps(plan, gripper);
  EXPECT_EQ(phasesOf(steps), (std::vector<std::string>{"approaching", "approaching", "approaching",
                                                       "grasping", "lifting", "lifting", "lifting"}));
  EXPECT_EQ(steps[0].gripperMode, GripperMode::kMove);
  EXPECT_DOUBLE_EQ(steps[0].gripperWidth, 0.08);
  EXPECT_EQ(steps[3].gripperMode, GripperMode::kGrasp);
  EXPECT_DOUBLE_EQ(steps[3].gripperForce, 30.0);
  EXPECT_TRUE(steps[3].mustGrasp);
  EXPECT_TRUE(steps[4].mustStillHold);
  EXPECT_TRUE(steps[5].mustStillHold);
  EXPECT_TRUE(steps[6].mustStillHold);
  EXPECT_EQ(steps[5].what, "the withdrawal");
  plan.preshape = 0.065;  // the hand opens only to the object's width plus clearance
  EXPECT_DOUBLE_EQ(graspSteps(plan, gripper)[0].gripperWidth, 0.065);
  plan.withdraw = {};
  plan.carry = {};
  EXPECT_EQ(graspSteps(plan, gripper).size(), 5U);  // no withdrawal or carry found: stays lifted
}

TEST(ExecutionSteps, PlaceLowersReleasesRetreatsAndGoesHome) {
  PlannedPlace plan;
  plan.transit = seconds(3.0);
  plan.lower = seconds(1.0);
  plan.retreat = seconds(1.0);
  plan.home = seconds(2.0);
  const auto steps = placeSteps(plan, GripperSettings{});
  EXPECT_EQ(phasesOf(steps), (std::vector<std::string>{"placing", "placing", "releasing", "retreating",
                                                       "retreating"}));
  EXPECT_EQ(steps[2].kind, ExecutionStep::Kind::kGripper);
  EXPECT_FALSE(steps[2].mustGrasp);
  // Until the hand opens it must still hold the object; after that it holds nothing.
  EXPECT_TRUE(steps[0].mustStillHold);
  EXPECT_TRUE(steps[1].mustStillHold);
  EXPECT_FALSE(steps[2].mustStillHold);
  EXPECT_FALSE(steps[3].mustStillHold);
  EXPECT_FALSE(steps[4].mustStillHold);
}

TEST(ExecutionSteps, ProgressGrowsWithTheSteps) {
  PlannedPlace plan;
  plan.transit = seconds(3.0);
  plan.lower = seconds(1.0);
  plan.retreat = seconds(1.0);
  plan.home = seconds(4.0);
  const auto steps = placeSteps(plan, GripperSettings{});  // weights 3, 1, 1, 1, 4 = 10
  EXPECT_FLOAT_EQ(progressAt(steps, 0, 0.0), 0.0F);
  EXPECT_FLOAT_EQ(progressAt(steps, 0, 0.5), 0.15F);
  EXPECT_FLOAT_EQ(progressAt(steps, 2, 0.0), 0.4F);
  EXPECT_FLOAT_EQ(progressAt(steps, 4, 1.0), 1.0F);
  EXPECT_FLOAT_EQ(progressAt(steps, 4, 7.0), 1.0F);
  float previous = 0.0F;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const float p = progressAt(steps, i, 0.5);
    EXPECT_GT(p, previous);
    previous = p;
  }
}


// A side grasp pitched 20° down (tool axis into the shelf, jaws horizontal): every release pose
// tried for the place must hold the object as it stood at the grasp, i.e. keep "up" in the hand's
// frame. A turn of 180° about the tool axis (the former alternative) stands it on its head.
TEST(PlaceReleaseCandidates, KeepTheHeldObjectUpright) {
  const double pitch = 20.0 * M_PI / 180.0;
  const Eigen::Vector3d z(std::cos(pitch), 0.0, -std::sin(pitch));  // approach: +x and down
  const Eigen::Vector3d y(0.0, 1.0, 0.0);                            // jaws close along y
  Eigen::Isometry3d side = Eigen::Isometry3d::Identity();
  side.linear().col(0) = y.cross(z);
  side.linear().col(1) = y;
  side.linear().col(2) = z;
  side.translation() = Eigen::Vector3d(0.3, 0.4, 0.2);  // on a table beside the base
  Eigen::Isometry3d top = Eigen::Isometry3d::Identity();
  top.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                 Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  for (const auto type : {grasp::GraspType::Side, grasp::GraspType::Top}) {
    const Eigen::Isometry3d& release = type == grasp::GraspType::Side ? side : top;
    const auto candidates = releaseCandidates(release, type);
    ASSERT_GE(candidates.size(), 2U);
    // The grasp's own heading is among them; a side grasp's first points away from the base.
    EXPECT_TRUE(std::any_of(candidates.begin(), candidates.end(),
                            [&](const Eigen::Isometry3d& c) { return c.isApprox(release); }));
    if (type == grasp::GraspType::Side) {
      const Eigen::Vector2d first = candidates.front().linear().col(2).head<2>().normalized();
      EXPECT_GT(first.dot(release.translation().head<2>().normalized()), 1.0 - 1e-9);
    } else {
      EXPECT_TRUE(candidates.front().isApprox(release));
    }
    const Eigen::Vector3d upInHand = release.linear().transpose() * up;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const auto& c = candidates[i];
      EXPECT_LT((c.linear().transpose() * up - upInHand).norm(), 1e-9) << "candidate " << i;
      EXPECT_LT((c.translation() - release.translation()).norm(), 1e-12) << "candidate " << i;
      for (std::size_t j = 0; j < i; ++j) {
        EXPECT_GT((c.linear() - candidates[j].linear()).norm(), 0.1) << i << " repeats " << j;
      }
    }
  }
}

}  // namespace
}  // namespace pats::executor
