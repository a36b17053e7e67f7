// The executor's chunk stream on the real simulator: overlapping chunks of one motion switch
// without a jump in the servo setpoint, a stream that stops leaves the arm at rest at the end of
// its last chunk's stop tail (from the joint log), and a chunk that starts in the past joins
// the motion where it is, its passed points skipped.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "motion_chunks.hpp"
#include "pats/sim/joint_log.hpp"
#include "pats/sim/simulator.hpp"

namespace pats::sim {
namespace {

constexpr double kPeriod = 0.1;          // s between chunks (the executor's default)
constexpr double kHorizon = 0.3;         // s of motion in a chunk before its stop tail
constexpr double kRestTolerance = 1e-3;  // rad
// A motion through the free space beside the robot: 0.8 rad on joint 1 in 2 s (peak 0.75 rad/s).
const std::vector<double> kGoal = {2.05, 0.7, 0.2, -1.4, 0.2, 2.2, 1.2};
constexpr double kMotionTime = 2.0;

std::vector<double> armPositions(const Simulator& sim) {
  auto q = sim.jointState().positions;
  q.resize(kArmJointCount);
  return q;
}

struct Smoothness {
  double worst_velocity_step_ratio = 0.0;  // max over steps and joints of |Δv| / (a_max · Δt)
  double worst_position_defect = 0.0;      // max |Δq − ½ (v0 + v1) Δt| (rad)
};

// Bounds checked on the commanded setpoint of every step: no velocity jump (|Δv| per 2 ms step
// below what the joint's acceleration limit allows, a_max · Δt) and no position jump (each step
// moves as its velocities say, within ½ · a_max · Δt²).
Smoothness smoothness(const std::vector<StepSample>& samples, const JointLimits& limits) {
  Smoothness out;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const double dt = samples[i].sim_time_s - samples[i - 1].sim_time_s;
    for (std::size_t j = 0; j < kArmJointCount; ++j) {
      const double dv = samples[i].commanded_velocity[j] - samples[i - 1].commanded_velocity[j];
      out.worst_velocity_step_ratio =
          std::max(out.worst_velocity_step_ratio, std::abs(dv) / (limits.max_acceleration[j] * dt));
      const double implied =
          0.5 * (samples[i].commanded_velocity[j] + samples[i - 1].commanded_velocity[j]) * dt;
      out.worst_position_defect =
          std::max(out.worst_position_defect,
                   std::abs(samples[i].commanded[j] - samples[i - 1].commanded[j] - implied));
    }
  }
  return out;
}

struct Fixture {
  std::unique_ptr<Simulator> sim = Simulator::loadScene("cabinet1");
  std::vector<StepSample> samples;
  test::QuinticMotion motion{armPositions(*sim), kGoal, kMotionTime};
  double t0 = sim->time();  // the motion's start in simulation time

