#pragma once
/// \file
/// \brief Success of one pick-and-place attempt, judged from the simulator's physics (its
/// truth before the grasp, after the grasp and after the place), not from what the robot
/// reported: the object was lifted in the hand, carried to the table and released there
/// upright within a tolerance of the tapped target. "Held" is the simulator's own test: both
/// finger pads touch the object.

#include <optional>
#include <string>
#include <vector>

#include "scene_truth_file.hpp"

namespace pats::cli::trial {

struct JudgeTolerances {
  double lift_m = 0.02;            ///< the held object's centre moved at least this far
  double target_radius_m = 0.05;   ///< horizontal distance from the place target
  double table_contact_m = 0.015;  ///< bottom of the object within this of the table top
  double disturbed_m = 0.03;       ///< another object moved this far: reported, not failed
};

/// What the harness saw of one attempt. `workflow_error` is set when the operator workflow did
/// not reach the end (rejection, execution failure, timeout): its text.
struct AttemptObservation {
  std::string object;
  SceneTruthFile before;
  std::optional<SceneTruthFile> after_grasp;  ///< once the robot reported holding it
  std::optional<SceneTruthFile> after_place;  ///< after the place ended and the scene settled
  std::optional<Vec3> target;                 ///< the 3D point of the place tap (base)
  std::string workflow_error;
};

struct Verdict {
  bool success = false;
  std::string reason;  ///< why not (empty on success)
  bool lifted = false;
  bool released = false;
  bool on_table = false;
  bool upright = false;
  bool at_target = false;
  std::optional<double> target_error_m;  ///< horizontal distance to the target after the place
  std::vector<std::string> disturbed;    ///< other objects moved or knocked over (notes)
};

/// Judges in order lifted → released → on the table → upright → at the target; the first
/// failed step gives the reason, preceded by the workflow's error when there is one.
Verdict judgeAttempt(const AttemptObservation& observation, const JudgeTolerances& tolerances = {});

}  // namespace pats::cli::trial
