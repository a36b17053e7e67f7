#pragma once
/// \file
/// \brief What a trial harness (or a scripted demo) needs to tap like an operator who sees the
/// scene: per object its visible pixels, bounding box and an interior pixel, and free spots on
/// the place table that the camera sees. Ground truth: a real robot would not know it.
///
/// Pixels: u = column, v = row of the 640×480 camera image, (0, 0) top left. Points in `base`
/// (metres). Computed from one colour+depth render and one segmentation render of the same
/// state (captureSceneTruth, scene_truth.hpp, in pats::sim).
///
/// This header, the file's JSON writer (toJson) and its one reader (parseSceneTruth) are the
/// target pats::sim_truth, which needs no MuJoCo: the operator station (which links no MuJoCo)
/// and the trial harness read pats-sim's --truth-json file with it.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

namespace pats::sim {

/// \brief Inclusive pixel rectangle.
struct PixelBox {
  int u_min = 0;
  int v_min = 0;
  int u_max = -1;
  int v_max = -1;
};

/// \brief The pixel of a region farthest from its border and its distance (px) to the nearest
/// pixel outside the region (the image border counts as outside).
struct InteriorPixel {
  int u = 0;
  int v = 0;
  double distance_px = 0.0;
};

/// \brief Half height (m) of the band around an object's centre height that front_face uses.
inline constexpr double kFrontBandM = 0.012;

/// \brief One movable object as the camera sees it.
struct VisibleObject {
  std::string name;
  std::size_t visible_pixels = 0;  ///< 0: hidden (then box and interior are meaningless)
  PixelBox box;                    ///< bounding box of the visible pixels
  InteriorPixel interior;          ///< farthest-from-border pixel of the visible mask
  /// Where an operator taps for a side grasp: the farthest-from-border pixel of the visible
  /// mask's part whose surface lies within kFrontBandM of the object's centre height and nearer
  /// the camera than its centre (the side facing the camera, not a hollow object's inner back
  /// wall); nullopt when the camera sees no such part (e.g. only the top).
  std::optional<InteriorPixel> front_face;
  Eigen::Vector3d position_base = Eigen::Vector3d::Zero();  ///< body origin in base (m)
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();   ///< of its box, own frame (m)
  bool upright = false;
  /// The visible mask run-length coded over the row-major pixel index (index = v · width + u):
  /// pairs (first index, run length), ascending, non-overlapping, non-adjacent.
  std::vector<std::pair<std::size_t, std::size_t>> mask_runs;
};

/// \brief A spot on the place table the hand can put an object on.
struct FreeSpot {
  int u = 0;  ///< pixel of the spot in the camera image
  int v = 0;
  Eigen::Vector3d point_base = Eigen::Vector3d::Zero();  ///< on the table top (m)
  double clearance_m = 0.0;  ///< horizontal distance to the nearest object's bounding circle
};

/// \brief The arm at the instant of the truth: what a fault test reads to see where it stopped.
struct ArmTruth {
  /// Measured arm joint positions (rad), panda_joint1..7 in model order.
  std::vector<std::pair<std::string, double>> joints;
  Eigen::Vector3d tcp_base = Eigen::Vector3d::Zero();  ///< tool-centre point in base (m)
  double gripper_opening_m = 0.0;                      ///< between the finger pads (m)
};

/// \brief Truth of one instant.
struct SceneTruth {
  std::string scene;
  double stamp = 0.0;  ///< simulation time (s) of the renders
  int width = 0;
  int height = 0;
  std::vector<VisibleObject> objects;      ///< every movable object, model order
  std::vector<FreeSpot> free_spots;        ///< best first; may be empty when the table is full
  double table_height = 0.0;               ///< top of the place table, base z (m)
  std::optional<std::string> held_object;  ///< touched by both finger pads (Simulator::heldObject)
  /// The arm's state; always written by pats-sim, optional for a reader (hand-written files).
  std::optional<ArmTruth> arm;
  std::uint64_t sequence = 0;  ///< set by the caller: which capture this is (0 = the first)

  /// \brief The object called `name`, or nullptr. The pointer lives as long as `objects`.
  const VisibleObject* find(const std::string& name) const;
};

/// \brief The mask (width · height bytes, non-zero = inside) of `runs` (VisibleObject::mask_runs).
/// \throws SimError when a run leaves the image.
std::vector<std::uint8_t> maskFromRuns(const std::vector<std::pair<std::size_t, std::size_t>>& runs,
                                       int width, int height);

/// \brief The truth as JSON (schema in core/sim/README.md, "Scene truth").
std::string toJson(const SceneTruth& truth);

/// \brief The truth that toJson wrote: every field back, doubles exactly
/// (parseSceneTruth(toJson(t)) equals t).
/// \throws SimError with one line "scene truth: <where> <what is wrong>" for text that is not
/// JSON, a missing field, a field of the wrong type, a non-finite number, an image size that is
/// not positive (or over 32768), a pixel outside the image, an odd-length or unordered mask_rle,
/// a run leaving the image, visible_pixels that disagree with the mask, or a frame other than
/// `base`.
SceneTruth parseSceneTruth(const std::string& json);

/// \brief parseSceneTruth of the file at `path` (pats-sim writes it atomically).
/// \throws SimError when it cannot be read or is malformed (the message names the file).
SceneTruth readSceneTruthFile(const std::filesystem::path& path);

}  // namespace pats::sim
