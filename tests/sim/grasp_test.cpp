// Grasping is physics: a closed hand on an object lifts it by friction, an empty close does not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pats/sim/resource_locator.hpp"
#include "pats/sim/simulator.hpp"
#include "scene_ik.hpp"

namespace pats::sim {
namespace {

constexpr const char* kObject = "green_cylinder";
constexpr double kTableTop = 0.02;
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
  t.points.push_back({goal, {}, kMoveTime, {}});
  return t;
}

struct GraspRun {
  GripperState open;  ///< the open hand around the object, before the close
  GripperState closed;
  std::optional<std::string> held_after_close;
  std::optional<std::string> held_after_lift;
  std::optional<std::string> held_after_stop;
  GripperState after_stop;  ///< the hand after the arm's and the hand's stop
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
  GraspRun run;
  run.open = sim->gripperState();
  sim->gripperGrasp(kForce);
  sim->advance(kGripperMaxWidth / kGripperDefaultSpeed + kSettle);
  run.closed = sim->gripperState();
  run.held_after_close = sim->heldObject();
  sim->followTrajectory(moveTo(*sim, *q_lift));
  sim->advance(kMoveTime + kSettle);
  run.lift = sim->trajectoryResult();
  run.held_after_lift = sim->heldObject();
  run.object_rise_m = sim->object(kObject).base_from_object.translation().z() - start_z;
  // A STOP (the arm's and the hand's, as the executor sends both) must not drop what it holds.
  sim->stop();
  sim->gripperStop();
  sim->advance(kSettle);
  run.held_after_stop = sim->heldObject();
  run.after_stop = sim->gripperState();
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
  // Still squeezing with the grasp's force after the stop, not merely holding its position.
  EXPECT_TRUE(run.after_stop.grasping);
  EXPECT_DOUBLE_EQ(run.after_stop.force_limit_n, run.closed.force_limit_n);
  // The measured grip force: the grasp's squeeze while it holds (the executor's "holding" test
  // after a restart is ≥ half the grasp force), nothing while the hand is open around it.
  EXPECT_GT(run.closed.force_n, 0.5 * kForce);
  EXPECT_LT(run.closed.force_n, 1.5 * kForce);
  EXPECT_GT(run.after_stop.force_n, 0.5 * kForce);
  EXPECT_LT(run.open.force_n, 0.5);
  std::printf("grip force: open %.3f N, closed %.2f N, after the stop %.2f N (grasp force %.0f N)\n",
              run.open.force_n, run.closed.force_n, run.after_stop.force_n, kForce);
}

TEST(Grasp, AnEmptyCloseDoesNotLift) {
  // Close 9 cm beside the object: nothing between the pads.
  const auto run = graspAndLift(kSpot.head<2>() + Eigen::Vector2d(0.09, 0.0));
  EXPECT_FALSE(run.closed.grasping);
  EXPECT_LT(run.closed.width_m, 0.004);
  EXPECT_LT(run.closed.force_n, 0.5);  // pads closed on each other: no grip force
  EXPECT_FALSE(run.held_after_close.has_value());
  EXPECT_FALSE(run.held_after_lift.has_value());
  EXPECT_NEAR(run.object_rise_m, 0.0, 0.003);
}

// A smooth joint move (quintic time law, zero velocity and acceleration at both ends) from
// `from` to `to` in `seconds`, as waypoints with velocities.
JointTrajectory smoothMove(const Simulator& sim, const std::vector<double>& from, const std::vector<double>& to,
                           double seconds) {
  constexpr int kPoints = 25;
  JointTrajectory t;
  t.joint_names = sim.armJointNames();
  for (int i = 1; i <= kPoints; ++i) {
    const double u = static_cast<double>(i) / kPoints;
    const double s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
    const double ds = 30.0 * u * u * (1.0 - u) * (1.0 - u) / seconds;
    JointTrajectoryPoint point;
    for (std::size_t j = 0; j < from.size(); ++j) {
      point.positions.push_back(from[j] + s * (to[j] - from[j]));
      point.velocities.push_back(ds * (to[j] - from[j]));
    }
    point.time_from_start = u * seconds;
    t.points.push_back(std::move(point));
  }
  return t;
}

// Shortest duration of smoothMove within `fraction` of every joint's velocity limit (the quintic
// peaks at 1.875 × the mean speed).
double fastMoveTime(const Simulator& sim, const std::vector<double>& from, const std::vector<double>& to,
                    double fraction) {
  double seconds = 0.1;
  for (std::size_t j = 0; j < from.size(); ++j) {
    seconds = std::max(seconds, 1.875 * std::abs(to[j] - from[j]) / (fraction * sim.armLimits().max_velocity[j]));
  }
  return seconds;
}

struct SideGraspRun {
  bool closed = false;                  // the hand reported a grasp after closing
  std::optional<std::string> held_end;  // both pads on the object after the carry and a rest
  int not_grasping_samples = 0;         // gripperState().grasping false while carrying
  double max_slip_m = 0.0;              // object origin's largest move relative to the TCP
  double max_turn_rad = 0.0;            // and its largest rotation relative to the hand
  TrajectoryResult carry;
  std::string touched;                  // what else the object touched after the lift began
};

// A side grasp like the executor's inside a cabinet (jaws horizontal, TCP 2 cm past the surface
// facing the hand, at the object's mid height), a lift, then a fast carry (90 % of the joints'
// velocity limits) that ends with the hand pointing down, where gravity pulls the object out
// along the fingers; then a rest.
SideGraspRun sideGraspLiftAndCarry(const char* name) {
  auto sim = Simulator::loadScene("cabinet1");
  const test::SceneIk ik(scenePath("cabinet1"));
  const auto object = sim->object(name);
  const double radius = object.half_extents.x();
  const Eigen::Vector3d centre(0.42, 0.60, sim->surfaceHeight(kPlaceTableGeom) + object.half_extents.z() + 0.001);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = centre;
  sim->setObjectPose(name, pose);

  const double yaw = std::atan2(centre.y(), centre.x());  // approach away from the base
  const Eigen::Vector3d approach(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d grasp = centre - (radius - 0.02) * approach;
  const std::vector<std::vector<double>> seeds = {{0.9, 0.3, 0.0, -2.0, 0.0, 2.3, 0.785},
                                                  {0.9, 0.0, 0.0, -2.2, 1.5, 1.5, 0.0},
                                                  {0.9, 0.5, 0.0, -1.5, 0.0, 1.8, 0.785}};
  const auto q_pre = ik.solveFromSeeds(test::SceneIk::frontal(grasp - 0.12 * approach, yaw), seeds);
  EXPECT_TRUE(q_pre.has_value());
  if (!q_pre) return {};
  const auto q_grasp = ik.solve(test::SceneIk::frontal(grasp, yaw), *q_pre);
  const auto q_lift = ik.solve(test::SceneIk::frontal(grasp + Eigen::Vector3d(0, 0, 0.10), yaw), *q_pre);
  const auto q_carry = ik.solveFromSeeds(test::SceneIk::topDown(Eigen::Vector3d(0.25, 0.45, 0.30)),
                                         {{1.0, 0.0, 0.0, -2.0, 0.0, 2.0, 0.785}});
  EXPECT_TRUE(q_grasp && q_lift && q_carry);
  if (!q_grasp || !q_lift || !q_carry) return {};

  sim->resetArm(*q_pre);
  sim->gripperMove(std::min(kGripperMaxWidth, 2.0 * radius + 0.02));
  sim->advance(kSettle);
  sim->followTrajectory(smoothMove(*sim, *q_pre, *q_grasp, kMoveTime));
  sim->advance(kMoveTime + kSettle);
  sim->gripperGrasp(kForce);
  sim->advance(1.0);
  SideGraspRun run;
  run.closed = sim->gripperState().grasping && sim->heldObject() == std::optional<std::string>(name);
  const Eigen::Isometry3d reference = sim->tcpPose().inverse() * sim->object(name).base_from_object;
  const auto watch = [&](double seconds, bool check_touch) {
    for (double t = 0.0; t < seconds; t += 0.01) {
      sim->advance(0.01);
      const Eigen::Isometry3d now = sim->tcpPose().inverse() * sim->object(name).base_from_object;
      run.max_slip_m = std::max(run.max_slip_m, (now.translation() - reference.translation()).norm());
      run.max_turn_rad = std::max(run.max_turn_rad, Eigen::AngleAxisd(now.linear() * reference.linear().transpose()).angle());
      if (!sim->gripperState().grasping) ++run.not_grasping_samples;
      for (const auto& c : sim->contacts()) {
        const bool pad = c.geom1 == "left_pad" || c.geom1 == "right_pad" || c.geom2 == "left_pad" || c.geom2 == "right_pad";
        if (check_touch && (c.body1 == name || c.body2 == name) && !pad && c.normal_force_n > 0.5 && run.touched.empty()) {
          run.touched = c.body1 == name ? c.body2 + "/" + c.geom2 : c.body1 + "/" + c.geom1;
        }
      }
    }
  };
  sim->followTrajectory(smoothMove(*sim, *q_grasp, *q_lift, 1.0));
  watch(1.0 + kSettle, false);  // leaves the table
  const double carry_time = fastMoveTime(*sim, *q_lift, *q_carry, 0.9);
  sim->followTrajectory(smoothMove(*sim, *q_lift, *q_carry, carry_time));
  watch(carry_time, true);  // the pads alone hold it from here on
  run.carry = sim->trajectoryResult();
  watch(3.0, true);  // at rest, hand pointing down
  run.held_end = sim->heldObject();
  return run;
}

// A real Panda hand with rubber pads holds a 0.14 kg cylinder squeezed at 40 N through such a
// carry without a visible slip: friction alone can carry ~100 N along the fingers here.
TEST(Grasp, ASideGraspedCylinderStaysInTheHandThroughALiftAndAFastCarry) {
  const auto run = sideGraspLiftAndCarry("green_cylinder");
  EXPECT_TRUE(run.closed);
  EXPECT_EQ(run.carry.status, TrajectoryStatus::kSucceeded) << run.carry.message;
  EXPECT_EQ(run.touched, "");  // held by the pads alone
  EXPECT_EQ(run.held_end, std::optional<std::string>("green_cylinder"));
  EXPECT_LT(run.max_slip_m, 0.005);
  EXPECT_LT(run.max_turn_rad, 0.09);  // 5°
  // The hand's report must not flicker while it holds (the executor checks it after each motion).
  EXPECT_EQ(run.not_grasping_samples, 0);
}

// The same for a hollow pen holder: the pads squeeze two of its 16 thin wall segments.
TEST(Grasp, ASideGraspedPenHolderStaysInTheHandThroughALiftAndAFastCarry) {
  const auto run = sideGraspLiftAndCarry("blue_pen_holder");
  EXPECT_TRUE(run.closed);
  EXPECT_EQ(run.carry.status, TrajectoryStatus::kSucceeded) << run.carry.message;
  EXPECT_EQ(run.touched, "");
  EXPECT_EQ(run.held_end, std::optional<std::string>("blue_pen_holder"));
  EXPECT_LT(run.max_slip_m, 0.005);
  EXPECT_LT(run.max_turn_rad, 0.09);
  EXPECT_EQ(run.not_grasping_samples, 0);
}

}  // namespace
}  // namespace pats::sim
