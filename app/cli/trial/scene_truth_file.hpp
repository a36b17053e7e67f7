#pragma once
/// \file
/// \brief pats-sim's `--truth-json` file as the trial harness uses it: the file is read by
/// pats::sim::parseSceneTruth (pats/sim/scene_truth_file.hpp, the one reader, schema in
/// core/sim/README.md "Scene truth"); this is that truth in OpenCV terms, the masks decoded.
/// Pixels u = column (cv::Point::x), v = row (y); metres in the robot's `base`.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace pats::cli::trial {

using Vec3 = std::array<double, 3>;

struct TruthObject {
  std::string name;
  int visible_pixels = 0;
  cv::Point interior;                   ///< visible pixel farthest from the mask's border
  std::optional<cv::Point> front_face;  ///< the same on the side facing the camera
  Vec3 position{};                      ///< body origin in base (m)
  Vec3 half_extents{};                  ///< of its box (m)
  bool upright = false;
  cv::Mat1b mask;  ///< visible pixels, 255 inside, the image's size
};

struct TruthSpot {
  cv::Point pixel;
  Vec3 point{};  ///< on the table top, base (m)
  double clearance_m = 0.0;
};

struct SceneTruthFile {
  std::string scene;
  std::uint64_t sequence = 0;
  double stamp_s = 0.0;  ///< simulation time
  int width = 0;
  int height = 0;
  double table_height = 0.0;
  std::optional<std::string> held_object;
  std::vector<TruthObject> objects;
  std::vector<TruthSpot> free_spots;  ///< best first

  /// The object called `name`, or nullptr.
  const TruthObject* find(const std::string& name) const;
};

/// \brief The truth in the text of a truth file (pats::sim::parseSceneTruth, then decoded).
/// \throws std::runtime_error (pats::sim::SimError) with one line naming the first problem (not
/// JSON, missing, mistyped or non-finite field, pixel or mask run outside the image).
SceneTruthFile parseSceneTruth(const std::string& text);

/// \brief The whole text of a truth file (kept as written, for the record).
/// \throws std::runtime_error naming the file when it cannot be read.
std::string readTruthText(const std::string& path);

}  // namespace pats::cli::trial
