#include "pats/motion/triangle_mesh.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "pats/motion/outcome.hpp"

namespace pats::motion {

namespace {
constexpr std::size_t kBinaryHeaderBytes = 80;
constexpr std::size_t kBinaryTriangleBytes = 50;  // normal + 3 vertices (12 floats) + attribute
constexpr std::size_t kFloatsPerTriangle = 12;

TriangleMesh parseAscii(const std::string& text, const Eigen::Vector3d& scale) {
  TriangleMesh mesh;
  std::istringstream in(text);
  std::string word;
  while (in >> word) {
    if (word != "vertex") continue;
    Eigen::Vector3d v;
    in >> v.x() >> v.y() >> v.z();
    mesh.vertices.push_back(v.cwiseProduct(scale));
  }
  const int n = static_cast<int>(mesh.vertices.size()) / 3;
  for (int t = 0; t < n; ++t) mesh.triangles.emplace_back(3 * t, 3 * t + 1, 3 * t + 2);
  mesh.vertices.resize(static_cast<std::size_t>(3 * n));
  return mesh;
}
}  // namespace

TriangleMesh loadStl(const std::string& path, const Eigen::Vector3d& scale) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw MotionError("cannot open mesh '" + path + "'");
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  TriangleMesh mesh;
  bool binary = bytes.size() >= kBinaryHeaderBytes + sizeof(std::uint32_t);
  std::uint32_t count = 0;
  if (binary) {
    std::memcpy(&count, bytes.data() + kBinaryHeaderBytes, sizeof count);
    binary = bytes.size() == kBinaryHeaderBytes + sizeof count + count * kBinaryTriangleBytes;
  }
  if (!binary) {
    if (bytes.rfind("solid", 0) != 0) throw MotionError("mesh '" + path + "' is not an STL file");
    mesh = parseAscii(bytes, scale);
  } else {
    mesh.vertices.reserve(3 * count);
    mesh.triangles.reserve(count);
    const char* p = bytes.data() + kBinaryHeaderBytes + sizeof count;
    for (std::uint32_t t = 0; t < count; ++t, p += kBinaryTriangleBytes) {
      float f[kFloatsPerTriangle];
      std::memcpy(f, p, sizeof f);
      const int base = static_cast<int>(mesh.vertices.size());
      for (int k = 1; k <= 3; ++k) {
        mesh.vertices.push_back(
            Eigen::Vector3d(f[3 * k], f[3 * k + 1], f[3 * k + 2]).cwiseProduct(scale));
      }
      mesh.triangles.emplace_back(base, base + 1, base + 2);
    }
  }
  if (mesh.triangles.empty()) throw MotionError("mesh '" + path + "' has no triangles");
  return mesh;
}

}  // namespace pats::motion
