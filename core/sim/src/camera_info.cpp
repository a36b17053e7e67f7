#include "pats/sim/camera_info.hpp"

namespace pats::sim {

double linearizeDepth(double buffer_value, double near_m, double far_m) {
  // Inverse of the perspective depth mapping d = (1/near − 1/z) / (1/near − 1/far).
  return near_m / (1.0 - buffer_value * (1.0 - near_m / far_m));
}

Eigen::Vector3d backProject(const CameraIntrinsics& intrinsics, double u, double v, double depth_m) {
  return {(u - intrinsics.cx) * depth_m / intrinsics.fx, (v - intrinsics.cy) * depth_m / intrinsics.fy,
          depth_m};
}

Eigen::Vector2d project(const CameraIntrinsics& intrinsics, const Eigen::Vector3d& point) {
  return {intrinsics.fx * point.x() / point.z() + intrinsics.cx,
          intrinsics.fy * point.y() / point.z() + intrinsics.cy};
}

}  // namespace pats::sim
