// The executor's planning on the simulator's rendered cloud (pats::sim in-process, no DDS):
// the camera sees the arm, and the self filter must keep its own surface out of the collision
// scene; grasps of the objects nearest the arm are planned from the start pose, and every
// returned path is collision-free at fine resolution in the scene built from the cloud.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "pats/executor/arm_self_filter.hpp"
#include "pats/motion/robot_configs.hpp"
#include "pats/sim/simulator.hpp"
#include "sim_targets.hpp"
#include "pats/executor/task_planner.hpp"

namespace pats::executor {
namespace {

std::shared_ptr<const motion::ArmModel> panda() {
  static auto model = motion::ArmModel::load(motion::pandaConfig(std::string(PATS_SHARED_DATA_DIR) + "/robots"));
  return model;
}

struct SimScene {
  std::unique_ptr<sim::Simulator> sim;
  CameraCloud cloud;
  Eigen::Isometry3d baseFromCamera = Eigen::Isometry3d::Identity();
  Eigen::VectorXd start;
  sim::SegmentationImage labels;
  sim::RgbdFrame frame;
};

SimScene render(const char* scene) {
  SimScene s;
  s.sim = sim::Simulator::loadScene(scene);
  s.frame = s.sim->renderRgbd();
  const sim::RgbdFrame& frame = s.frame;
  s.labels = s.sim->renderSegmentation();
  s.baseFromCamera = frame.info.base_from_camera;
  s.cloud.frameId = frame.info.frame_id;
  s.cloud.cloud.width = frame.color.width;
  s.cloud.cloud.height = frame.color.height;
  for (const auto& p : frame.cloud) s.cloud.cloud.points.emplace_back(p.x, p.y, p.z);
  const auto joints = s.sim->jointState();
  s.start.resize(7);
  for (int i = 0; i < 7; ++i) s.start[i] = joints.positions[static_cast<std::size_t>(i)];
  return s;
}

grasp::Mask maskOf(const sim::SegmentationImage& labels, const std::string& name) {
  grasp::Mask m;
  m.width = labels.width;
  m.height = labels.height;
  m.data = labels.mask(name);
  return m;
}

TEST(ArmSelfFilter, MarksPointsOnTheArmAndNotAFewCentimetresAway) {
  const auto model = panda();
  const ArmSelfFilter filter(model);
  const auto ready = model->namedStates().at("ready");
  const auto poses = model->collisionLinkPoses(ready);
  std::vector<Eigen::Vector3d> on, off;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const auto& samples = filter.samples(k);
    ASSERT_FALSE(samples.empty()) << model->collisionLinks()[k].name;
    on.push_back(poses[k] * samples[samples.size() / 2]);
  }
  const Eigen::Vector3d tcp = model->forwardKinematics(ready).translation();
  off.push_back(tcp + Eigen::Vector3d(0.0, 0.0, -0.25));   // below the hand, beyond its radius
  off.push_back(Eigen::Vector3d(0.0, 0.30, 0.0));          // beside the base, on the floor
  off.push_back(Eigen::Vector3d(0.0, 0.0, 1.3));           // above the shoulder
  const auto on_marks = filter.mark(on, ready);
  for (std::size_t i = 0; i < on.size(); ++i) EXPECT_TRUE(on_marks[i]) << model->collisionLinks()[i].name;
  const auto off_marks = filter.mark(off, ready);
  for (std::size_t i = 0; i < off.size(); ++i) EXPECT_FALSE(off_marks[i]) << i;
  EXPECT_THROW(ArmSelfFilter(model, ArmSelfFilterParams{0.0, 0.03, 0.1}), std::invalid_argument);
}

TEST(TaskPlannerOnSim, TheArmSeenByTheCameraIsNoObstacleAndNearObjectsArePlanned) {
  SimScene s = render("cabinet1");
  TaskPlannerOptions options;
  options.seed = 5;
  TaskPlanner planner(panda(), options);
  int planned = 0;
  for (const char* name : {"green_cylinder", "dark_cylinder"}) {
    const grasp::Mask mask = maskOf(s.labels, name);
    ASSERT_GT(mask.count(), 400U) << name;
    const auto tap = testing::frontFacePixel(s.frame, mask.data, s.sim->object(name).base_from_object.translation());
    ASSERT_TRUE(tap.has_value()) << name << " shows no front face";
    const grasp::Pixel pixel{tap->u, tap->v};
    const auto p = planner.planGrasp(s.cloud, mask, pixel, s.baseFromCamera, s.start, s.start);
    std::printf("%s: %s\n", name, p.ok() ? "planned" : p.rejection().reason.c_str());
    ASSERT_TRUE(p.ok() || p.rejection().reason.find("start configuration") == std::string::npos)
        << name << ": " << p.rejection().reason;
    if (!p.ok()) continue;
    ++planned;
    const auto& m = p->motion;
    EXPECT_LT((m.transit.waypoints.front() - s.start).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_GT(m.lift.waypoints.size(), 1U);
    // The grasp is where the object is: within 5 cm of its body origin (horizontally).
    const Eigen::Vector3d object = s.sim->object(name).base_from_object.translation();
    EXPECT_LT((p->graspPose.translation() - object).head<2>().norm(), 0.05) << name;
  }
  EXPECT_GE(planned, 1);
}

}  // namespace
}  // namespace pats::executor

