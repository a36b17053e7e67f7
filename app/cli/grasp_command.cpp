#include "grasp_command.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "file_io.hpp"
#include "finite_range.hpp"
#include "pats/grasp/cloud_io.hpp"
#include "pats/grasp/grasp_planner.hpp"
#include "pats/grasp/support_plane.hpp"
#include "pats/motion/motion_planner.hpp"
#include "pats/motion/robot_configs.hpp"

#ifndef PATS_DEFAULT_ROBOTS_DIR
#define PATS_DEFAULT_ROBOTS_DIR "../shared/data/robots"
#endif

namespace pats::cli {
namespace {

// Offline robot placement (no robot base frame in a stored cloud): the base stands on the
// dominant support plane, its z axis against gravity, its x axis along the camera's viewing
// direction projected onto the table, `baseForward` metres ahead of the point below the camera
// and `baseLateral` to its left: a camera above and behind the arm, looking over its right
// shoulder at the table. The lateral offset lets side grasps (which approach from the camera's
// side) come in across the arm's workspace instead of from right next to its base; on the mOSD
// scenes the objects then lie 0.3–0.6 m from the base.
constexpr double kDefaultBaseForward = 0.20;  // m
constexpr double kDefaultBaseLateral = 0.35;  // m
constexpr double kMaxBaseOffset = 5.0;        // m, farther than any arm reaches
constexpr double kLiftDistance = 0.10;        // m, straight lift after closing the hand
constexpr int kExitRejected = 1;
constexpr double kCentimetres = 100.0;

struct GraspArgs {
  std::string pcd;
  std::string mask;
  int label = -1;
  std::string pixel;
  std::string gravity;
  std::string robot = "panda";
  std::string robotsDir = PATS_DEFAULT_ROBOTS_DIR;
  double baseForward = kDefaultBaseForward;
  double baseLateral = kDefaultBaseLateral;
  unsigned seed = 1;
  bool json = false;
  bool noPlan = false;
};

std::vector<double> parseNumbers(const std::string& text, std::size_t count, const char* what) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      values.push_back(std::stod(item, &used));
      if (used != item.size() || !std::isfinite(values.back())) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw CLI::ValidationError(what, "'" + text + "' is not a list of " + std::to_string(count) + " finite numbers");
    }
  }
  if (values.size() != count)
    throw CLI::ValidationError(what, "'" + text + "' needs " + std::to_string(count) + " comma-separated numbers");
  return values;
}

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json pose(const Eigen::Isometry3d& t) {
  const Eigen::Quaterniond q(t.linear());
  return {{"position", vec(t.translation())}, {"orientation_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
}

// camera_optical → base for the default placement.
Eigen::Isometry3d defaultBaseInCamera(const grasp::Plane& support, const Eigen::Vector3d& gravity,
                                      double forward, double lateral) {
  const Eigen::Vector3d up = -gravity.normalized();
  Eigen::Vector3d ahead = Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ().dot(up) * up;
  if (ahead.norm() < 1e-6) ahead = Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY().dot(up) * up;
  ahead.normalize();
  const Eigen::Vector3d left = up.cross(ahead);
  // The point of the support plane straight below the camera (the camera is the frame's origin).
  const double t = -support.offset / support.normal.dot(up);
  const Eigen::Vector3d foot = t * up;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear().col(0) = ahead;
  base.linear().col(1) = left;
  base.linear().col(2) = up;
  base.translation() = foot + forward * ahead + lateral * left;
  return base;
}

int run(const GraspArgs& args) {
  const grasp::OrganizedCloud cloud = grasp::loadOrganizedPcd(args.pcd);
  nlohmann::json out;
  auto finish = [&](bool ok, const std::string& reason) {
    out["ok"] = ok;
    out["reason"] = reason;
    if (args.json) {
      std::cout << out.dump(2) << "\n";
    } else if (!ok) {
      std::cout << "rejected: " << reason << "\n";
    }
    return ok ? 0 : kExitRejected;
  };

  // Mask.
  grasp::Mask mask;
  if (!args.mask.empty()) {
    const cv::Mat image = readImage(args.mask, cv::IMREAD_GRAYSCALE);
    mask.width = image.cols;
    mask.height = image.rows;
    mask.data.assign(image.begin<std::uint8_t>(), image.end<std::uint8_t>());
  } else {
    if (cloud.labels.empty()) throw std::runtime_error("'" + args.pcd + "' has no label field for --label");
    mask = grasp::maskFromLabel(cloud, static_cast<std::uint32_t>(args.label));
  }
  grasp::Pixel pixel = grasp::maskInteriorPixel(mask);
  if (!args.pixel.empty()) {
    const auto uv = parseNumbers(args.pixel, 2, "--pixel");
    pixel = {static_cast<int>(uv[0]), static_cast<int>(uv[1])};
  } else if (pixel.u < 0) {
    return finish(false, "the object mask is empty");
  }
  out["pixel"] = {pixel.u, pixel.v};

  // Gravity: given, or the dominant support plane's normal (towards the camera) negated.
  const auto support = grasp::findSupportPlane(cloud);
  Eigen::Vector3d gravity;
  if (!args.gravity.empty()) {
    const auto g = parseNumbers(args.gravity, 3, "--gravity");
    gravity = Eigen::Vector3d(g[0], g[1], g[2]);
  } else if (support) {
    gravity = support->gravity;
  } else {
    return finish(false, "no gravity: " + support.rejection().reason + " (give --gravity X,Y,Z)");
  }
  if (gravity.allFinite() && gravity.norm() > 0.0) gravity.normalize();
  out["gravity"] = vec(gravity);

  const grasp::GraspPlanner geometry;
  const auto proposal = geometry.planGrasp(cloud, mask.view(), pixel, gravity);
  if (!proposal) return finish(false, proposal.rejection().reason);
  const grasp::GraspProposal& g = proposal.value();
  out["type"] = grasp::toString(g.type);
  out["grasp_point"] = vec(g.graspPoint);
  out["normal"] = vec(g.normal);
  out["closing_axis"] = vec(g.closingAxis);
  out["width"] = g.width;
  out["height_above_bottom"] = g.heightAboveBottom;
  out["tcp_pose"] = pose(g.tcpPose);
  out["pre_grasp_point"] = vec(g.preGraspPoint);
  out["frame"] = "camera_optical";
  if (!args.json) {
    std::printf("%s grasp at (%.3f, %.3f, %.3f) m [camera_optical], width %.1f cm, normal (%.2f, %.2f, %.2f), "
                "%.1f cm above the object's bottom, approach %.0f cm from (%.3f, %.3f, %.3f)\n",
                grasp::toString(g.type), g.graspPoint.x(), g.graspPoint.y(), g.graspPoint.z(),
                g.width * kCentimetres, g.normal.x(), g.normal.y(), g.normal.z(),
                g.heightAboveBottom * kCentimetres, geometry.params().approachDistance * kCentimetres,
                g.preGraspPoint.x(), g.preGraspPoint.y(), g.preGraspPoint.z());
  }
  if (args.noPlan) return finish(true, "");
  if (!support) return finish(false, "no support plane to stand the robot on: " + support.rejection().reason);

  // Motion planning with the robot at its default offline placement.
  motion::ArmModelConfig config;
  if (args.robot == "panda")
    config = motion::pandaConfig(args.robotsDir);
  else if (args.robot == "iiwa")
    config = motion::iiwaConfig(args.robotsDir);
  else
    throw std::runtime_error("unknown --robot '" + args.robot + "' (panda or iiwa)");
  const auto model = motion::ArmModel::load(config);
  const Eigen::Isometry3d cameraToBase =
      defaultBaseInCamera(support->plane, gravity, args.baseForward, args.baseLateral);
  const Eigen::Isometry3d baseFromCamera = cameraToBase.inverse();
  out["base_pose_in_camera"] = pose(cameraToBase);

  motion::EnvironmentCloud environment;
  environment.points.reserve(cloud.points.size());
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    if (!cloud.points[i].allFinite()) continue;
    environment.points.push_back(baseFromCamera * cloud.points[i].cast<double>());
    environment.target.push_back(mask.data[i] != 0);
  }
  motion::CollisionScene scene(model);
  const Eigen::Isometry3d graspInBase = baseFromCamera * g.tcpPose;
  const std::size_t voxels = scene.setEnvironmentCloud(environment, graspInBase.translation());
  motion::PlannerParams params;
  params.seed = args.seed;
  motion::MotionPlanner planner(scene, params);
  motion::GraspMotionRequest request;
  const auto ready = model->namedStates().find("ready");
  request.start = ready != model->namedStates().end() ? ready->second : model->midConfiguration();
  request.graspPose = graspInBase;
  request.approachDistance = geometry.params().approachDistance;
  request.liftDirection = Eigen::Vector3d::UnitZ();
  request.liftDistance = kLiftDistance;
  const auto plan = planner.planGrasp(request);
  nlohmann::json planJson;
  planJson["robot"] = args.robot;
  planJson["environment_voxels"] = voxels;
  planJson["grasp_pose_in_base"] = pose(graspInBase);
  if (!plan) {
    planJson["ok"] = false;
    out["plan"] = planJson;
    return finish(false, plan.rejection().reason);
  }
  const motion::GraspMotionPlan& p = plan.value();
  planJson["ok"] = true;
  planJson["planning_time_s"] = p.planningSeconds;
  planJson["goals_tried"] = p.goalsTried;
  planJson["transit_waypoints"] = p.transit.waypoints.size();
  planJson["transit_length_rad"] = p.transit.length();
  planJson["approach_waypoints"] = p.approach.waypoints.size();
  planJson["lift_waypoints"] = p.lift.waypoints.size();
  planJson["duration_s"] = p.duration();
  out["plan"] = planJson;
  if (!args.json) {
    std::printf("plan (%s, base %.2f m ahead of the camera's foot point): transit %zu waypoints / %.2f rad, "
                "approach %zu, lift %zu; motion %.2f s; planned in %.3f s\n",
                args.robot.c_str(), args.baseForward, p.transit.waypoints.size(), p.transit.length(),
                p.approach.waypoints.size(), p.lift.waypoints.size(), p.duration(), p.planningSeconds);
  }
  return finish(true, "");
}

}  // namespace

