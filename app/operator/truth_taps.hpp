#pragma once
/// \file
/// \brief The scripted demo's and the end-to-end test's view of pats-sim's --truth-json file:
/// read with pats::sim::readSceneTruthFile (the one reader, pats/sim/scene_truth_file.hpp), and
/// the pixels an operator who sees the scene would tap. Ground truth of the simulator only;
/// nothing in the operator's workflow uses it. GUI thread (no state).

#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "pats/sim/scene_truth_file.hpp"

namespace pats::operator_app {

/// \brief The truth in the file at `path`; nullopt while pats-sim has not written it yet (it
/// writes atomically, so a file that is there is complete).
/// \throws sim::SimError when the file is there but unreadable or malformed (one line).
std::optional<sim::SceneTruth> readTruthIfWritten(const std::string& path);

/// \brief A truth pixel as an image point (u → x, v → y).
inline cv::Point imagePoint(const sim::InteriorPixel& p) { return {p.u, p.v}; }

/// \brief Where an operator taps the grasp point: the front face (the side facing the camera,
/// where a side grasp closes) when the camera sees one, else the interior pixel.
inline cv::Point graspPixel(const sim::VisibleObject& object) {
  return imagePoint(object.front_face.value_or(object.interior));
}

}  // namespace pats::operator_app
