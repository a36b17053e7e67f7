#include "pats/executor/task_planner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>


namespace pats::executor {

namespace {

constexpr std::size_t kPlaceGoalCandidates = 6;

Rejection noGrasp(std::string reason) {
  return Rejection{RejectCode::kNoGrasp, std::move(reason)};
}
Rejection noPath(std::string reason) {
  return Rejection{RejectCode::kNoPath, std::move(reason)};
}

// Sets one of the scene's settings for a scope and restores its previous value when leaving it.
template <typename Value>
class ScopedSceneSetting {
 public:
  using Getter = Value (*)(const motion::CollisionScene&);
  using Setter = void (*)(motion::CollisionScene&, Value);
  ScopedSceneSetting(motion::CollisionScene& scene, Value value, Getter get, Setter set)
      : scene_(scene), was_(get(scene)), set_(set) {
    set_(scene_, std::move(value));
  }
  ~ScopedSceneSetting() { set_(scene_, std::move(was_)); }
  ScopedSceneSetting(const ScopedSceneSetting&) = delete;
  ScopedSceneSetting& operator=(const ScopedSceneSetting&) = delete;

 private:
  motion::CollisionScene& scene_;
  Value was_;
  Setter set_;
};

// The scene's "target ignored" switch for a scope (the lift carries the object away from its points).
struct TargetIgnored : ScopedSceneSetting<bool> {
  TargetIgnored(motion::CollisionScene& scene, bool ignored)
      : ScopedSceneSetting(
            scene, ignored, [](const motion::CollisionScene& s) { return s.targetIgnored(); },
            [](motion::CollisionScene& s, bool v) { s.setTargetIgnored(v); }) {}
};

// The scene's held box for a scope.
struct HeldBoxSet : ScopedSceneSetting<std::optional<motion::HeldBox>> {
  HeldBoxSet(motion::CollisionScene& scene, std::optional<motion::HeldBox> box)
      : ScopedSceneSetting(
            scene, std::move(box), [](const motion::CollisionScene& s) { return s.heldBox(); },
            [](motion::CollisionScene& s, std::optional<motion::HeldBox> v) { s.setHeldBox(std::move(v)); }) {}
};

// OMPL's paths are checked at the planner's resolution; a path that then fails the fine re-check
// is planned again, up to this many times.
constexpr int kPathAttempts = 3;

// start → goal, collision-free at the fine resolution too; `what` names it in the rejection.
motion::Outcome<motion::JointPath> checkedPath(motion::MotionPlanner& planner, const Eigen::VectorXd& start,
                                               const Eigen::VectorXd& goal, const std::string& what) {
  motion::Outcome<motion::JointPath> path = motion::reject(motion::RejectionCode::PlanningFailed, "not planned");
  for (int attempt = 0; attempt < kPathAttempts; ++attempt) {
    path = planner.planToConfiguration(start, goal);
    if (!path) return path;
    motion::CollisionReport report;
    if (planner.checkPathFine(path.value(), &report).empty()) return path;
    path = motion::reject(motion::RejectionCode::PathInvalid,
                             "fine re-check of " + what + " failed (" + report.describe() + ")");
  }
  return path;
}

// rad: a measured start this little past a joint limit (a stop under load, sensor noise) is
// planned from the limit itself; farther out it is refused as outside the limits.
constexpr double kStartLimitSlack = 0.01;

Eigen::VectorXd slightlyClamped(const motion::ArmModel& model, const Eigen::VectorXd& q) {
  if (q.size() != model.dof() || !q.allFinite() || model.withinLimits(q)) return q;
  const Eigen::VectorXd clamped = model.clampToLimits(q);
  return (clamped - q).lpNorm<Eigen::Infinity>() <= kStartLimitSlack ? clamped : q;
}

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
  std::vector<double> yaws = type == grasp::GraspType::Top
                                 ? std::vector<double>{0.0, M_PI}
                                 : std::vector<double>{0.0, kSideHeadingStep, -kSideHeadingStep};
  if (type == grasp::GraspType::Side) {
    // First the hand pointing away from the base over the target, so the wrist and forearm pass
    // over the free space between the base and the target, not over objects set down earlier
    // beside it; then that ±30°; then the grasp's own heading and ±30°.
    const Eigen::Vector2d approach = release.linear().col(2).head<2>();
    const Eigen::Vector2d outward = release.translation().head<2>();
    if (approach.norm() > 0.3 && outward.norm() > 0.05) {
      const double radial = std::atan2(approach.x() * outward.y() - approach.y() * outward.x(), approach.dot(outward));
      std::vector<double> first{radial, radial + kSideHeadingStep, radial - kSideHeadingStep};
      for (const double yaw : yaws) {
        const bool near = std::any_of(first.begin(), first.end(), [&](double f) {
          return std::abs(std::remainder(f - yaw, 2.0 * M_PI)) < 0.5 * kSideHeadingStep;
        });
        if (!near) first.push_back(yaw);
      }
      yaws = first;
    }
  }
  std::vector<Eigen::Isometry3d> out;
  for (const double yaw : yaws) {
    Eigen::Isometry3d pose = release;
    pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * release.linear();
    out.push_back(pose);
  }
  return out;
}

std::optional<double> occluderAboveTop(const CameraCloud& cloud, const std::vector<std::uint8_t>& mask,
                                       const Eigen::Isometry3d& base_from_camera) {
  constexpr int kLook = 3;             // px above the topmost mask pixel
  constexpr double kNearer = 0.03;     // m nearer the camera than the object's top point
  const grasp::OrganizedCloud& c = cloud.cloud;
  if (c.width <= 0 || c.height <= 0 || mask.size() != c.points.size()) return std::nullopt;
  int columns = 0;
  std::vector<double> heights;  // base z of the occluding points
  for (int u = 0; u < c.width; ++u) {
    int top = -1;
    for (int v = 0; v < c.height && top < 0; ++v) {
      if (mask[c.index(u, v)] != 0 && c.points[c.index(u, v)].allFinite()) top = v;
    }
    if (top < 0) continue;
    ++columns;
    const float depth = c.points[c.index(u, top)].z();
    for (int v = top - 1; v >= std::max(0, top - kLook); --v) {
      const Eigen::Vector3f& p = c.points[c.index(u, v)];
      if (mask[c.index(u, v)] != 0 || !p.allFinite()) continue;
      if (p.z() < depth - kNearer) heights.push_back((base_from_camera * p.cast<double>()).z());
      break;
    }
  }
  // A third of the top edge must be hidden (a round object's rim columns show what lies behind it);
  // fewer are the rim of what stands in front.
  if (columns == 0 || 3 * static_cast<int>(heights.size()) < columns) return std::nullopt;
  std::nth_element(heights.begin(), heights.begin() + static_cast<std::ptrdiff_t>(heights.size() / 2), heights.end());
  return heights[heights.size() / 2];
}

std::pair<Eigen::Isometry3d, Eigen::Vector3d> objectBox(const CameraCloud& cloud, const std::vector<std::uint8_t>& mask,
                                                        const Eigen::Isometry3d& base_from_camera,
                                                        const Eigen::Vector3d& grasp_point,
                                                        const Eigen::Vector3d& approach, double min_depth,
                                                        double margin, double bottom_clearance,
                                                        double hidden_top_reserve, double radius) {
  Eigen::Vector3d x(approach.x(), approach.y(), 0.0);
  if (x.norm() < 0.3) x = Eigen::Vector3d::UnitX();  // vertical approach: any horizontal axis
  x.normalize();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d axes;
  axes << x, z.cross(x), z;
  std::array<std::vector<double>, 3> along;
  const std::size_t n = std::min(mask.size(), cloud.cloud.points.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (mask[i] == 0) continue;
    const Eigen::Vector3f& p = cloud.cloud.points[i];
    if (!p.allFinite()) continue;
    const Eigen::Vector3d q = base_from_camera * p.cast<double>();
    if ((q - grasp_point).norm() > radius) continue;
    const Eigen::Vector3d local = axes.transpose() * q;
    for (int k = 0; k < 3; ++k) along[static_cast<std::size_t>(k)].push_back(local[k]);
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  const std::size_t count = along[0].size();
  if (count < 10) return {pose, Eigen::Vector3d::Zero()};
  // Robust extents: a selection's rim may hold a few pixels of what lies behind the object.
  constexpr double kTail = 0.02;
  Eigen::Vector3d lo, hi;
  for (int k = 0; k < 3; ++k) {
    auto& v = along[static_cast<std::size_t>(k)];
    const auto at = [&](double f) {
      const auto index = static_cast<std::ptrdiff_t>(std::lround(f * static_cast<double>(v.size() - 1)));
      std::nth_element(v.begin(), v.begin() + index, v.end());
      return v[static_cast<std::size_t>(index)];
    };
    lo[k] = at(kTail);
    hi[k] = at(1.0 - kTail);
  }
  hi.x() = std::max(hi.x(), lo.x() + min_depth);
  if (const auto occluder = occluderAboveTop(cloud, mask, base_from_camera)) {
    // The top is hidden behind something nearer the camera (a shelf board's front edge): the
    // object may reach up to it. Grow the box up to `hidden_top_reserve` below it, the room the
    // shortest lift needs.
    hi.z() = std::max(hi.z(), *occluder - hidden_top_reserve - margin);
  }
  lo.head<2>() -= Eigen::Vector2d::Constant(margin);
  hi += Eigen::Vector3d::Constant(margin);
  lo.z() += bottom_clearance;
  if (hi.z() - lo.z() < 0.01) lo.z() = hi.z() - 0.01;
  pose.linear() = axes;
  pose.translation() = axes * (0.5 * (lo + hi));
  return {pose, 0.5 * (hi - lo)};
}

std::vector<Eigen::Isometry3d> tiltedDown(const Eigen::Isometry3d& grasp, const std::vector<double>& tilts) {
  std::vector<Eigen::Isometry3d> out;
  for (const double tilt : tilts) {
    // Of the two turns about the closing axis (TCP y) the one whose approach points further down.
    const Eigen::Isometry3d a = grasp * Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY());
    const Eigen::Isometry3d b = grasp * Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitY());
    out.push_back(a.linear().col(2).z() <= b.linear().col(2).z() ? a : b);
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
  Rig& rig = *rigs_.emplace(key, std::make_unique<Rig>(model, planner_params_)).first->second;
  const Eigen::Vector3d mount = options_.mountSize;
  if (mount.allFinite() && mount.z() > 0.0) {
    constexpr double kFloorExtent = 6.0;    // m, square
    constexpr double kFloorThickness = 0.1; // m
    if (mount.x() > 0.0 && mount.y() > 0.0) {
      rig.scene.addBox(mount, Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, -0.5 * mount.z())));
    }
    rig.scene.addBox(Eigen::Vector3d(kFloorExtent, kFloorExtent, kFloorThickness),
                     Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, -mount.z() - 0.5 * kFloorThickness)));
  }
  return rig;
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
                                                 const Eigen::VectorXd& measured_start,
                                                 const Eigen::VectorXd& home) {
  const Eigen::VectorXd start = slightlyClamped(*model_, measured_start);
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
  motion::EnvironmentCloud env = environment(cloud, base_from_camera, start, &mask.data);
  const Eigen::Isometry3d grasp_in_base = base_from_camera * out.geometry.tcpPose;
  // The object as a box: every point inside it is the object, whether or not the selection's
  // mask reaches that far (its rim), so the box does not collide with its own edge when lifted.
  const auto [object_pose, object_half] =
      objectBox(cloud, mask.data, base_from_camera, grasp_in_base.translation(), grasp_in_base.linear().col(2),
                out.geometry.width, options_.heldBoxMargin, options_.heldBoxBottomClearance,
                options_.heldBoxHiddenTopReserve);
  if ((object_half.array() > 0.0).all()) {
    const Eigen::Isometry3d box_from_base = object_pose.inverse();
    for (std::size_t i = 0; i < env.points.size(); ++i) {
      if (((box_from_base * env.points[i]).cwiseAbs() - object_half).maxCoeff() <= 0.0) env.target[i] = true;
    }
  }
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
  if (out.geometry.type == grasp::GraspType::Side) {
    request.alternativeGrasps = tiltedDown(grasp_in_base, options_.sideGraspTilts);
  }
  request.objectPose = object_pose;
  request.objectHalfExtents = object_half;
  auto motion = planner.planGrasp(request);
  if (!motion) return noPath(motion.rejection().reason);
  out.motion = std::move(motion.value());
  out.graspPose = out.motion.graspPose;

  // Withdraw (side grasps) and carry home, the object's own points no obstacle (it travels with
  // the hand).
  const motion::HeldBox held_box{out.graspPose.inverse() * request.objectPose, request.objectHalfExtents};
  if (!out.motion.lift.waypoints.empty()) {
    const TargetIgnored ignore(scene, true);
    const HeldBoxSet carried(scene, held_box);
    Eigen::VectorXd carry_from = out.motion.lift.waypoints.back();
    Eigen::Vector3d back = -out.graspPose.linear().col(2);
    back.z() = 0.0;
    if (out.geometry.type == grasp::GraspType::Side && back.norm() > 0.5 && options_.withdrawDistance > 0.0) {
      // The whole way out of the shelf when the line is free, else part of it.
      for (const double distance : {options_.withdrawDistance, 0.6 * options_.withdrawDistance}) {
        Eigen::Isometry3d withdrawn = model_->forwardKinematics(carry_from);
        withdrawn.translation() += distance * back.normalized();
        const auto line = planner.planCartesianLine(carry_from, withdrawn, "the withdrawal");
        if (line && planner.checkPathFine(line.value()).empty()) {
          out.withdraw = timed(line.value());
          carry_from = line->waypoints.back();
          break;
        }
      }
    }
    if (home.size() == start.size()) {
      const auto carry = checkedPath(planner, carry_from, home, "the carry home");
      if (carry) out.carry = timed(carry.value());
    }
  }
  out.held = grasp::HeldObject::fromProposal(out.geometry);
  out.held.tcpOrientation = camera_from_base.linear() * out.graspPose.linear();
  out.held.tcpFromBox = held_box.tcpFromBox;
  out.held.boxHalfExtents = held_box.halfExtents;
  return out;
}

