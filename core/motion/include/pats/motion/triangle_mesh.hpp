#pragma once
// Triangle meshes for collision geometry, and a reader for STL files (binary and ASCII).

#include <string>
#include <vector>

#include <Eigen/Core>

namespace pats::motion {

/// \brief An indexed triangle mesh in its link's frame, metres.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< indices into vertices
};

/// \brief Reads an STL file (binary, or ASCII starting with "solid"), scaling every vertex by
/// `scale`. Throws MotionError naming the file when it is missing, truncated or empty.
[[nodiscard]] TriangleMesh loadStl(const std::string& path,
                                   const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

}  // namespace pats::motion
