#include "task_planner.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "pats/comms/messages.hpp"

namespace pats::executor {

namespace {

constexpr std::size_t kPlaceGoalCandidates = 6;

comms::Rejection noGrasp(std::string reason) {
  return comms::Rejection{pats_msgs_msg_dds__Plan_Constants_REJECT_NO_GRASP_, std::move(reason)};
}
comms::Rejection noPath(std::string reason) {
  return comms::Rejection{pats_msgs_msg_dds__Plan_Constants_REJECT_NO_PATH_, std::move(reason)};
}

// Restores the scene's "target ignored" switch when leaving a scope.
class TargetIgnored {
 public:
  TargetIgnored(motion::CollisionScene& scene, bool ignored) : scene_(scene), was_(scene.targetIgnored()) {
    scene_.setTargetIgnored(ignored);
  }
  ~TargetIgnored() { scene_.setTargetIgnored(was_); }
  TargetIgnored(const TargetIgnored&) = delete;
  TargetIgnored& operator=(const TargetIgnored&) = delete;

 private:
  motion::CollisionScene& scene_;
  bool was_;
};

}  // namespace

struct TaskPlanner::Rig {
  Rig(std::shared_ptr<const motion::ArmModel> m, const motion::PlannerParams& params)
      : model(std::move(m)), scene(model), planner(scene, params), ik(model, params.ik) {}
  std::shared_ptr<const motion::ArmModel> model;
  motion::CollisionScene scene;
  motion::MotionPlanner planner;
  motion::InverseKinematics ik;
};

std::vector<Eigen::Isometry3d> releaseCandidates(const Eigen::Isometry3d& release, grasp::GraspType type) {
  constexpr double kSideHeadingStep = M_PI / 6.0;
  const std::vector<double> yaws = type == grasp::GraspType::Top
                                       ? std::vector<double>{0.0, M_PI}
                                       : std::vector<double>{0.0, kSideHeadingStep, -kSideHeadingStep};
  std::vector<Eigen::Isometry3d> out;
  for (const double yaw : yaws) {
    Eigen::Isometry3d pose = release;
    pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * release.linear();
    out.push_back(pose);
  }
  return out;
}

TaskPlanner::TaskPlanner(std::shared_ptr<const motion::ArmModel> model, TaskPlannerOptions options)
    : model_(std::move(model)),
      options_(options),
      self_filter_(model_, ArmSelfFilterParams{0.01, options.armFilterMargin, options.handFilterRadius}),
      planner_params_([&] {
        motion::PlannerParams p;
        p.planningTime = options.planningTime;
        p.seed = options.seed;
        p.timing.velocityScale = options.speedLimitScale;
        p.timing.accelerationScale = options.speedLimitScale;
        return p;
      }()) {
  for (const auto& limit : model_->limits()) joint_names_.push_back(limit.name);
}

TaskPlanner::~TaskPlanner() = default;

double TaskPlanner::preshapeFor(double width) const {
  constexpr double kStep = 0.005;
  const double wanted = std::ceil((std::max(width, 0.0) + options_.preshapeClearance) / kStep - 1e-9) * kStep;
  return std::min(wanted, options_.aperture);
}

TaskPlanner::Rig& TaskPlanner::rigFor(double opening) {
  const int key = options_.fingerJoint.empty() ? -1 : static_cast<int>(std::lround(opening * 1000.0));
  auto it = rigs_.find(key);
  if (it != rigs_.end()) return *it->second;
  std::shared_ptr<const motion::ArmModel> model = model_;
  if (key >= 0) {
    motion::ArmModelConfig config = model_->config();
    config.auxiliaryJointPositions[options_.fingerJoint] = opening / 2.0;
    model = motion::ArmModel::load(config);
  }
  return *rigs_.emplace(key, std::make_unique<Rig>(model, planner_params_)).first->second;
}

motion::Trajectory TaskPlanner::timed(const motion::JointPath& path) const {
  return motion::timeParameterize(path, model_->limits(), planner_params_.timing);
}

motion::EnvironmentCloud TaskPlanner::environment(const CameraCloud& cloud,
                                                  const Eigen::Isometry3d& base_from_camera,
                                                  const Eigen::VectorXd& start,
                                                  const std::vector<std::uint8_t>* target_mask) const {
  std::vector<Eigen::Vector3d> points;
  std::vector<bool> target;
  points.reserve(cloud.cloud.points.size());
  for (std::size_t i = 0; i < cloud.cloud.points.size(); ++i) {
    const Eigen::Vector3f& p = cloud.cloud.points[i];
    if (!p.allFinite()) continue;
    points.push_back(base_from_camera * p.cast<double>());
    target.push_back(target_mask != nullptr && (*target_mask)[i] != 0);
  }
  const std::vector<bool> arm = self_filter_.mark(points, start);
  motion::EnvironmentCloud env;
  env.points.reserve(points.size());
  env.target.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (arm[i]) continue;
    env.points.push_back(points[i]);
    env.target.push_back(target[i]);
  }
  return env;
}

