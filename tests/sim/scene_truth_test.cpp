#include "pats/sim/scene_truth.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

#include "pats/sim/sim_error.hpp"
#include "pats/sim/simulator.hpp"

namespace pats::sim {
namespace {

constexpr double kPointSlack = 0.01;     // m around an object's box
constexpr double kSpotTolerance = 0.01;  // m, cloud point under a spot's pixel vs the spot

class SceneTruthOf : public ::testing::TestWithParam<std::string> {};

TEST_P(SceneTruthOf, TapsLandOnTheObjectsAndSpotsOnTheFreeTable) {
  auto sim = Simulator::loadScene(GetParam());
  const FreeSpotOptions options;
  const SceneTruth truth = captureSceneTruth(*sim, options);
  const auto segmentation = sim->renderSegmentation();
  const auto frame = sim->renderRgbd();
  const auto objects = sim->objects();
  ASSERT_EQ(truth.objects.size(), objects.size());
  EXPECT_EQ(truth.scene, GetParam());
  EXPECT_EQ(truth.width, 640);
  EXPECT_EQ(truth.height, 480);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const auto& seen = truth.objects[i];
    const auto& object = objects[i];
    ASSERT_EQ(seen.name, object.name);
    EXPECT_EQ(seen.visible_pixels, segmentation.pixelCount(object.name)) << object.name;
    ASSERT_GT(seen.visible_pixels, 0U) << object.name;
    EXPECT_LT((seen.position_base - object.base_from_object.translation()).norm(), 1e-9);
    EXPECT_EQ(seen.half_extents, object.half_extents);
    EXPECT_EQ(maskFromRuns(seen.mask_runs, truth.width, truth.height),
              segmentation.mask(object.name))
        << object.name;
    // The interior pixel shows the object, lies in the box, well inside the mask.
    const auto index = static_cast<std::size_t>(seen.interior.v * truth.width + seen.interior.u);
    EXPECT_EQ(segmentation.object_names[static_cast<std::size_t>(segmentation.labels[index])],
              object.name);
    EXPECT_GE(seen.interior.u, seen.box.u_min);
    EXPECT_LE(seen.interior.u, seen.box.u_max);
    EXPECT_GE(seen.interior.v, seen.box.v_min);
    EXPECT_LE(seen.interior.v, seen.box.v_max);
    EXPECT_GE(seen.interior.distance_px, 2.0) << object.name;
    // Its 3D point is on the object.
    const auto& p = frame.cloud[index];
    ASSERT_TRUE(std::isfinite(p.z));
    const Eigen::Vector3d in_base = frame.info.base_from_camera * Eigen::Vector3d(p.x, p.y, p.z);
    const Eigen::Vector3d local = object.base_from_object.inverse() * in_base;
    EXPECT_TRUE((local.cwiseAbs().array() <= object.half_extents.array() + kPointSlack).all())
        << object.name << ": " << local.transpose();
    // The front-face tap shows the object too, at its centre height.
    ASSERT_TRUE(seen.front_face.has_value()) << object.name;
    const auto front =
        static_cast<std::size_t>(seen.front_face->v * truth.width + seen.front_face->u);
    EXPECT_EQ(segmentation.object_names[static_cast<std::size_t>(segmentation.labels[front])],
              object.name);
    const auto& f = frame.cloud[front];
    ASSERT_TRUE(std::isfinite(f.z));
    const Eigen::Vector3d front_base = frame.info.base_from_camera * Eigen::Vector3d(f.x, f.y, f.z);
    EXPECT_LE(std::abs(front_base.z() - object.base_from_object.translation().z()), kFrontBandM)
        << object.name;
    const double centre_depth =
        (frame.info.base_from_camera.inverse() * object.base_from_object.translation()).z();
    EXPECT_LT(f.z, centre_depth) << object.name << ": the front face is nearer than the centre";
  }
  ASSERT_FALSE(truth.free_spots.empty());
  const double table = sim->surfaceHeight(kPlaceTableGeom);
  for (std::size_t s = 0; s < truth.free_spots.size(); ++s) {
    const auto& spot = truth.free_spots[s];
    EXPECT_NEAR(spot.point_base.z(), table, 1e-9);
    EXPECT_GE(spot.clearance_m, options.min_clearance_m);
    const auto index = static_cast<std::size_t>(spot.v * truth.width + spot.u);
    EXPECT_EQ(segmentation.labels[index], SegmentationImage::kNoObject);
    const auto& p = frame.cloud[index];
    ASSERT_TRUE(std::isfinite(p.z));
    const Eigen::Vector3d in_base = frame.info.base_from_camera * Eigen::Vector3d(p.x, p.y, p.z);
    EXPECT_LT((in_base - spot.point_base).norm(), kSpotTolerance) << "spot " << s;
    for (const auto& object : objects) {
      const double gap =
          (spot.point_base.head<2>() - object.base_from_object.translation().head<2>()).norm();
      EXPECT_GE(gap, object.half_extents.head<2>().norm() + options.min_clearance_m - 1e-9);
    }
    for (std::size_t t = 0; t < s; ++t) {
      EXPECT_GE((truth.free_spots[t].point_base - spot.point_base).norm(),
                options.min_separation_m);
      EXPECT_GE(truth.free_spots[t].clearance_m, spot.clearance_m);
    }
  }
}

// The kept spots cover the whole free table: every free grid point is near a kept spot, so the
// spots within the arm's reach are there even when farther ones have more clearance.
TEST_P(SceneTruthOf, FreeSpotsCoverTheWholeFreeTable) {
  auto sim = Simulator::loadScene(GetParam());
  const FreeSpotOptions options;
  FreeSpotOptions every = options;
  every.min_separation_m = 0.0;
  every.max_spots = 100000;
  const SceneTruth kept = captureSceneTruth(*sim, options);
  const SceneTruth all = captureSceneTruth(*sim, every);
  ASSERT_GT(all.free_spots.size(), kept.free_spots.size());
  for (const auto& spot : all.free_spots) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& k : kept.free_spots) nearest = std::min(nearest, (k.point_base - spot.point_base).norm());
    EXPECT_LT(nearest, options.min_separation_m)
        << "free point (" << spot.point_base.x() << ", " << spot.point_base.y() << ") has no kept spot near it";
  }
}

