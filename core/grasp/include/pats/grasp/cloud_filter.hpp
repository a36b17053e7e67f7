#pragma once
// The object's points from a mask: NaNs dropped, outliers and calibration residue removed.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "pats/grasp/organized_cloud.hpp"
#include "pats/grasp/outcome.hpp"

namespace pats::grasp {

/// \brief Filtering settings. Both steps use the cloud's image grid as the neighbourhood
/// (organized clouds need no k-d tree): a radius outlier test, then connected components.
struct CloudFilterParams {
  int outlierWindow = 2;               ///< px, neighbours within ± this many pixels are counted
  double outlierRadius = 0.01;         ///< m, a neighbour counts when this close in 3-D
  int outlierMinNeighbours = 4;        ///< fewer → isolated point (speckle, calibration residue)
  double clusterTolerance = 0.015;     ///< m, 8-connected pixels closer than this are one cluster
  std::size_t minClusterPoints = 20;   ///< smaller clusters are residue
  double maxDepth = 4.0;               ///< m, farther points are sensor garbage
};

/// \brief The object points kept after filtering.
struct ObjectPoints {
  std::vector<Eigen::Vector3d> points;   ///< camera_optical, metres
  std::vector<std::size_t> cloudIndices; ///< index into OrganizedCloud::points for each point
  std::size_t maskPixels = 0;            ///< nonzero mask pixels
  std::size_t validPixels = 0;           ///< of those, with finite depth
};

/// \brief Collects the mask's valid points, removes isolated outliers, and keeps the connected
/// cluster that contains (or is nearest to) the anchor pixel (mask bleeding onto the background
/// forms separate clusters; the largest cluster when the anchor's is residue). Rejects EmptyMask / NoDepth / InvalidInput with a reason.
/// Thread-safe.
[[nodiscard]] Outcome<ObjectPoints> extractObjectPoints(const OrganizedCloud& cloud,
                                                        const MaskView& mask, Pixel anchor,
                                                        const CloudFilterParams& params = {});

}  // namespace pats::grasp