PlanOutcome<PlannedGrasp> TaskPlanner::planGrasp(const CameraCloud& cloud, const grasp::Mask& mask,
                                                 grasp::Pixel pixel,
                                                 const Eigen::Isometry3d& base_from_camera,
                                                 const Eigen::VectorXd& start,
                                                 const Eigen::VectorXd& home) {
  const Eigen::Isometry3d camera_from_base = base_from_camera.inverse();
  const Eigen::Vector3d gravity_camera = camera_from_base.linear() * -Eigen::Vector3d::UnitZ();
  const auto geometry = grasp_geometry_.planGrasp(cloud.cloud, mask.view(), pixel, gravity_camera);
  if (!geometry) return noGrasp(geometry.rejection().reason);

  PlannedGrasp out;
  out.geometry = geometry.value();
  out.start = start;
  out.preshape = preshapeFor(out.geometry.width);
  Rig& rig = rigFor(out.preshape);
  motion::CollisionScene& scene = rig.scene;
  motion::MotionPlanner& planner = rig.planner;
  const motion::EnvironmentCloud env = environment(cloud, base_from_camera, start, &mask.data);
  const Eigen::Isometry3d grasp_in_base = base_from_camera * out.geometry.tcpPose;
  scene.setTargetIgnored(false);
  motion::EnvironmentParams env_params;
  env_params.targetContactRadius = options_.targetContactRadius;
  scene.setEnvironmentCloud(env, grasp_in_base.translation(), env_params);

  motion::GraspMotionRequest request;
  request.start = start;
  request.graspPose = grasp_in_base;
  request.approachDistance = grasp_geometry_.params().approachDistance;
  request.liftDirection = Eigen::Vector3d::UnitZ();
  request.liftDistance = options_.liftDistance;
  auto motion = planner.planGrasp(request);
  if (!motion) return noPath(motion.rejection().reason);
  out.motion = std::move(motion.value());
  out.graspPose = out.motion.graspPose;

  // Withdraw (side grasps) and carry home, the object's own points no obstacle (it travels with
  // the hand).
  if (!out.motion.lift.waypoints.empty()) {
    const TargetIgnored ignore(scene, true);
    Eigen::VectorXd carry_from = out.motion.lift.waypoints.back();
    Eigen::Vector3d back = -out.graspPose.linear().col(2);
    back.z() = 0.0;
    if (out.geometry.type == grasp::GraspType::Side && back.norm() > 0.5 && options_.withdrawDistance > 0.0) {
      Eigen::Isometry3d withdrawn = model_->forwardKinematics(carry_from);
      withdrawn.translation() += options_.withdrawDistance * back.normalized();
      const auto line = planner.planCartesianLine(carry_from, withdrawn, "the withdrawal");
      if (line && planner.checkPathFine(line.value()).empty()) {
        out.withdraw = timed(line.value());
        carry_from = line->waypoints.back();
      }
    }
    if (home.size() == start.size()) {
      const auto carry = planner.planToConfiguration(carry_from, home);
      if (carry && planner.checkPathFine(carry.value()).empty()) out.carry = timed(carry.value());
    }
  }
  out.held = grasp::HeldObject::fromProposal(out.geometry);
  out.held.tcpOrientation = camera_from_base.linear() * out.graspPose.linear();
  return out;
}

