#pragma once
/// \file
/// \brief Computing the scene truth (scene_truth_file.hpp) from the simulator: renders of the
/// current state, the interior and front-face pixels of each object's visible mask, the free
/// table spots. Part of pats::sim (needs the Simulator, so MuJoCo); the truth's data types and
/// its JSON writer and reader are pats::sim_truth (no MuJoCo).

#include <cstdint>
#include <optional>
#include <vector>

#include "pats/sim/scene_truth_file.hpp"

namespace pats::sim {

class Simulator;

/// \brief The interior pixel of `mask` (width × height, row-major, non-zero = inside): the
/// inside pixel with the largest Euclidean distance to every outside pixel and to the image
/// border, the first in raster order among ties; nullopt for an empty region.
/// \throws SimError if mask.size() != width × height or a size is not positive.
std::optional<InteriorPixel> farthestInteriorPixel(const std::vector<std::uint8_t>& mask, int width,
                                                   int height);

/// \brief How free spots are searched: a grid over the table top, every `grid_step_m`, at least
/// `edge_margin_m` inside its edges and `min_clearance_m` from every object's bounding circle,
/// visible (the rendered depth at its pixel agrees within `visibility_tolerance_m`, and the pixel
/// shows no object). The `max_spots` best (largest clearance, ties: nearest the table centre)
/// that are at least `min_separation_m` apart are kept: enough to cover the whole table, so the
/// spots within the arm's reach are there too when the far ones have more clearance (with 12,
/// the far half of the table took them all once a few objects stood on it).
struct FreeSpotOptions {
  double grid_step_m = 0.02;
  double edge_margin_m = 0.06;
  double min_clearance_m = 0.06;
  double visibility_tolerance_m = 0.01;
  double min_separation_m = 0.08;
  int max_spots = 48;
};

/// \brief Renders the current state and computes its truth. Thread-safe like the Simulator's
/// render calls. \throws SimError for invalid options (non-positive step, negative margins).
SceneTruth captureSceneTruth(Simulator& simulator, const FreeSpotOptions& options = {});

}  // namespace pats::sim
