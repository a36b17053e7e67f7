#include "pats/sim/simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>

#include "pats/sim/image_io.hpp"
#include "pats/sim/resource_locator.hpp"
#include "pats/sim/sim_error.hpp"
#include "scene_ik.hpp"

namespace pats::sim {
namespace {

constexpr std::size_t kObjectsPerScene = 10;
constexpr std::size_t kMinVisiblePixels = 150;
constexpr double kDepthTolerance = 0.005;     // m, the figure
constexpr double kPlanarTolerance = 0.01;     // m
constexpr double kMaskSlack = 0.006;          // m around an object's box
constexpr double kMiddleShelf = 0.22;         // m, resources/sim/README.md
constexpr double kBottomShelf = -0.10;
constexpr double kTableTop = 0.02;

std::vector<double> home() { return {kHomeArmPositions.begin(), kHomeArmPositions.end()}; }

// Writes PNGs for people to look at when PATS_SIM_SAVE_PNG names a folder.
void maybeSave(const std::string& stem, const RgbdFrame& frame, const SegmentationImage& seg) {
  const char* dir = std::getenv("PATS_SIM_SAVE_PNG");
  if (dir == nullptr) return;
  writePng(std::filesystem::path(dir) / (stem + "_color.png"), frame.color);
  writePng(std::filesystem::path(dir) / (stem + "_segmentation.png"), colorize(seg));
}

class EveryScene : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryScene, LoadsAndTheCameraSeesEveryObject) {
  auto sim = Simulator::loadScene(GetParam());
  const auto objects = sim->objects();
  ASSERT_EQ(objects.size(), kObjectsPerScene);
  const auto segmentation = sim->renderSegmentation();
  const auto frame = sim->renderRgbd();
  maybeSave(GetParam(), frame, segmentation);
  for (const auto& object : objects) {
    EXPECT_TRUE(object.upright) << object.name << " fell over while settling";
    EXPECT_GE(segmentation.pixelCount(object.name), kMinVisiblePixels) << object.name;
    EXPECT_LE(2.0 * std::min(object.half_extents.x(), object.half_extents.y()), kGripperMaxWidth)
        << object.name << " does not fit the hand";
  }
  // Camera info is the Xtion's.
  const auto info = sim->cameraInfo();
  EXPECT_EQ(info.intrinsics.width, 640);
  EXPECT_EQ(info.intrinsics.height, 480);
  EXPECT_NEAR(info.intrinsics.fx, 525.0, 0.5);
  EXPECT_NEAR(info.intrinsics.fy, 525.0, 0.5);
  EXPECT_EQ(info.frame_id, "camera_color_optical_frame");
}

INSTANTIATE_TEST_SUITE_P(Scenes, EveryScene, ::testing::Values("cabinet1", "cabinet2", "tabletop"));

// Reads the organized cloud at the pixel where a known base-frame point projects and returns
// that cloud point in base.
Eigen::Vector3d cloudPointAt(const RgbdFrame& frame, const Eigen::Vector3d& base_point) {
  const Eigen::Vector3d in_camera = frame.info.base_from_camera.inverse() * base_point;
  const Eigen::Vector2d uv = project(frame.info.intrinsics, in_camera);
  const int u = static_cast<int>(std::lround(uv.x()));
  const int v = static_cast<int>(std::lround(uv.y()));
  EXPECT_TRUE(u >= 0 && u < frame.color.width && v >= 0 && v < frame.color.height) << base_point.transpose();
  const auto& p = frame.cloud[static_cast<std::size_t>(v) * static_cast<std::size_t>(frame.color.width) +
                              static_cast<std::size_t>(u)];
  return frame.info.base_from_camera * Eigen::Vector3d(p.x, p.y, p.z);
}

TEST(Simulator, DepthCloudMatchesKnownGeometry) {
  auto sim = Simulator::loadScene("cabinet1");
  EXPECT_NEAR(sim->surfaceHeight("shelf_middle"), kMiddleShelf, 1e-9);
  EXPECT_NEAR(sim->surfaceHeight("shelf_bottom"), kBottomShelf, 1e-9);
  EXPECT_NEAR(sim->surfaceHeight("table_top"), kTableTop, 1e-9);
  const auto frame = sim->renderRgbd();
  // Points on the middle shelf, the bottom shelf and the table, between the objects.
  for (const Eigen::Vector3d& surface_point : {Eigen::Vector3d(0.55, -0.175, kMiddleShelf),
                                               Eigen::Vector3d(0.53, -0.175, kBottomShelf),
                                               Eigen::Vector3d(0.30, 0.62, kTableTop)}) {
    const Eigen::Vector3d seen = cloudPointAt(frame, surface_point);
    EXPECT_NEAR(seen.z(), surface_point.z(), kDepthTolerance) << surface_point.transpose();
    EXPECT_LT((seen.head<2>() - surface_point.head<2>()).norm(), kPlanarTolerance) << surface_point.transpose();
  }
  // Every cloud point an object's mask covers lies on that object (its box, in its frame).
  const auto segmentation = sim->renderSegmentation();
  for (const auto& object : sim->objects()) {
    const auto mask = segmentation.mask(object.name);
    std::size_t checked = 0;
    for (std::size_t i = 0; i < mask.size(); ++i) {
      if (mask[i] == 0) continue;
      const auto& p = frame.cloud[i];
      ASSERT_TRUE(std::isfinite(p.z));
      const Eigen::Vector3d local =
          object.base_from_object.inverse() * (frame.info.base_from_camera * Eigen::Vector3d(p.x, p.y, p.z));
      EXPECT_TRUE((local.cwiseAbs() - object.half_extents).maxCoeff() < kMaskSlack)
          << object.name << " pixel " << i << " at " << local.transpose();
      ++checked;
    }
    EXPECT_GT(checked, 0U) << object.name;
  }
}

TEST(Simulator, TheArmReachesEveryObjectOnTheShelves) {
  const test::SceneIk ik(scenePath("cabinet1"));
  auto sim = Simulator::loadScene("cabinet1");
  constexpr double kApproachYawShare = 0.5;  // approach half-way turned towards the shoulder
  for (const auto& object : sim->objects()) {
    // A frontal grasp at the object's centre, or 5 cm above its base for tall ones.
    const Eigen::Vector3d centre = object.base_from_object.translation();
    const double base_z = centre.z() - object.half_extents.z();
    const Eigen::Vector3d grasp(centre.x(), centre.y(), std::min(centre.z(), base_z + 0.05));
    const double bearing = std::atan2(grasp.y(), grasp.x());
    const std::vector<std::vector<double>> seeds = {{bearing, 0.3, 0.0, -1.8, 0.0, 2.1, 0.785},
                                                    {bearing, -0.3, 0.0, -2.2, 0.0, 1.6, 0.785},
                                                    {0.0, 0.5, -0.5, -1.5, 0.5, 2.0, 0.0}};
    // Approaches from level to 45° down, as a grasp planner might choose in a shelf.
    std::optional<std::vector<double>> q;
    std::string why;
    // (Straight ahead at shoulder height the wrist cannot point the tool along the forearm:
    // there a level approach has no IK solution, a slightly turned one has.)
    for (const auto& [yaw, pitch] : std::vector<std::pair<double, double>>{
             {0.0, 0.0}, {0.0, 0.25}, {0.0, 0.5}, {0.3, 0.25}, {-0.3, 0.25}, {0.0, 0.8}}) {
      q = ik.solveFromSeeds(test::SceneIk::frontal(grasp, kApproachYawShare * bearing + yaw, pitch), seeds);
      why += " yaw " + std::to_string(yaw) + " pitch " + std::to_string(pitch) + ":";
      if (!q) why += " no IK;";
      if (!q) continue;
      const auto touched = ik.robotContacts(*q, true);
      if (touched.empty()) break;
      for (const auto& name : touched) why += " " + name;
      q.reset();
    }
    ASSERT_TRUE(q.has_value()) << object.name << " out of reach without touching the furniture:" << why;
    // The simulator's TCP agrees with the independent model.
    sim->resetArm(*q);
    EXPECT_LT((sim->tcpPose().translation() - grasp).norm(), 1e-3) << object.name;
  }
}

JointTrajectory twoPointMove(const std::vector<std::string>& names, const std::vector<double>& from,
                             const std::vector<double>& to, double duration) {
  JointTrajectory t;
  t.joint_names = names;
  std::vector<double> mid(from.size());
  for (std::size_t j = 0; j < from.size(); ++j) mid[j] = 0.5 * (from[j] + to[j]);
  const std::vector<double> zero(from.size(), 0.0);
  std::vector<double> mid_velocity(from.size());
  for (std::size_t j = 0; j < from.size(); ++j) mid_velocity[j] = 1.5 * (to[j] - from[j]) / duration;
  t.points.push_back({mid, mid_velocity, 0.5 * duration, {}});
  t.points.push_back({to, zero, duration, {}});
  return t;
}

TEST(Simulator, FollowsATrajectoryWithinTolerance) {
  auto sim = Simulator::loadScene("cabinet1");
  const auto start = home();
  const std::vector<double> goal = {2.0, 0.3, 0.3, -2.2, 0.2, 2.0, 0.3};
  constexpr double kDuration = 2.0;
  sim->followTrajectory(twoPointMove(sim->armJointNames(), start, goal, kDuration));
  EXPECT_EQ(sim->trajectoryResult().status, TrajectoryStatus::kExecuting);
  sim->advance(0.5 * kDuration);
  const auto mid = sim->jointState();
  for (std::size_t j = 0; j < kArmJointCount; ++j) {
    EXPECT_NEAR(mid.positions[j], 0.5 * (start[j] + goal[j]), 0.02) << mid.names[j];
  }
  sim->advance(0.5 * kDuration + 0.5);
  const auto result = sim->trajectoryResult();
  EXPECT_EQ(result.status, TrajectoryStatus::kSucceeded) << result.message;
  EXPECT_LT(result.max_path_error_rad, 0.03);
  const auto end = sim->jointState();
  for (std::size_t j = 0; j < kArmJointCount; ++j) EXPECT_NEAR(end.positions[j], goal[j], 0.01) << end.names[j];
  // Joint order in the message does not matter.
  auto reversed = twoPointMove(sim->armJointNames(), goal, start, kDuration);
  std::reverse(reversed.joint_names.begin(), reversed.joint_names.end());
  for (auto& point : reversed.points) {
    std::reverse(point.positions.begin(), point.positions.end());
    std::reverse(point.velocities.begin(), point.velocities.end());
  }
  sim->followTrajectory(reversed);
  sim->advance(kDuration + 0.5);
  EXPECT_EQ(sim->trajectoryResult().status, TrajectoryStatus::kSucceeded);
  EXPECT_NEAR(sim->jointState().positions[0], start[0], 0.01);
}

TEST(Simulator, StopHaltsTheArm) {
  auto sim = Simulator::loadScene("cabinet1");
  auto goal = home();
  goal[0] = 1.6;  // swing joint 1 through the free space behind the robot
  JointTrajectory t;
  t.joint_names = sim->armJointNames();
  t.points.push_back({goal, {}, 2.0, {}});
  sim->followTrajectory(t);
  sim->advance(1.0);
  const auto before = sim->jointState();
  ASSERT_GT(std::abs(before.velocities[0]), 0.3) << "the arm should be moving when stopped";
  sim->stop();
  EXPECT_EQ(sim->trajectoryResult().status, TrajectoryStatus::kStopped);
  sim->advance(1.0);
  const auto after = sim->jointState();
  EXPECT_NEAR(after.positions[0], before.positions[0], 0.03);
  for (std::size_t j = 0; j < kArmJointCount; ++j) EXPECT_LT(std::abs(after.velocities[j]), 0.01) << after.names[j];
  EXPECT_GT(std::abs(after.positions[0] - goal[0]), 0.4);
}

TEST(Simulator, BadInputIsAClearError) {
  EXPECT_THROW(Simulator("/nonexistent/scene.xml"), SimError);
  EXPECT_THROW(Simulator::loadScene("kitchen"), SimError);
  const auto broken = std::filesystem::path(PATS_BINARY_DIR) / "tests" / "broken_scene.xml";
  std::ofstream(broken) << "<mujoco><worldbody><geom type='nonsense'/></worldbody></mujoco>";
  EXPECT_THROW(Simulator{broken}, SimError);

  auto sim = Simulator::loadScene("cabinet1");
  const auto names = sim->armJointNames();
  JointTrajectory t;
  t.joint_names = {names.begin(), names.end() - 1};
  t.points.push_back({std::vector<double>(6, 0.0), {}, 1.0, {}});
  EXPECT_THROW(sim->followTrajectory(t), SimError);  // six joints
  t.joint_names = names;
  auto q = home();
  q[2] = std::numeric_limits<double>::quiet_NaN();
  t.points = {{q, {}, 1.0, {}}};
  EXPECT_THROW(sim->followTrajectory(t), SimError);
  EXPECT_EQ(sim->trajectoryResult().status, TrajectoryStatus::kIdle);
  EXPECT_THROW(sim->gripperMove(0.2), SimError);
  EXPECT_THROW(sim->gripperGrasp(-1.0), SimError);
  EXPECT_THROW(sim->advance(std::numeric_limits<double>::infinity()), SimError);
  EXPECT_THROW(sim->step(-1), SimError);
  EXPECT_THROW(sim->object("unicorn"), SimError);
  EXPECT_THROW(sim->resetArm({0.0, 0.0}), SimError);
  EXPECT_THROW((void)sim->surfaceHeight("ceiling"), SimError);
  // Still usable.
  sim->advance(0.1);
  EXPECT_EQ(sim->objects().size(), kObjectsPerScene);
}

TEST(Simulator, SameSeedSameWorld) {
  SimulatorOptions options;
  options.seed = 7;
  options.object_position_jitter_m = 0.01;
  options.object_yaw_jitter_rad = 0.2;
  auto a = Simulator::loadScene("cabinet2", options);
  auto b = Simulator::loadScene("cabinet2", options);
  options.seed = 8;
  auto c = Simulator::loadScene("cabinet2", options);
  a->advance(0.2);
  b->advance(0.2);
  c->advance(0.2);
  const auto oa = a->objects();
  const auto ob = b->objects();
  const auto oc = c->objects();
  double differs = 0.0;
  for (std::size_t i = 0; i < oa.size(); ++i) {
    EXPECT_EQ(oa[i].base_from_object.matrix(), ob[i].base_from_object.matrix()) << oa[i].name;
    differs += (oa[i].base_from_object.translation() - oc[i].base_from_object.translation()).norm();
  }
  EXPECT_GT(differs, 0.01);
  EXPECT_EQ(a->freeTableSpot(0.05), b->freeTableSpot(0.05));
}

TEST(Simulator, FreeTableSpotIsOnTheTableAwayFromObjects) {
  auto sim = Simulator::loadScene("tabletop");
  constexpr double kClearance = 0.06;
  const auto spot = sim->freeTableSpot(kClearance);
  ASSERT_TRUE(spot.has_value());
  EXPECT_NEAR(spot->z(), kTableTop, 1e-9);
  // Put an object there; the next spot keeps its distance.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  const auto cup = sim->object("green_cylinder");
  pose.translation() = *spot + Eigen::Vector3d(0, 0, cup.half_extents.z() + 0.002);
  sim->setObjectPose("green_cylinder", pose);
  sim->advance(0.3);
  EXPECT_TRUE(sim->object("green_cylinder").upright);
  for (int i = 0; i < 20; ++i) {
    const auto next = sim->freeTableSpot(kClearance);
    ASSERT_TRUE(next.has_value());
    EXPECT_GT((next->head<2>() - spot->head<2>()).norm(), kClearance);
  }
  EXPECT_FALSE(sim->freeTableSpot(1.0).has_value());
}

}  // namespace
}  // namespace pats::sim
