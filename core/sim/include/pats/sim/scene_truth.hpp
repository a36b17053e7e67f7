#pragma once
/// \file
/// \brief What a trial harness (or a scripted demo) needs to tap like an operator who sees the
/// scene: per object its visible pixels, bounding box and an interior pixel, and free spots on
/// the place table that the camera sees. Ground truth: a real robot would not know it.
///
/// Pixels: u = column, v = row of the 640×480 camera image, (0, 0) top left. Points in `base`
/// (metres). Computed from one colour+depth render and one segmentation render of the same
/// state (Simulator::renderRgbd, renderSegmentation).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

namespace pats::sim {

class Simulator;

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

/// \brief The interior pixel of `mask` (width × height, row-major, non-zero = inside): the
/// inside pixel with the largest Euclidean distance to every outside pixel and to the image
/// border, the first in raster order among ties; nullopt for an empty region.
/// \throws SimError if mask.size() != width × height or a size is not positive.
std::optional<InteriorPixel> farthestInteriorPixel(const std::vector<std::uint8_t>& mask, int width,
                                                   int height);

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

/// \brief How free spots are searched: a grid over the table top, every `grid_step_m`, at least
/// `edge_margin_m` inside its edges and `min_clearance_m` from every object's bounding circle,
/// visible (the rendered depth at its pixel agrees within `visibility_tolerance_m`, and the pixel
/// shows no object). The `max_spots` best (largest clearance, ties: nearest the table centre)
/// that are at least `min_separation_m` apart are kept.
struct FreeSpotOptions {
  double grid_step_m = 0.02;
  double edge_margin_m = 0.06;
  double min_clearance_m = 0.06;
  double visibility_tolerance_m = 0.01;
  double min_separation_m = 0.08;
  int max_spots = 12;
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
  std::uint64_t sequence = 0;  ///< set by the caller: which capture this is (0 = the first)
};

/// \brief The mask (width · height bytes, non-zero = inside) of `runs` (VisibleObject::mask_runs).
/// \throws SimError when a run leaves the image.
std::vector<std::uint8_t> maskFromRuns(const std::vector<std::pair<std::size_t, std::size_t>>& runs,
                                       int width, int height);

/// \brief Renders the current state and computes its truth. Thread-safe like the Simulator's
/// render calls. \throws SimError for invalid options (non-positive step, negative margins).
SceneTruth captureSceneTruth(Simulator& simulator, const FreeSpotOptions& options = {});

/// \brief The truth as JSON (schema in core/sim/README.md, "Scene truth").
std::string toJson(const SceneTruth& truth);

}  // namespace pats::sim
