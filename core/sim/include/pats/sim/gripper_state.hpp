#pragma once

namespace pats::sim {

/// \brief State of the parallel hand, as a real Franka hand reports it.
struct GripperState {
  double width_m = 0.0;            ///< opening between the finger pads (m), 0 … 0.08
  double commanded_width_m = 0.0;  ///< target opening of the last command (m)
  double force_limit_n = 0.0;      ///< squeezing force limit of the last command (N)
  bool moving = false;             ///< fingers still moving or the command still ramping
  bool grasping = false;           ///< after a grasp command: stopped by something between the
                                   ///< pads (width above the empty-close width), not at target
  /// Measured grip force (N): the contact normal forces of the fingers on the object between
  /// them (the smaller finger's sum); 0 when open, closed on nothing or moving freely.
  double force_n = 0.0;
};

}  // namespace pats::sim