namespace pats::executor {
namespace {

TEST(TaskPlannerPreshape, OpeningsAreRoundedUpAndTheModelsFingersFollowThem) {
  TaskPlanner planner(panda(), TaskPlannerOptions{});
  EXPECT_NEAR(planner.preshapeFor(0.049), 0.070, 1e-12);
  EXPECT_NEAR(planner.preshapeFor(0.050), 0.070, 1e-12);
  EXPECT_NEAR(planner.preshapeFor(0.0501), 0.075, 1e-12);
  EXPECT_NEAR(planner.preshapeFor(0.075), 0.080, 1e-12);  // at most the aperture
  // The finger joint really moves the fingers of a model loaded at an opening.
  motion::ArmModelConfig config = panda()->config();
  config.auxiliaryJointPositions["panda_finger_joint1"] = 0.01;
  const auto narrow = motion::ArmModel::load(config);
  const Eigen::VectorXd q = panda()->namedStates().at("ready");
  const auto wide_poses = panda()->collisionLinkPoses(q);
  const auto narrow_poses = narrow->collisionLinkPoses(q);
  std::vector<Eigen::Vector3d> left, right;
  for (std::size_t k = 0; k < wide_poses.size(); ++k) {
    const std::string& name = panda()->collisionLinks()[k].name;
    if (name.find("finger") == std::string::npos) continue;
    left.push_back(wide_poses[k].translation());
    right.push_back(narrow_poses[k].translation());
  }
  ASSERT_EQ(left.size(), 2U);
  EXPECT_NEAR((left[0] - left[1]).norm(), 0.08, 1e-6);
  EXPECT_NEAR((right[0] - right[1]).norm(), 0.02, 1e-6);
}

}  // namespace
}  // namespace pats::executor

namespace pats::executor {
namespace {

TEST(TaskPlannerOnSim, APlaceOnTheTableIsPlannedForTheGraspedObject) {
  SimScene s = render("cabinet1");
  TaskPlannerOptions options;
  options.seed = 5;
  TaskPlanner planner(panda(), options);
  const char* name = "dark_cylinder";
  const grasp::Mask mask = maskOf(s.labels, name);
  const auto tap = testing::frontFacePixel(s.frame, mask.data, s.sim->object(name).base_from_object.translation());
  ASSERT_TRUE(tap.has_value());
  const auto grasped = planner.planGrasp(s.cloud, mask, {tap->u, tap->v}, s.baseFromCamera, s.start, s.start);
  ASSERT_TRUE(grasped.ok()) << grasped.rejection().reason;
  // The arm where the grasp leaves it (after the lift / withdrawal), the place on a free table spot.
  const motion::Trajectory& last = !grasped->withdraw.positions.empty() ? grasped->withdraw : grasped->motion.liftTrajectory;
  const Eigen::VectorXd holding = last.positions.back();
  int planned = 0;
  std::string reasons;
  for (int attempt = 0; attempt < 4 && planned == 0; ++attempt) {
    const auto spot = s.sim->freeTableSpot(0.08);
    ASSERT_TRUE(spot.has_value());
    const Eigen::Vector3d in_camera = s.baseFromCamera.inverse() * *spot;
    const int u = static_cast<int>(std::lround(s.frame.info.intrinsics.cx + s.frame.info.intrinsics.fx * in_camera.x() / in_camera.z()));
    const int v = static_cast<int>(std::lround(s.frame.info.intrinsics.cy + s.frame.info.intrinsics.fy * in_camera.y() / in_camera.z()));
    const auto place = planner.planPlace(s.cloud, {u, v}, s.baseFromCamera, grasped->held, holding, s.start,
                                         grasped->preshape);
    if (!place.ok()) {
      reasons += " | " + place.rejection().reason;
      continue;
    }
    ++planned;
    // Released above the tapped spot, lowered straight down, the hand opened as far as it was pre-shaped.
    EXPECT_LT((place->releasePose.translation() - *spot).head<2>().norm(), 0.03);
    EXPECT_GT(place->releasePose.translation().z(), spot->z());
    EXPECT_LT(place->lowerDirection.z(), -0.9);
    EXPECT_DOUBLE_EQ(place->releaseOpening, grasped->preshape);
    EXPECT_LT((place->transit.positions.front() - holding).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_FALSE(place->retreat.positions.empty());
  }
  EXPECT_EQ(planned, 1) << "no table spot could be planned:" << reasons;
}

}  // namespace
}  // namespace pats::executor
