#pragma once
/// \file
/// \brief Where the simulated operator taps to place: the order in which free table spots are
/// tried. Metres in the robot's `base` frame (z up, the arm's base at the origin).

#include <vector>

#include "scene_truth_file.hpp"

namespace pats::cli::trial {

/// m, horizontal distance from the base within which an operator expects the arm to set an
/// object down comfortably (the Panda reaches 0.855 m from its shoulder; a held object's wrist
/// sits 0.2 m behind it).
inline constexpr double kComfortablePlaceReach = 0.70;

/// \brief `spots` in the order an operator fills a table: the farthest spots within
/// kComfortablePlaceReach first, so an object already set down never stands between the base
/// and a later target (the arm reaches over the near ones otherwise), then the rest nearest
/// first. Stable for equal distances.
std::vector<TruthSpot> placeOrder(std::vector<TruthSpot> spots);

}  // namespace pats::cli::trial
