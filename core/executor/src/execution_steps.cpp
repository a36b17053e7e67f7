#include "pats/executor/execution_steps.hpp"

#include <algorithm>

namespace pats::executor {

namespace {

constexpr double kGripperWeight = 1.0;  // s-equivalent of a hand motion in the progress bar
constexpr double kMinimumWeight = 0.1;

ExecutionStep motionStep(Phase phase, std::string what, const motion::Trajectory& t,
                         bool must_still_hold = false) {
  ExecutionStep step;
  step.kind = ExecutionStep::Kind::kTrajectory;
  step.phase = phase;
  step.what = std::move(what);
  step.trajectory = t;
  step.mustStillHold = must_still_hold;
  step.weight = std::max(t.duration(), kMinimumWeight);
  return step;
}

ExecutionStep handStep(Phase phase, std::string what, GripperMode mode, double width,
                       double speed, double force, bool must_grasp) {
  ExecutionStep step;
  step.kind = ExecutionStep::Kind::kGripper;
  step.phase = phase;
  step.what = std::move(what);
  step.gripperMode = mode;
  step.gripperWidth = width;
  step.gripperSpeed = speed;
  step.gripperForce = force;
  step.mustGrasp = must_grasp;
  step.weight = kGripperWeight;
  return step;
}

}  // namespace

std::vector<ExecutionStep> graspSteps(const PlannedGrasp& plan, const GripperSettings& gripper) {
  std::vector<ExecutionStep> steps;
  const double preshape = plan.preshape > 0.0 ? std::min(plan.preshape, gripper.aperture) : gripper.aperture;
  steps.push_back(handStep(Phase::kApproaching, "opening the hand",
                           GripperMode::kMove, preshape,
                           gripper.speed, 0.0, false));
  steps.push_back(motionStep(Phase::kApproaching, "the move to the pre-grasp pose",
                             plan.motion.transitTrajectory));
  steps.push_back(motionStep(Phase::kApproaching, "the straight approach",
                             plan.motion.approachTrajectory));
  steps.push_back(handStep(Phase::kGrasping, "closing the hand",
                           GripperMode::kGrasp, 0.0,
                           gripper.speed, gripper.graspForce, true));
  steps.push_back(motionStep(Phase::kLifting, "the lift", plan.motion.liftTrajectory, true));
  if (!plan.withdraw.positions.empty()) {
    steps.push_back(motionStep(Phase::kLifting, "the withdrawal", plan.withdraw, true));
  }
  if (!plan.carry.positions.empty()) {
    steps.push_back(motionStep(Phase::kLifting, "the carry to the home pose", plan.carry, true));
  }
  return steps;
}

std::vector<ExecutionStep> placeSteps(const PlannedPlace& plan, const GripperSettings& gripper) {
  std::vector<ExecutionStep> steps;
  // The hand carries the object until it opens: one that slipped out on the way is reported as
  // such, not as placed.
  steps.push_back(motionStep(Phase::kPlacing, "the move to the pre-place pose", plan.transit, true));
  steps.push_back(motionStep(Phase::kPlacing, "the lowering", plan.lower, true));
  const double release =
      plan.releaseOpening > 0.0 ? std::min(plan.releaseOpening, gripper.aperture) : gripper.aperture;
  steps.push_back(handStep(Phase::kReleasing, "opening the hand",
                           GripperMode::kMove, release,
                           gripper.speed, 0.0, false));
  steps.push_back(motionStep(Phase::kRetreating, "the retreat", plan.retreat));
  if (!plan.home.positions.empty()) {
    steps.push_back(motionStep(Phase::kRetreating, "the return to the home pose", plan.home));
  }
  return steps;
}

float progressAt(const std::vector<ExecutionStep>& steps, std::size_t index, double fraction) {
  double total = 0.0;
  double done = 0.0;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    total += steps[i].weight;
    if (i < index) done += steps[i].weight;
    if (i == index) done += steps[i].weight * std::clamp(fraction, 0.0, 1.0);
  }
  if (total <= 0.0) return 0.0F;
  return static_cast<float>(std::clamp(done / total, 0.0, 1.0));
}

}  // namespace pats::executor