TEST(MaskFromRuns, PaintsTheRunsAndRejectsRunsOutsideTheImage) {
  const std::vector<std::pair<std::size_t, std::size_t>> runs = {{1, 2}, {5, 1}};
  EXPECT_EQ(maskFromRuns(runs, 3, 2), (std::vector<std::uint8_t>{0, 255, 255, 0, 0, 255}));
  EXPECT_THROW(maskFromRuns({{5, 2}}, 3, 2), SimError);
  EXPECT_THROW(maskFromRuns({{6, 0}}, 3, 2), SimError);
  EXPECT_THROW(maskFromRuns({}, 0, 2), SimError);
}

INSTANTIATE_TEST_SUITE_P(Scenes, SceneTruthOf,
                         ::testing::Values("cabinet1", "cabinet2", "tabletop"));

TEST(SceneTruth, JsonCarriesEveryField) {
  auto sim = Simulator::loadScene("cabinet2");
  const SceneTruth truth = captureSceneTruth(*sim);
  const auto json = nlohmann::json::parse(toJson(truth));
  EXPECT_EQ(json["scene"], "cabinet2");
  EXPECT_EQ(json["frame"], "base");
  ASSERT_EQ(json["objects"].size(), truth.objects.size());
  const auto& first = json["objects"][0];
  EXPECT_EQ(first["name"], truth.objects[0].name);
  EXPECT_EQ(first["visible_pixels"], truth.objects[0].visible_pixels);
  EXPECT_EQ(first["bbox"]["u_max"], truth.objects[0].box.u_max);
  EXPECT_EQ(first["interior_pixel"]["u"], truth.objects[0].interior.u);
  EXPECT_EQ(first["interior_pixel"]["v"], truth.objects[0].interior.v);
  EXPECT_DOUBLE_EQ(first["position_base"][2].get<double>(), truth.objects[0].position_base.z());
  ASSERT_EQ(json["free_table_spots"].size(), truth.free_spots.size());
  EXPECT_EQ(json["free_table_spots"][0]["pixel"]["u"], truth.free_spots[0].u);
  // The one reader gets the captured truth back (the unit tests compare every field).
  const SceneTruth read = parseSceneTruth(toJson(truth));
  ASSERT_EQ(read.objects.size(), truth.objects.size());
  for (std::size_t i = 0; i < truth.objects.size(); ++i) {
    EXPECT_EQ(read.objects[i].mask_runs, truth.objects[i].mask_runs) << truth.objects[i].name;
    EXPECT_EQ(read.objects[i].position_base, truth.objects[i].position_base);
    EXPECT_EQ(read.objects[i].front_face.has_value(), truth.objects[i].front_face.has_value());
  }
  ASSERT_EQ(read.free_spots.size(), truth.free_spots.size());
  EXPECT_EQ(read.free_spots[0].point_base, truth.free_spots[0].point_base);
  EXPECT_EQ(read.held_object, truth.held_object);
  // The arm as the simulator measures it: its seven joints, the TCP, the finger opening.
  ASSERT_TRUE(read.arm.has_value());
  const auto state = sim->jointState();
  ASSERT_EQ(read.arm->joints.size(), sim->armJointNames().size());
  for (std::size_t j = 0; j < read.arm->joints.size(); ++j) {
    EXPECT_EQ(read.arm->joints[j].first, sim->armJointNames()[j]);
    EXPECT_EQ(read.arm->joints[j].second, state.positions[j]);
  }
  EXPECT_TRUE(read.arm->tcp_base.isApprox(sim->tcpPose().translation(), 1e-12));
  EXPECT_EQ(read.arm->gripper_opening_m, sim->gripperState().width_m);
  EXPECT_GT(read.arm->gripper_opening_m, 0.0);
}

TEST(SceneTruth, NoFreeSpotWhenTheClearanceCannotBeMetAndBadOptionsThrow) {
  auto sim = Simulator::loadScene("tabletop");
  FreeSpotOptions options;
  options.min_clearance_m = 1.0;  // nothing on a 44 cm table is a metre from every object
  EXPECT_TRUE(captureSceneTruth(*sim, options).free_spots.empty());
  options.grid_step_m = 0.0;
  EXPECT_THROW(captureSceneTruth(*sim, options), SimError);
}

}  // namespace
}  // namespace pats::sim
