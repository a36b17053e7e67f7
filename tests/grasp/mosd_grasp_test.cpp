// Grasp geometry on the real mOSD Kinect clouds (../shared/data/rgbd/pcl_mosd): every labelled
// object gets a proposal or a reasoned rejection, and every proposal is consistent with the data.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "pats/grasp/cloud_io.hpp"
#include "pats/grasp/grasp_planner.hpp"
#include "pats/grasp/support_plane.hpp"

namespace pats::grasp {
namespace {

namespace fs = std::filesystem;

const fs::path kMosdDir = fs::path(PATS_SHARED_DATA_DIR) / "rgbd" / "pcl_mosd";
const fs::path kScenesDir = fs::path(PATS_SHARED_DATA_DIR) / "rgbd" / "pcl_test_scenes";
constexpr double kOnObjectTolerance = 0.01;       // m: grasp point within 1 cm of the object
constexpr double kNormalTolerance = 20.0 * M_PI / 180.0;  // normal within 20° of the surface
constexpr double kLocalNormalRadius = 0.02;       // m, neighbourhood for the reference normal

// Surface variation λ0 / (λ0 + λ1 + λ2) above which the neighbourhood is an edge or a rim, where
// "the local surface normal" is not defined.
constexpr double kEdgeVariation = 0.01;

// PCA normal of the object's points around p (unoriented) and the surface variation there.
Eigen::Vector3d localNormal(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& p,
                            double& variation) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int n = 0;
  for (const auto& q : pts) {
    if ((q - p).norm() <= kLocalNormalRadius) {
      mean += q;
      ++n;
    }
  }
  mean /= n;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& q : pts)
    if ((q - p).norm() <= kLocalNormalRadius) cov += (q - mean) * (q - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  variation = solver.eigenvalues()[0] / solver.eigenvalues().sum();
  return solver.eigenvectors().col(0);
}

TEST(MosdGrasp, EveryLabelledObjectGetsAProposalOrAReason) {
  if (!fs::exists(kMosdDir)) GTEST_SKIP() << "shared data not found: " << kMosdDir;
  const GraspPlanner planner;
  int objects = 0, proposals = 0, onEdges = 0;
  double totalMs = 0.0;
  for (const char* name : {"test0.pcd", "test16.pcd", "test24.pcd", "test31.pcd", "test35.pcd"}) {
    const OrganizedCloud cloud = loadOrganizedPcd((kMosdDir / name).string());
    ASSERT_EQ(cloud.width, 640);
    ASSERT_EQ(cloud.height, 480);
    ASSERT_FALSE(cloud.labels.empty()) << name;
    const auto support = findSupportPlane(cloud);
    ASSERT_TRUE(support.ok()) << name << ": " << support.rejection().reason;
    // The table is below the camera: gravity has a positive y (down in the image) component.
    EXPECT_GT(support->gravity.y(), 0.3) << name;
    for (std::uint32_t id : objectIdsFromLabels(cloud)) {
      ++objects;
      const Mask mask = maskFromLabel(cloud, id);
      const Pixel tap = maskInteriorPixel(mask);
      const auto t0 = std::chrono::steady_clock::now();
      const auto result = planner.planGrasp(cloud, mask.view(), tap, support->gravity);
      totalMs += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (!result.ok()) {
        std::printf("%s object %u at (%d,%d): rejected: %s\n", name, id, tap.u, tap.v,
                    result.rejection().reason.c_str());
        EXPECT_FALSE(result.rejection().reason.empty());
        // Real objects on a table: rejections are about size here, never about missing data.
        EXPECT_EQ(result.rejection().code, RejectionCode::TooWide) << result.rejection().reason;
        continue;
      }
      ++proposals;
      const GraspProposal& g = result.value();
      std::printf("%s object %u at (%d,%d): %s grasp, width %.1f cm, height %.1f cm, normal %.0f° from up\n",
                  name, id, tap.u, tap.v, toString(g.type), g.width * 100, g.heightAboveBottom * 100,
                  g.normalToUpAngle * 180 / M_PI);
      std::vector<Eigen::Vector3d> pts;
      for (std::size_t i = 0; i < mask.data.size(); ++i)
        if (mask.data[i] && cloud.points[i].allFinite()) pts.push_back(cloud.points[i].cast<double>());
      double nearest = 1e9;  // m
      for (const auto& q : pts) nearest = std::min(nearest, (q - g.graspPoint).norm());
      EXPECT_LT(nearest, kOnObjectTolerance) << name << " object " << id;
      double variation = 0.0;
      const Eigen::Vector3d ref = localNormal(pts, g.graspPoint, variation);
      const double deviation = std::acos(std::min(1.0, std::abs(ref.dot(g.normal))));
      std::printf("  normal %.1f° from the local surface normal (surface variation %.4f)\n",
                  deviation * 180 / M_PI, variation);
      if (variation > kEdgeVariation) {
        ++onEdges;  // a rim or an edge: no single surface normal to compare with
      } else {
        EXPECT_LT(deviation, kNormalTolerance)
            << name << " object " << id << ": normal " << g.normal.transpose() << ", surface normal "
            << ref.transpose() << ", grasp point " << g.graspPoint.transpose();
      }
      EXPECT_GT(g.normal.dot(-g.graspPoint), 0.0) << "normal must face the camera";
      EXPECT_EQ(g.type == GraspType::Top, g.normalToUpAngle <= planner.params().topGraspTolerance);
      EXPECT_LE(g.width + planner.params().jawClearance, planner.params().handAperture);
      EXPECT_GE(g.width, planner.params().minGraspWidth);
      EXPECT_GE(g.heightAboveBottom, 0.0);
      EXPECT_LT(g.heightAboveBottom, 0.4) << "tabletop objects are smaller than 40 cm";
    }
  }
  std::printf("mOSD: %d objects, %d proposals (%d on an edge), %.1f ms per request on average\n", objects,
              proposals, onEdges, totalMs / std::max(1, objects));
  EXPECT_LE(onEdges * 2, proposals) << "most grasp points should lie on smooth surface";
  EXPECT_GE(objects, 14);  // 2 + 3 + 2 + 3 + 4 labelled objects
  // Most mOSD objects are boxes wider than the Panda's 8 cm hand; the narrow ones must be taken.
  EXPECT_GE(proposals, 3);
}

TEST(MosdGrasp, SupportPlaneOfThePclTestScenes) {
  if (!fs::exists(kScenesDir)) GTEST_SKIP() << "shared data not found: " << kScenesDir;
  for (const char* name : {"milk_cartoon_all_small_clorox.pcd", "table_scene_mug_stereo_textured.pcd"}) {
    const OrganizedCloud cloud = loadOrganizedPcd((kScenesDir / name).string());
    const auto support = findSupportPlane(cloud);
    ASSERT_TRUE(support.ok()) << name << ": " << support.rejection().reason;
    EXPECT_NEAR(support->gravity.norm(), 1.0, 1e-9);
    EXPECT_GT(support->inlierCount, 1000u) << name;
  }
}

TEST(CloudIo, MissingOrForeignFilesAreTypedErrors) {
  EXPECT_THROW((void)loadOrganizedPcd("/nonexistent/cloud.pcd"), CloudIoError);
  const auto text = std::filesystem::temp_directory_path() / "pats_grasp_not_a_cloud.pcd";
  { std::ofstream(text) << "hello\n"; }
  EXPECT_THROW((void)loadOrganizedPcd(text.string()), CloudIoError);
}

// A real header over a zero-filled body (an interrupted copy) and an absurd COUNT: typed errors
// naming the file, not a crash in the reader.
TEST(CloudIo, ZeroFilledBodyAndAbsurdCountAreTypedErrors) {
  const std::string head =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 64\nHEIGHT 48\n";
  const auto zero = fs::temp_directory_path() / "pats_grasp_zero_body.pcd";
  { std::ofstream(zero, std::ios::binary) << head << "DATA binary_compressed\n" << std::string(64 * 48 * 12, '\0'); }
  const auto count = fs::temp_directory_path() / "pats_grasp_absurd_count.pcd";
  {
    std::string h = head;
    h.insert(h.find("WIDTH"), "COUNT 1 1 1073741824\n");
    std::ofstream(count, std::ios::binary) << h << "DATA binary\n" << std::string(4096, '\x01');
  }
  for (const fs::path& p : {zero, count}) {
    try {
      (void)loadOrganizedPcd(p.string());
      ADD_FAILURE() << p << " was read";
    } catch (const CloudIoError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(p.string() + ": ", 0), 0u) << e.what();
    }
    fs::remove(p);
  }
}

TEST(CloudIo, AnUnorganizedCloudIsRefused) {
  common::OrganizedCloud row;
  row.width = 3;
  row.height = 1;
  row.points.assign(3, common::CloudPoint{0.1f, 0.2f, 0.9f});
  const auto path = fs::temp_directory_path() / "pats_grasp_row.pcd";
  {
    const auto bytes = common::writePcd(row, common::PcdEncoding::kBinary);
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  EXPECT_THROW((void)loadOrganizedPcd(path.string()), CloudIoError);
  fs::remove(path);
  row.height = 3;
  row.width = 1;
  const OrganizedCloud column = fromCommonCloud(row, "column");
  ASSERT_EQ(column.points.size(), 3u);
  EXPECT_FLOAT_EQ(column.points[2].z(), 0.9f);
}

}  // namespace
}  // namespace pats::grasp