void addGraspCommand(CLI::App& app) {
  auto args = std::make_shared<GraspArgs>();
  CLI::App* cmd = app.add_subcommand(
      "grasp",
      "Grasp geometry + motion planning on a stored organized cloud: prints the proposal (grasp "
      "type, pose, width, approach, plan length / time) or the rejection's reason");
  cmd->add_option("--pcd", args->pcd, "Organized PCD cloud (x y z [rgb] [label], metres, camera_optical)")
      ->required()
      ->check(CLI::ExistingFile);
  auto* mask = cmd->add_option("--mask", args->mask, "Object mask PNG, same size as the cloud (nonzero = object)")
                   ->check(CLI::ExistingFile);
  auto* label = cmd->add_option("--label", args->label, "mOSD object K: points whose label / 10 == K");
  mask->excludes(label);
  cmd->add_option("--pixel", args->pixel,
                  "Grasp tap U,V (default: the mask pixel farthest from the mask's border)");
  cmd->add_option("--gravity", args->gravity,
                  "Gravity X,Y,Z in the cloud's frame (default: minus the dominant plane's normal)");
  cmd->add_option("--robot", args->robot, "Arm to plan for: panda or iiwa")->capture_default_str();
  cmd->add_option("--robots-dir", args->robotsDir, "Folder with franka_panda/ and kuka_iiwa14_r820/")
      ->capture_default_str();
  cmd->add_option("--base-forward", args->baseForward,
                  "Offline placement: robot base this far (m) ahead of the point on the table below "
                  "the camera, along the viewing direction")
      ->capture_default_str()
      ->check(finiteRange(-kMaxBaseOffset, kMaxBaseOffset));
  cmd->add_option("--base-lateral", args->baseLateral, "Offline placement: base offset (m) to the left")
      ->capture_default_str()
      ->check(finiteRange(-kMaxBaseOffset, kMaxBaseOffset));
  cmd->add_option("--seed", args->seed, "Planner seed (non-zero: deterministic)")->capture_default_str();
  cmd->add_flag("--json", args->json, "Print one JSON object (ok, type, grasp_point, normal, width, reason, plan)");
  cmd->add_flag("--no-plan", args->noPlan, "Geometry only, no motion planning");
  cmd->callback([args, mask, label]() {
    if (mask->count() == 0 && label->count() == 0)
      throw CLI::ValidationError("pats grasp", "give --mask PNG or --label K");
    const int code = run(*args);
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace pats::cli
