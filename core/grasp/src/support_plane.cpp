#include "pats/grasp/support_plane.hpp"

#include <algorithm>

namespace pats::grasp {

Outcome<SupportPlane> findSupportPlane(const OrganizedCloud& cloud,
                                       const SupportPlaneParams& params) {
  if (!cloud.isConsistent())
    return reject(RejectionCode::InvalidInput, "the cloud's size does not match width × height");
  const int stride = std::max(1, params.pixelStride);
  std::vector<Eigen::Vector3d> samples;
  for (int v = 0; v < cloud.height; v += stride) {
    for (int u = 0; u < cloud.width; u += stride) {
      if (cloud.isValid(u, v)) samples.push_back(cloud.points[cloud.index(u, v)].cast<double>());
    }
  }
  if (samples.empty())
    return reject(RejectionCode::EmptyCloud, "the cloud has no valid depth (every point is NaN)");
  auto fit = fitPlane(samples, params.fit);
  if (!fit) {
    return reject(fit.rejection().code,
                  "no dominant support plane in the cloud: " + fit.rejection().reason);
  }
  SupportPlane support;
  support.plane = fit->plane;
  support.plane.orientTowards(Eigen::Vector3d::Zero());
  support.gravity = -support.plane.normal;
  support.inlierCount = fit->inliers.size();
  return support;
}

}  // namespace pats::grasp
