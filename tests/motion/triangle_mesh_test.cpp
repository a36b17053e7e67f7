#include "pats/motion/triangle_mesh.hpp"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "pats/motion/outcome.hpp"

namespace pats::motion {
namespace {

std::string tempPath(const char* name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

TEST(TriangleMesh, BinaryStlRoundTrip) {
  const std::string path = tempPath("pats_motion_test_tri.stl");
  {
    std::ofstream out(path, std::ios::binary);
    char header[80] = {};
    out.write(header, sizeof header);
    const std::uint32_t count = 1;
    out.write(reinterpret_cast<const char*>(&count), sizeof count);
    const float data[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 2, 0};
    out.write(reinterpret_cast<const char*>(data), sizeof data);
    const std::uint16_t attribute = 0;
    out.write(reinterpret_cast<const char*>(&attribute), sizeof attribute);
  }
  const TriangleMesh mesh = loadStl(path, Eigen::Vector3d(2.0, 1.0, 1.0));
  ASSERT_EQ(mesh.triangles.size(), 1u);
  ASSERT_EQ(mesh.vertices.size(), 3u);
  EXPECT_EQ(mesh.vertices[1], Eigen::Vector3d(2.0, 0.0, 0.0));  // scaled in x
  EXPECT_EQ(mesh.vertices[2], Eigen::Vector3d(0.0, 2.0, 0.0));
}

TEST(TriangleMesh, AsciiStl) {
  const std::string path = tempPath("pats_motion_test_ascii.stl");
  {
    std::ofstream out(path);
    out << "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
           "endloop\nendfacet\nendsolid t\n";
  }
  const TriangleMesh mesh = loadStl(path);
  EXPECT_EQ(mesh.triangles.size(), 1u);
  EXPECT_EQ(mesh.vertices[1], Eigen::Vector3d(1.0, 0.0, 0.0));
}

TEST(TriangleMesh, BadFilesAreTypedErrors) {
  EXPECT_THROW(loadStl("/nonexistent/mesh.stl"), MotionError);
  const std::string path = tempPath("pats_motion_test_bad.stl");
  { std::ofstream(path) << "not a mesh"; }
  EXPECT_THROW(loadStl(path), MotionError);
}

}  // namespace
}  // namespace pats::motion
