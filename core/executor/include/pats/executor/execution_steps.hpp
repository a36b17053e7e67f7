#pragma once
/// \file
/// \brief A confirmed plan as the list of steps the execution thread performs, each with its
/// phase and a share of the progress bar.
///
/// Grasp: open the hand, transit, approach ("approaching") → close with a force limit
/// ("grasping"; an empty close fails: "nothing between the fingers") → lift, withdraw (side
/// grasps) and carry home
/// ("lifting"; the hand must still hold afterwards). Place: transit, lower ("placing"; the hand
/// must still hold afterwards) → open to the aperture ("releasing") → retreat along the gripper
/// axis and go home ("retreating").

#include <cstddef>
#include <string>
#include <vector>

#include "pats/executor/vocabulary.hpp"
#include "pats/motion/time_parameterization.hpp"
#include "pats/executor/task_planner.hpp"

namespace pats::executor {

/// \brief How the hand is driven (metres, m/s, newtons).
struct GripperSettings {
  double aperture = 0.08;   ///< fully open
  double speed = 0.1;
  double graspForce = 40.0;
};

/// \brief One thing the execution does.
struct ExecutionStep {
  enum class Kind { kTrajectory, kGripper };
  Kind kind = Kind::kTrajectory;
  Phase phase = Phase::kNone;
  std::string what;        ///< for messages: "the approach", "closing the hand", ...
  motion::Trajectory trajectory;  ///< kTrajectory
  GripperMode gripperMode = GripperMode::kMove;  ///< kGripper
  double gripperWidth = 0.0;
  double gripperSpeed = 0.0;
  double gripperForce = 0.0;
  bool mustGrasp = false;      ///< kGripper: failing to hold something fails the request
  bool mustStillHold = false;  ///< after the step the hand must still hold the object
  double weight = 1.0;         ///< share of the progress (seconds of motion, roughly)
};

std::vector<ExecutionStep> graspSteps(const PlannedGrasp& plan, const GripperSettings& gripper);
std::vector<ExecutionStep> placeSteps(const PlannedPlace& plan, const GripperSettings& gripper);

/// \brief Progress (0..1) when step `index` is `fraction` (0..1) done.
float progressAt(const std::vector<ExecutionStep>& steps, std::size_t index, double fraction);

}  // namespace pats::executor
