// The follower's replacement rule (ros2_control's joint trajectory controller) on hand-built
// trajectories and on a stream of overlapping chunks with stop tails, without physics.
#include "pats/sim/trajectory_follower.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "motion_chunks.hpp"

namespace pats::sim {
namespace {

constexpr double kStart = 10.0;
constexpr double kStep = 0.002;  // s, the simulator's physics step

JointTrajectory oneJoint(bool with_velocities) {
  JointTrajectory t;
  t.joint_names = {"a"};
  t.points.push_back(
      {{1.0}, with_velocities ? std::vector<double>{0.0} : std::vector<double>{}, 2.0, {}});
  return t;
}

// q = t (1 rad/s) on one joint, points at 1, 2, … `count` s.
JointTrajectory constantVelocity(int count, double offset = 0.0) {
  JointTrajectory t;
  t.joint_names = {"a"};
  for (int i = 1; i <= count; ++i) t.points.push_back({{offset + i}, {1.0}, double(i), {}});
  return t;
}

TrajectoryFollower heldAt(double q) {
  TrajectoryFollower follower;
  follower.hold({q}, kStart);
  return follower;
}

TEST(TrajectoryFollower, LinearInterpolationFromTheHeldPosition) {
  auto follower = heldAt(0.0);
  EXPECT_FALSE(follower.active());
  follower.replace(oneJoint(false), kStart, kStart, {});
  ASSERT_TRUE(follower.active());
  const auto mid = follower.setpoint(kStart + 0.5);
  EXPECT_DOUBLE_EQ(mid.positions[0], 0.25);
  EXPECT_DOUBLE_EQ(mid.velocities[0], 0.5);
  const auto after = follower.setpoint(kStart + 5.0);
  EXPECT_DOUBLE_EQ(after.positions[0], 1.0);
  EXPECT_DOUBLE_EQ(after.velocities[0], 0.0);
}

TEST(TrajectoryFollower, HermiteInterpolationIsSmoothAtRest) {
  auto follower = heldAt(0.0);
  follower.replace(oneJoint(true), kStart, kStart, {});
  const auto mid = follower.setpoint(kStart + 1.0);
  EXPECT_NEAR(mid.positions[0], 0.5, 1e-12);
  EXPECT_NEAR(mid.velocities[0], 0.75,
              1e-12);  // 1.5 · Δq / T at the middle of a rest-to-rest cubic
  EXPECT_NEAR(follower.setpoint(kStart).velocities[0], 0.0, 1e-12);
}

TEST(TrajectoryFollower, AReplacementStartsFromTheCommandedPositionAndVelocity) {
  auto follower = heldAt(0.0);
  follower.replace(constantVelocity(4), kStart, kStart, {});
  // Half-way, a trajectory that goes back to 0 in 1 s replaces it; at the junction the setpoint
  // is the one commanded (1.5 rad at 1 rad/s), not a stop and not a jump.
  const double now = kStart + 1.5;
  const auto before = follower.setpoint(now);
  ASSERT_NEAR(before.positions[0], 1.5, 1e-12);
  ASSERT_NEAR(before.velocities[0], 1.0, 1e-12);
  JointTrajectory back;
  back.joint_names = {"a"};
  back.points.push_back({{0.0}, {0.0}, 1.0, {}});
  follower.replace(back, now, now, {});
  const auto at = follower.setpoint(now);
  EXPECT_NEAR(at.positions[0], 1.5, 1e-12);
  EXPECT_NEAR(at.velocities[0], 1.0, 1e-12);
  // Cubic Hermite from (1.5, 1) to (0, 0) over 1 s: at the middle 0.875 rad, −2 rad/s.
  const auto mid = follower.setpoint(now + 0.5);
  EXPECT_NEAR(mid.positions[0], 0.5 * 1.5 + 0.125 * 1.0, 1e-12);
  EXPECT_NEAR(mid.velocities[0], -1.5 * 1.5 / 1.0 - 0.25 * 1.0, 1e-12);
  EXPECT_NEAR(follower.setpoint(now + 1.0).positions[0], 0.0, 1e-12);
  // One execution across the replacement: still executing, two trajectories, not stopped.
  EXPECT_EQ(follower.result().status, TrajectoryStatus::kExecuting);
  EXPECT_EQ(follower.result().trajectories, 2U);
  follower.update(now + 1.0, {0.0});
  EXPECT_EQ(follower.result().status, TrajectoryStatus::kSucceeded);
  EXPECT_EQ(follower.result().trajectories, 2U);
}

TEST(TrajectoryFollower, PointsThatHavePassedAreSkipped) {
  auto follower = heldAt(0.0);
  follower.replace(constantVelocity(10), kStart, kStart, {});
  const double now = kStart + 2.25;
  // A trajectory that started 1.5 s ago: points at 1 s (passed, far away) and at 2 s, 3 s
  // (0.5 rad above the running one). normalizeTrajectory keeps the points to come; the follower
  // goes from the current setpoint to the one at 2 s, never through the one at 1 s.
  const JointLimits limits{{"a"}, {-100.0}, {100.0}, {10.0}, {}, false};
  const double start = now - 1.5;
  const auto junction = follower.setpoint(now);
  auto late = constantVelocity(3, 0.5 + 0.75);
  late.points[0].positions[0] = -5.0;  // far away: heading for it would show
  const auto kept = normalizeTrajectory(
      late, limits, TrajectoryJunction{junction.positions, junction.velocities, 1.5});
  ASSERT_EQ(kept.points.size(), 2U);
  EXPECT_DOUBLE_EQ(kept.points[0].time_from_start, 2.0);
  follower.replace(kept, start, now, {});
  EXPECT_NEAR(follower.setpoint(now).positions[0], 2.25, 1e-12);
  EXPECT_NEAR(follower.setpoint(now).velocities[0], 1.0, 1e-12);
  EXPECT_NEAR(follower.setpoint(start + 2.0).positions[0], 3.25, 1e-12);
  EXPECT_NEAR(follower.setpoint(start + 3.0).positions[0], 4.25, 1e-12);
  for (double t = now; t < start + 2.0; t += kStep) {
    EXPECT_GT(follower.setpoint(t).positions[0], 2.25 - 1e-12)
        << "went back towards a passed point";
  }
}

TEST(TrajectoryFollower, ALaterStartLetsTheCurrentTrajectoryGoOnUntilThen) {
  auto follower = heldAt(0.0);
  follower.replace(constantVelocity(10), kStart, kStart, {});
  const TrajectoryFollower unreplaced = follower;
  const double now = kStart + 1.0;
  JointTrajectory stop;
  stop.joint_names = {"a"};
  stop.points.push_back({{1.7}, {0.0}, 0.4, {}});  // from (1.5, 1) at rest 0.2 rad later
  follower.replace(stop, now + 0.5, now, {});
  for (double t = now; t <= now + 0.5; t += kStep) {
    EXPECT_NEAR(follower.setpoint(t).positions[0], unreplaced.setpoint(t).positions[0], 1e-9) << t;
    EXPECT_NEAR(follower.setpoint(t).velocities[0], 1.0, 1e-9) << t;
  }
  EXPECT_NEAR(follower.setpoint(now + 0.9).positions[0], 1.7, 1e-12);
  EXPECT_NEAR(follower.setpoint(now + 5.0).positions[0], 1.7, 1e-12);
  EXPECT_EQ(follower.setpoint(now + 5.0).velocities[0], 0.0);
}

TEST(TrajectoryFollower, AnEmptyTrajectoryHoldsTheSetpointPositionAtOnce) {
  auto follower = heldAt(0.0);
  follower.replace(constantVelocity(4), kStart, kStart, {});
  const double now = kStart + 1.25;
  follower.holdSetpoint(now);
  EXPECT_EQ(follower.result().status, TrajectoryStatus::kStopped);
  EXPECT_FALSE(follower.active());
  EXPECT_NEAR(follower.setpoint(now).positions[0], 1.25, 1e-12);
  EXPECT_EQ(follower.setpoint(now).velocities[0], 0.0);
  EXPECT_NEAR(follower.setpoint(now + 3.0).positions[0], 1.25, 1e-12);
  // From the hold a new trajectory starts at rest from the held position.
  follower.replace(oneJoint(true), now, now, {});
  EXPECT_NEAR(follower.setpoint(now).positions[0], 1.25, 1e-12);
  EXPECT_EQ(follower.setpoint(now).velocities[0], 0.0);
  EXPECT_EQ(follower.result().trajectories, 1U);
}

TEST(TrajectoryFollower, SucceedsAbortsAndStops) {
  TrajectoryTolerances tolerances;
  tolerances.path_rad = 0.1;
  tolerances.goal_rad = 0.01;
  tolerances.goal_time_s = 0.5;
  auto follower = heldAt(0.0);
  follower.replace(oneJoint(false), kStart, kStart, tolerances);
  follower.update(kStart + 1.0, {0.5});
  EXPECT_TRUE(follower.active());
  follower.update(kStart + 2.0, {0.995});
  EXPECT_EQ(follower.result().status, TrajectoryStatus::kSucceeded);
  // Holding the goal (the last point), not the measured position.
  EXPECT_DOUBLE_EQ(follower.setpoint(kStart + 3.0).positions[0], 1.0);

  follower = heldAt(0.0);
  follower.replace(oneJoint(false), kStart, kStart, tolerances);
  follower.update(kStart + 1.0, {0.2});  // 0.3 rad behind
  EXPECT_EQ(follower.result().status, TrajectoryStatus::kAborted);
  EXPECT_NEAR(follower.result().max_path_error_rad, 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(follower.setpoint(kStart + 1.5).positions[0], 0.2);  // holds where it is

  follower = heldAt(0.0);
  follower.replace(oneJoint(false), kStart, kStart, tolerances);
  follower.update(kStart + 2.2, {0.95});
  EXPECT_TRUE(follower.active());  // still within the goal time
  follower.update(kStart + 2.6, {0.95});
  EXPECT_EQ(follower.result().status, TrajectoryStatus::kAborted);

  follower = heldAt(0.0);
  follower.replace(oneJoint(false), kStart, kStart, tolerances);
  follower.stop({0.3}, kStart + 1.0);
  EXPECT_EQ(follower.result().status, TrajectoryStatus::kStopped);
  EXPECT_FALSE(follower.active());
  EXPECT_DOUBLE_EQ(follower.setpoint(kStart + 1.5).positions[0], 0.3);
}

// The executor's stream: every 100 ms the next 300 ms of a motion plus a stop tail, each chunk
// arriving a few ms after its start (its first points already passed).
struct StreamRun {
  double max_velocity_step = 0.0;    // largest |Δv| between 2 ms samples (rad/s)
  double max_position_defect = 0.0;  // largest |Δq − ½ (v0 + v1) Δt| (rad)
  double max_motion_error = 0.0;     // largest |setpoint − motion| while streaming (rad)
  double rest_time = 0.0;            // sim time of the last knot of the last chunk
  TrajectoryFollower follower;
};

const std::vector<double> kAcceleration = {3.75, 1.875, 2.5, 3.125, 3.75, 5.0, 5.0};  // rad/s²
const std::vector<std::string> kNames = {"j1", "j2", "j3", "j4", "j5", "j6", "j7"};

StreamRun stream(int chunks, double latency_s) {
  const test::QuinticMotion motion({0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.0},
                                   {0.6, 0.4, -0.5, -1.0, 0.3, 1.9, 0.7}, 2.0);
  const JointLimits limits{kNames,
                           std::vector<double>(7, -3.0),
                           std::vector<double>(7, 3.0),
                           std::vector<double>(7, 2.175),
                           kAcceleration,
                           true};
  StreamRun run;
  run.follower.hold(motion.at(0.0).q, kStart);
  double t = kStart;
  TrajectoryFollower::Setpoint previous = run.follower.setpoint(t);
  int sent = 0;
  double end = kStart;
  while (t < kStart + 3.0) {
    const double chunk_start = kStart + 0.1 * sent;
    if (sent < chunks && t >= chunk_start + latency_s) {
      const auto chunk = test::chunkOf(motion, kNames, 0.1 * sent, 0.3, kAcceleration);
      const auto junction = run.follower.setpoint(t);
      const auto kept = normalizeTrajectory(
          chunk, limits,
          TrajectoryJunction{junction.positions, junction.velocities, t - chunk_start});
      run.follower.replace(kept, chunk_start, t, {});
      end = chunk_start + test::endOf(chunk);
      ++sent;
    }
    t += kStep;
    const auto now = run.follower.setpoint(t);
    for (std::size_t j = 0; j < 7; ++j) {
      run.max_velocity_step =
          std::max(run.max_velocity_step, std::abs(now.velocities[j] - previous.velocities[j]));
      run.max_position_defect =
          std::max(run.max_position_defect,
                   std::abs(now.positions[j] - previous.positions[j] -
                            0.5 * (now.velocities[j] + previous.velocities[j]) * kStep));
      if (t < kStart + std::min(0.1 * (chunks - 1) + 0.3, motion.duration())) {
        run.max_motion_error =
            std::max(run.max_motion_error, std::abs(now.positions[j] - motion.at(t - kStart).q[j]));
      }
    }
    previous = now;
  }
  run.rest_time = end;
  return run;
}

TEST(TrajectoryFollower, AStreamOfOverlappingChunksIsFollowedWithoutJumps) {
  // The whole 2 s motion in 20 chunks, each 3 ms late.
  const auto run = stream(20, 0.003);
  std::printf(
      "stream: max |dv| %.3g rad/s per step, position defect %.3g rad, motion error %.3g rad\n",
      run.max_velocity_step, run.max_position_defect, run.max_motion_error);
  // No velocity jump: between 2 ms samples the velocity changes by less than the largest
  // acceleration limit allows (5 rad/s² · 2 ms); no position jump: each step is what its
  // velocities imply, within ½ · 5 rad/s² · (2 ms)².
  EXPECT_LT(run.max_velocity_step, 5.0 * kStep);
  EXPECT_LT(run.max_position_defect, 0.5 * 5.0 * kStep * kStep);
  EXPECT_LT(run.max_motion_error, 1e-4);
  EXPECT_LE(run.follower.knotCount(), 80U);  // the stream does not pile up knots
  EXPECT_EQ(run.follower.result().trajectories, 20U);
}

TEST(TrajectoryFollower, AStreamThatStopsComesToRestAtTheEndOfTheLastChunksTail) {
  // Five chunks, then nothing: the arm is moving fast when the stream stops.
  auto run = stream(5, 0.003);
  EXPECT_LT(run.max_velocity_step, 5.0 * kStep);
  EXPECT_LT(run.max_position_defect, 0.5 * 5.0 * kStep * kStep);
  const auto rest = run.follower.setpoint(run.rest_time);
  for (double v : rest.velocities) EXPECT_EQ(v, 0.0);
  for (double t = run.rest_time; t < run.rest_time + 1.0; t += 0.1) {
    EXPECT_EQ(run.follower.setpoint(t).positions, rest.positions);
  }
  // Just before the end of the tail the velocity is already nearly zero (a smooth stop).
  for (double v : run.follower.setpoint(run.rest_time - kStep).velocities)
    EXPECT_LT(std::abs(v), 0.02);
}

}  // namespace
}  // namespace pats::sim
