#pragma once
/// \file
/// \brief Reading pats-sim's --truth-json file (core/sim/README.md): the scripted demo and the
/// end-to-end test tap where an operator who sees the scene would. Ground truth of the
/// simulator only; nothing in the operator's workflow uses it.

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace pats::operator_app {

struct TruthObject {
  std::string name;
  long visiblePixels = 0;
  cv::Point interior;          ///< pixel farthest from the visible mask's border
  double interiorDistancePx = 0;
  /// the same on its side facing the camera (where a side grasp closes; none when hidden)
  std::optional<cv::Point> frontFace;
  /// Where an operator taps the grasp point: the front face when there is one, else the interior.
  [[nodiscard]] cv::Point graspPixel() const { return frontFace.value_or(interior); }
  cv::Rect box;                ///< visible bounding box
  cv::Vec3d positionBase;      ///< m, frame base
  bool upright = false;
};

struct TruthSpot {
  cv::Point pixel;
  cv::Vec3d pointBase;
  double clearance = 0;
};

struct SceneTruthFile {
  long sequence = -1;
  std::string scene;
  std::vector<TruthObject> objects;
  std::optional<std::string> heldObject;
  std::vector<TruthSpot> freeSpots;
  const TruthObject* object(const std::string& name) const;
};

/// Parses the file; nullopt when it is missing or not (yet) complete JSON.
std::optional<SceneTruthFile> readTruthFile(const std::string& path);

}  // namespace pats::operator_app