PlanOutcome<PlannedPlace> TaskPlanner::planPlace(const CameraCloud& cloud, grasp::Pixel pixel,
                                                 const Eigen::Isometry3d& base_from_camera,
                                                 const grasp::HeldObject& held,
                                                 const Eigen::VectorXd& measured_start,
                                                 const Eigen::VectorXd& home, double opening) {
  const Eigen::VectorXd start = slightlyClamped(*model_, measured_start);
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
  // The object travels in the hand down to the release; once let go it is no obstacle of the
  // retreat (it stands where the hand leaves it).
  HeldBoxSet carried(scene, motion::HeldBox{held.tcpFromBox, held.boxHalfExtents});
  if (scene.heldBox() && scene.inCollision(start, &report) && report.first == "held object") {
    scene.setHeldBox(std::nullopt);  // a box that does not fit where the object is cannot be right
  }
  if (scene.inCollision(start, &report)) {
    return noPath("the arm's current configuration is in collision (" + report.describe() + ")");
  }
  const std::optional<motion::HeldBox> held_box = scene.heldBox();

  // Alternatives turn the hand and the object it holds about the vertical through the TCP only,
  // so the object stays upright (a turn about the tool axis would roll a side-grasped object over):
  // top grasps the other way round, side grasps a heading 30° either side.
  const std::vector<Eigen::Isometry3d> releases = releaseCandidates(release, held.type);
  if (planner_params_.seed != 0) ik.reseed(planner_params_.seed);
  Rejection last = noPath("the pre-place pose is out of the arm's reach");
  bool any_ik = false;
  for (const auto& pose : releases) {
    Eigen::Isometry3d pre = pose;
    pre.translation() = pre_place;
    // Only collision-free pre-place configurations count: among objects already set down the
    // first solutions of a pose often put the elbow or forearm into one of them.
    const motion::GoalSearch search = motion::collisionFreeGoals(ik, scene, pre, start, kPlaceGoalCandidates);
    any_ik = any_ik || search.anyIk;
    if (!search.firstCollision.empty()) last = noPath("the pre-place configuration collides (" + search.firstCollision + ")");
    const std::vector<Eigen::VectorXd>& goals = search.goals;
    for (const auto& goal : goals) {
      motion::JointPath lower, retreat;
      {
        const TargetIgnored ignore(scene, true);
        auto l = planner.planCartesianLine(goal, pose, "the lowering");
        if (!l) {
          last = noPath(l.rejection().reason);
          continue;
        }
        const std::string bad_l = planner.checkPathFine(l.value(), &report);
        Eigen::Isometry3d away = pose;
        away.translation() = pose.translation() + (retreat_point - release.translation()).norm() *
                                                      -pose.linear().col(2);
        const HeldBoxSet released(scene, std::nullopt);
        auto r = planner.planCartesianLine(l->waypoints.back(), away, "the retreat");
        if (!r) {
          last = noPath(r.rejection().reason);
          continue;
        }
        const std::string bad_r = bad_l.empty() ? planner.checkPathFine(r.value(), &report) : "";
        if (!bad_l.empty() || !bad_r.empty()) {
          last = noPath("fine re-check of the lowering / retreat failed (" + report.describe() + ")");
          continue;
        }
        lower = l.value();
        retreat = r.value();
      }
      auto transit = checkedPath(planner, start, goal, "the move to the pre-place pose");
      if (!transit) {
        last = noPath(transit.rejection().reason);
        continue;
      }
      out.releasePose = pose;
      out.transit = timed(transit.value());
      out.lower = timed(lower);
      out.retreat = timed(retreat);
      if (home.size() == start.size()) {
        // The object now stands where it was let go: an obstacle of the way home (the cloud saw
        // it in the hand, where it was filtered out).
        const HeldBoxSet released(scene, std::nullopt);
        constexpr const char* kPlaced = "the object just set down";
        if (held_box) {
          const Eigen::Isometry3d box_pose = pose * held_box->tcpFromBox;
          scene.addBox(2.0 * held_box->halfExtents, box_pose, kPlaced);
        }
        const auto back = checkedPath(planner, retreat.waypoints.back(), home, "the move home");
        scene.removeBoxes(kPlaced);
        if (back) out.home = timed(back.value());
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
