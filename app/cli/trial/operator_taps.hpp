#pragma once
/// \file
/// \brief Where the simulated operator taps: the grasp points on an object's face towards the
/// camera, and the order in which free table spots are tried for a place. Pixels u = column,
/// v = row; metres in the robot's `base` frame (z up, the arm's base at the origin).

#include <vector>

#include <opencv2/core.hpp>

#include "scene_truth_file.hpp"

namespace pats::cli::trial {

/// \brief The grasp points an operator taps on the side of `object` facing the camera: its
/// front-face pixel, then the same mask column half-way down and half-way up to the mask's edge;
/// empty when the truth has no front face.
std::vector<cv::Point> frontFacePoints(const TruthObject& object);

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