  Fixture() {
    sim->setStepObserver([this](const StepSample& s) { samples.push_back(s); });
  }
  JointTrajectory chunk(int k) const {
    return test::chunkOf(motion, sim->armJointNames(), k * kPeriod, kHorizon,
                         sim->armLimits().max_acceleration);
  }
  // Largest |commanded − motion| (rad) over the samples in [from, to) of simulation time.
  double motionError(double from, double to) const {
    double worst = 0.0;
    for (const auto& s : samples) {
      if (s.sim_time_s < from || s.sim_time_s >= to) continue;
      // The setpoint of a step is the one at its start, one timestep before its stamp.
      const auto expected = motion.at(s.sim_time_s - sim->timestep() - t0);
      for (std::size_t j = 0; j < kArmJointCount; ++j)
        worst = std::max(worst, std::abs(s.commanded[j] - expected.q[j]));
    }
    return worst;
  }
};

TEST(TrajectoryStream, TwoOverlappingChunksOfOneMotionSwitchWithoutAJumpInTheSetpoint) {
  Fixture f;
  f.sim->followTrajectory(f.chunk(0), f.t0);
  // The second chunk starts 100 ms later and arrives 4 ms after its start.
  f.sim->advance(kPeriod + 0.004);
  const std::size_t switch_index = f.samples.size();
  f.sim->followTrajectory(f.chunk(1), f.t0 + kPeriod);
  f.sim->advance(kHorizon + 1.5);  // the rest of the chunk and its tail
  const auto result = f.sim->trajectoryResult();
  EXPECT_EQ(result.status, TrajectoryStatus::kSucceeded) << result.message;
  EXPECT_EQ(result.trajectories, 2U);
  EXPECT_LT(result.max_path_error_rad, 0.02);

  const auto all = smoothness(f.samples, f.sim->armLimits());
  const std::vector<StepSample> around(
      f.samples.begin() + static_cast<std::ptrdiff_t>(switch_index) - 5,
      f.samples.begin() + static_cast<std::ptrdiff_t>(switch_index) + 5);
  const auto at_switch = smoothness(around, f.sim->armLimits());
  std::printf(
      "two chunks: |dv|/(a_max dt) %.3f at the switch, %.3f overall; position defect %.2g "
      "rad; setpoint − motion %.2g rad\n",
      at_switch.worst_velocity_step_ratio, all.worst_velocity_step_ratio, all.worst_position_defect,
      f.motionError(f.t0, f.t0 + kPeriod + kHorizon));
  EXPECT_LT(at_switch.worst_velocity_step_ratio, 0.5);
  EXPECT_LT(all.worst_velocity_step_ratio, 1.0);
  EXPECT_LT(all.worst_position_defect, 0.5 * 1.875 * 0.002 * 0.002);
  // Until the second chunk's tail the setpoint is the motion itself.
  EXPECT_LT(f.motionError(f.t0, f.t0 + kPeriod + kHorizon), 1e-5);
}

TEST(TrajectoryStream, AStreamThatStopsLeavesTheArmAtRestByTheEndOfTheLastChunksTail) {
  Fixture f;
  const auto log_path =
      std::filesystem::path(PATS_BINARY_DIR) / "tests" / "trajectory_stream_rest.csv";
  JointLogWriter log(log_path, f.sim->armJointNames());
  f.sim->setStepObserver([&](const StepSample& s) {
    f.samples.push_back(s);
    log.record(s, s.sim_time_s);
  });
  // Five chunks, each 3 ms late, then nothing: the arm is at its fastest when the stream stops.
  constexpr int kChunks = 5;
  double rest_by = 0.0;
  for (int k = 0; k < kChunks; ++k) {
    f.sim->advance(f.t0 + k * kPeriod + 0.003 - f.sim->time());
    const auto chunk = f.chunk(k);
    f.sim->followTrajectory(chunk, f.t0 + k * kPeriod);
    rest_by = f.t0 + k * kPeriod + test::endOf(chunk);
  }
  const double speed_at_stop = std::abs(f.motion.at((kChunks - 1) * kPeriod + kHorizon).v[0]);
  ASSERT_GT(speed_at_stop, 0.5) << "the stream should stop while the arm moves fast";
  f.sim->advance(rest_by - f.sim->time() + 1.0);
  ASSERT_FALSE(log.failed());

  const JointLog read = readJointLog(log_path);
  ASSERT_FALSE(read.rows.empty());
  const auto& last = read.rows.back().measured;
  double worst_after = 0.0;
  for (const auto& row : read.rows) {
    if (row.sim_time_s < rest_by) continue;
    for (std::size_t j = 0; j < kArmJointCount; ++j)
      worst_after = std::max(worst_after, std::abs(row.measured[j] - last[j]));
  }
  const auto rested = lastMotionWallTime(read, kRestTolerance);  // wall = sim time in this log
  ASSERT_TRUE(rested.has_value());
  std::printf(
      "stop tail: stream stopped at %.2f rad/s, tail ends %.3f s after the last chunk's "
      "start; at rest (1 mrad) %.3f s before its end; largest deviation after it %.2g rad\n",
      speed_at_stop, rest_by - f.t0 - (kChunks - 1) * kPeriod, rest_by - *rested, worst_after);
  EXPECT_LE(*rested, rest_by);
  EXPECT_LT(worst_after, kRestTolerance);
  EXPECT_EQ(f.sim->trajectoryResult().status, TrajectoryStatus::kSucceeded);
  EXPECT_EQ(f.sim->trajectoryResult().trajectories, static_cast<std::size_t>(kChunks));
  const auto smooth = smoothness(f.samples, f.sim->armLimits());
  EXPECT_LT(smooth.worst_velocity_step_ratio, 1.0);
}

TEST(TrajectoryStream, AChunkThatStartsInThePastJoinsTheMotionWhereItIs) {
  // The second chunk arrives 50 ms after its start: its first five points have passed.
  const auto run = [](bool stamped) {
    Fixture f;
    f.sim->followTrajectory(f.chunk(0), f.t0);
    f.sim->advance(kPeriod + 0.05);
    const auto before = f.sim->armSetpoint();
    const std::size_t switch_index = f.samples.size();
    if (stamped) {
      f.sim->followTrajectory(f.chunk(1), f.t0 + kPeriod);
    } else {
      f.sim->followTrajectory(f.chunk(1));  // as if it started on receipt
    }
    const auto after = f.sim->armSetpoint();
    f.sim->advance(0.2);
    std::vector<double> jump(kArmJointCount);
    for (std::size_t j = 0; j < kArmJointCount; ++j)
      jump[j] = std::abs(after.positions[j] - before.positions[j]) +
                std::abs(after.velocities[j] - before.velocities[j]);
    const double error =
        f.motionError(f.samples[switch_index].sim_time_s, f.t0 + kPeriod + kHorizon);
    const std::vector<StepSample> tail(
        f.samples.begin() + static_cast<std::ptrdiff_t>(switch_index) - 1, f.samples.end());
    return std::tuple{*std::max_element(jump.begin(), jump.end()), error,
                      smoothness(tail, f.sim->armLimits()).worst_velocity_step_ratio};
  };
  const auto [jump, error, ratio] = run(true);
  const auto [control_jump, control_error, control_ratio] = run(false);
  std::printf(
      "late chunk: setpoint − motion %.2g rad (started on receipt instead: %.2g rad); "
      "|dv|/(a_max dt) %.3f\n",
      error, control_error, ratio);
  // The current setpoint carries over unchanged, then the chunk's points at their own times.
  EXPECT_LT(jump, 1e-12);
  EXPECT_LT(error, 1e-5);
  EXPECT_LT(ratio, 1.0);
  // Control: the same chunk taken as starting on receipt runs 50 ms behind the motion.
  EXPECT_GT(control_error, 0.005);
  EXPECT_LT(control_jump, 1e-12);
}

}  // namespace
}  // namespace pats::sim