PlanOutcome<PlannedPlace> TaskPlanner::planPlace(const CameraCloud& cloud, grasp::Pixel pixel,
                                                 const Eigen::Isometry3d& base_from_camera,
                                                 const grasp::HeldObject& held,
                                                 const Eigen::VectorXd& start,
                                                 const Eigen::VectorXd& home, double opening) {
  const Eigen::Isometry3d camera_from_base = base_from_camera.inverse();
  const Eigen::Vector3d gravity_camera = camera_from_base.linear() * -Eigen::Vector3d::UnitZ();
  const auto geometry = place_geometry_.planPlace(cloud.cloud, pixel, gravity_camera, held);
  if (!geometry) return noGrasp(geometry.rejection().reason);

  PlannedPlace out;
  out.geometry = geometry.value();
  out.start = start;
  out.releaseOpening = std::min(std::max(opening, 0.0), options_.aperture);
  Rig& rig = rigFor(out.releaseOpening);
  motion::CollisionScene& scene = rig.scene;
  motion::MotionPlanner& planner = rig.planner;
  motion::InverseKinematics& ik = rig.ik;
  const Eigen::Isometry3d release = base_from_camera * out.geometry.tcpPose;
  const Eigen::Vector3d pre_place = base_from_camera * out.geometry.prePlacePoint;
  const Eigen::Vector3d retreat_point = base_from_camera * out.geometry.retreatPoint;
  const Eigen::Vector3d target = base_from_camera * out.geometry.targetPoint;
  out.lowerDistance = (release.translation() - pre_place).norm();
  if (out.lowerDistance > 1e-6) out.lowerDirection = (release.translation() - pre_place).normalized();

  // The support around the target is no obstacle while the held object goes down onto it.
  std::vector<std::uint8_t> area(cloud.cloud.points.size(), 0);
  for (std::size_t i = 0; i < cloud.cloud.points.size(); ++i) {
    const Eigen::Vector3f& p = cloud.cloud.points[i];
    if (!p.allFinite()) continue;
    const Eigen::Vector3d q = base_from_camera * p.cast<double>();
    if ((q - target).head<2>().norm() <= options_.placeAreaRadius && q.z() > target.z() - 0.02) {
      area[i] = 1;
    }
  }
  const motion::EnvironmentCloud env = environment(cloud, base_from_camera, start, &area);
  scene.setTargetIgnored(false);
  scene.setEnvironmentCloud(env, release.translation());
  motion::CollisionReport report;
  if (scene.inCollision(start, &report)) {
    return noPath("the arm's current configuration is in collision (" + report.describe() + ")");
  }

  // Alternatives turn the hand and the object it holds about the vertical through the TCP only,
  // so the object stays upright (a turn about the tool axis would roll a side-grasped object over):
  // top grasps the other way round, side grasps a heading 30° either side.
  const std::vector<Eigen::Isometry3d> releases = releaseCandidates(release, held.type);
  if (planner_params_.seed != 0) ik.reseed(planner_params_.seed);
  comms::Rejection last = noPath("the pre-place pose is out of the arm's reach");
  bool any_ik = false;
  for (const auto& pose : releases) {
    Eigen::Isometry3d pre = pose;
    pre.translation() = pre_place;
    const auto goals = ik.solveAll(pre, start, kPlaceGoalCandidates);
    any_ik = any_ik || !goals.empty();
    for (const auto& goal : goals) {
      if (scene.inCollision(goal, &report)) {
        last = noPath("the pre-place configuration collides (" + report.describe() + ")");
        continue;
      }
      motion::JointPath lower, retreat;
      {
        const TargetIgnored ignore(scene, true);
        auto l = planner.planCartesianLine(goal, pose, "the lowering");
        if (!l) {
          last = noPath(l.rejection().reason);
          continue;
        }
        Eigen::Isometry3d away = pose;
        away.translation() = pose.translation() + (retreat_point - release.translation()).norm() *
                                                      -pose.linear().col(2);
        auto r = planner.planCartesianLine(l->waypoints.back(), away, "the retreat");
        if (!r) {
          last = noPath(r.rejection().reason);
          continue;
        }
        const std::string bad_l = planner.checkPathFine(l.value(), &report);
        const std::string bad_r = bad_l.empty() ? planner.checkPathFine(r.value(), &report) : "";
        if (!bad_l.empty() || !bad_r.empty()) {
          last = noPath("fine re-check of the lowering / retreat failed (" + report.describe() + ")");
          continue;
        }
        lower = l.value();
        retreat = r.value();
      }
      auto transit = planner.planToConfiguration(start, goal);
      if (!transit) {
        last = noPath(transit.rejection().reason);
        continue;
      }
      const std::string bad = planner.checkPathFine(transit.value(), &report);
      if (!bad.empty()) {
        last = noPath("fine re-check of the move to the pre-place pose failed (" + report.describe() + ")");
        continue;
      }
      out.releasePose = pose;
      out.transit = timed(transit.value());
      out.lower = timed(lower);
      out.retreat = timed(retreat);
      if (home.size() == start.size()) {
        const auto back = planner.planToConfiguration(retreat.waypoints.back(), home);
        if (back && planner.checkPathFine(back.value()).empty()) out.home = timed(back.value());
      }
      return out;
    }
  }
  if (!any_ik) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "the place target is out of the arm's reach (pre-place point %.2f m from the base)",
                  pre_place.norm());
    return noPath(text);
  }
  return last;
}

}  // namespace pats::executor
