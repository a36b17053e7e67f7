#include "pats/motion/motion_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace pats::motion {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

constexpr double kCentimetresPerMetre = 100.0;

std::string centimetres(double m) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f cm", m * kCentimetresPerMetre);
  return text;
}

// OMPL reseeding logs an error once sampling has started; the reseed still takes effect, so
// silence the message for that call.
void reseedOmpl(std::uint32_t seed) {
  const auto level = ompl::msg::getLogLevel();
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(seed);
  ompl::msg::setLogLevel(level);
}

}  // namespace

GoalSearch collisionFreeGoals(InverseKinematics& ik, CollisionScene& scene, const Eigen::Isometry3d& pose,
                              const Eigen::VectorXd& seed, std::size_t maxGoals) {
  GoalSearch out;
  CollisionReport report;
  out.goals = ik.solveAll(pose, seed, maxGoals, [&](const Eigen::VectorXd& q) {
    out.anyIk = true;
    if (!scene.inCollision(q, &report)) return true;
    if (out.firstCollision.empty()) out.firstCollision = report.describe();
    return false;
  });
  return out;
}

MotionPlanner::MotionPlanner(CollisionScene& scene, PlannerParams params)
    : scene_(scene),
      model_(scene.sharedModel()),
      params_(params),
      ik_(scene.sharedModel(), params.ik) {
  if (ompl::msg::getLogLevel() < ompl::msg::LOG_WARN) ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
}

MotionPlanner::~MotionPlanner() = default;

std::string MotionPlanner::checkPathFine(const JointPath& path, CollisionReport* report) {
  std::size_t checked = 0;
  std::size_t total = 1;
  for (std::size_t i = 1; i < path.waypoints.size(); ++i) {
    const double span = (path.waypoints[i] - path.waypoints[i - 1]).lpNorm<Eigen::Infinity>();
    total += static_cast<std::size_t>(std::max(1.0, std::ceil(span / params_.fineCheckStep)));
  }
  auto bad = [&](const Eigen::VectorXd& q) {
    if (!model_->withinLimits(q, 1e-6)) {
      if (report) *report = {true, "joint limits", "path"};
      return true;
    }
    return scene_.inCollision(q, report);
  };
  if (path.waypoints.empty()) return "";
  if (bad(path.waypoints.front())) return "0/" + std::to_string(total);
  for (std::size_t i = 1; i < path.waypoints.size(); ++i) {
    const Eigen::VectorXd& a = path.waypoints[i - 1];
    const Eigen::VectorXd& b = path.waypoints[i];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).lpNorm<Eigen::Infinity>() / params_.fineCheckStep)));
    for (int k = 1; k <= steps; ++k) {
      ++checked;
      if (bad(a + (b - a) * (static_cast<double>(k) / steps)))
        return std::to_string(checked) + "/" + std::to_string(total);
    }
  }
  return "";
}

Outcome<JointPath> MotionPlanner::planToConfiguration(const Eigen::VectorXd& start, const Eigen::VectorXd& goal) {
  const int dof = model_->dof();
  if (start.size() != dof || goal.size() != dof)
    return reject(RejectionCode::InvalidInput, "joint vectors must have " + std::to_string(dof) + " entries");
  if (!model_->withinLimits(start, 1e-6))
    return reject(RejectionCode::OutOfLimits, "the start configuration is outside the joint limits");
  if (!model_->withinLimits(goal, 1e-6))
    return reject(RejectionCode::OutOfLimits, "the goal configuration is outside the joint limits");
  CollisionReport report;
  if (scene_.inCollision(start, &report))
    return reject(RejectionCode::StartInCollision, "the start configuration is in collision (" + report.describe() + ")");
  if (scene_.inCollision(goal, &report))
    return reject(RejectionCode::GoalInCollision, "the goal configuration is in collision (" + report.describe() + ")");

  if (params_.seed != 0) reseedOmpl(params_.seed);
  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(dof));
  ob::RealVectorBounds bounds(static_cast<unsigned>(dof));
  for (int i = 0; i < dof; ++i) {
    bounds.setLow(static_cast<unsigned>(i), model_->limits()[static_cast<std::size_t>(i)].lower);
    bounds.setHigh(static_cast<unsigned>(i), model_->limits()[static_cast<std::size_t>(i)].upper);
  }
  space->setBounds(bounds);
  og::SimpleSetup setup(space);
  auto toEigen = [dof](const ob::State* s) {
    const auto* values = s->as<ob::RealVectorStateSpace::StateType>()->values;
    return Eigen::Map<const Eigen::VectorXd>(values, dof).eval();
  };
  setup.setStateValidityChecker([&](const ob::State* s) { return !scene_.inCollision(toEigen(s)); });
  // Motion validation step: coarseCheckStep in the ∞-norm is at most this fraction of the extent.
  setup.getSpaceInformation()->setStateValidityCheckingResolution(params_.coarseCheckStep / space->getMaximumExtent());
  setup.setPlanner(std::make_shared<og::RRTConnect>(setup.getSpaceInformation()));
  ob::ScopedState<> from(space), to(space);
  for (int i = 0; i < dof; ++i) {
    from[static_cast<unsigned>(i)] = start[i];
    to[static_cast<unsigned>(i)] = goal[i];
  }
  setup.setStartAndGoalStates(from, to);
  setup.setup();
  bool solved = false;
  for (int attempt = 0; attempt < params_.planningAttempts && !solved; ++attempt) {
    if (attempt > 0) setup.clear();
    solved = setup.solve(params_.planningTime) == ob::PlannerStatus::EXACT_SOLUTION;
  }
  if (!solved) {
    char text[128];
    std::snprintf(text, sizeof text, "no collision-free joint-space path found in %.1f s",
                  params_.planningTime * params_.planningAttempts);
    return reject(RejectionCode::PlanningFailed, text);
  }
  og::PathGeometric& path = setup.getSolutionPath();
  og::PathSimplifier simplifier(setup.getSpaceInformation());
  simplifier.reduceVertices(path);
  simplifier.shortcutPath(path, static_cast<unsigned>(params_.shortcutSteps));
  if (params_.smoothingSteps > 0) simplifier.smoothBSpline(path, static_cast<unsigned>(params_.smoothingSteps));
  JointPath result;
  for (const ob::State* s : path.getStates()) result.waypoints.push_back(toEigen(s));
  // OMPL keeps the exact endpoints; make that explicit against numeric drift.
  result.waypoints.front() = start;
  result.waypoints.back() = goal;
  return result;
}

Outcome<JointPath> MotionPlanner::planCartesianLine(const Eigen::VectorXd& start, const Eigen::Isometry3d& to,
                                                    const std::string& what) {
  const Eigen::Isometry3d from = model_->forwardKinematics(start);
  const double distance = (to.translation() - from.translation()).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(distance / params_.cartesianStep)));
  const Eigen::Quaterniond qa(from.linear()), qb(to.linear());
  JointPath path;
  path.waypoints.push_back(start);
  CollisionReport report;
  for (int k = 1; k <= steps; ++k) {
    const double s = static_cast<double>(k) / steps;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = qa.slerp(s, qb).toRotationMatrix();
    pose.translation() = from.translation() + s * (to.translation() - from.translation());
    const std::string where = " at " + centimetres(s * distance) + " of " + centimetres(distance);
    auto q = ik_.solveNear(pose, path.waypoints.back());
    if (!q) return reject(RejectionCode::CartesianBlocked, what + " leaves the arm's reach" + where);
    if ((q.value() - path.waypoints.back()).lpNorm<Eigen::Infinity>() > params_.cartesianMaxJointStep)
      return reject(RejectionCode::CartesianBlocked, what + " needs a joint flip" + where);
    if (scene_.inCollision(q.value(), &report))
      return reject(RejectionCode::CartesianBlocked, what + " is blocked" + where + " (" + report.describe() + ")");
    path.waypoints.push_back(q.value());
  }
  return path;
}

Outcome<GraspMotionPlan> MotionPlanner::planGrasp(const GraspMotionRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  const int dof = model_->dof();
  if (request.start.size() != dof || !request.start.allFinite())
    return reject(RejectionCode::InvalidInput, "the start configuration must have " + std::to_string(dof) + " finite entries");
  if (!request.graspPose.matrix().allFinite() || !request.liftDirection.allFinite())
    return reject(RejectionCode::InvalidInput, "the grasp pose is not finite");
  if (!model_->withinLimits(request.start, 1e-6))
    return reject(RejectionCode::OutOfLimits, "the arm's start configuration is outside its joint limits");
  CollisionReport report;
  if (scene_.inCollision(request.start, &report))
    return reject(RejectionCode::StartInCollision, "the arm's start configuration is in collision (" + report.describe() + ")");
  if (params_.seed != 0) ik_.reseed(params_.seed);

  std::vector<Eigen::Isometry3d> grasps;
  const auto consider = [&](const Eigen::Isometry3d& pose) {
    if (!pose.matrix().allFinite()) return;
    grasps.push_back(pose);
    if (request.allowFlippedYaw) grasps.push_back(pose * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  };
  consider(request.graspPose);
  for (const Eigen::Isometry3d& pose : request.alternativeGrasps) consider(pose);

  GraspMotionPlan plan;
  Rejection last = reject(RejectionCode::Unreachable, "");
  bool anyIk = false;
  for (const auto& grasp : grasps) {
    const Eigen::Isometry3d preGrasp = grasp * Eigen::Translation3d(0.0, 0.0, -request.approachDistance);
    const GoalSearch search = collisionFreeGoals(ik_, scene_, preGrasp, request.start, params_.goalCandidates);
    anyIk = anyIk || search.anyIk;
    if (!search.firstCollision.empty())
      last = reject(RejectionCode::GoalInCollision, "the pre-grasp configuration collides (" + search.firstCollision + ")");
    const std::vector<Eigen::VectorXd>& goals = search.goals;
    for (const auto& goal : goals) {
      ++plan.goalsTried;
      auto approach = planCartesianLine(goal, grasp, "the approach");
      if (!approach) {
        last = approach.rejection();
        continue;
      }
      // The lift carries the object: its own points are no obstacle then, the object itself is.
      const bool wasIgnored = scene_.targetIgnored();
      const std::optional<HeldBox> wasHeld = scene_.heldBox();
      scene_.setTargetIgnored(true);
      scene_.setHeldBox(HeldBox{grasp.inverse() * request.objectPose, request.objectHalfExtents});
      Outcome<JointPath> lift = reject(RejectionCode::PathInvalid, "no lift");
      const double full = request.liftDistance;
      const double shortest = std::clamp(request.minLiftDistance, 0.0, full);
      for (const double distance : {full, 0.5 * (full + shortest), shortest}) {
        Eigen::Isometry3d lifted = grasp;
        lifted.translation() += distance * request.liftDirection.normalized();
        lift = planCartesianLine(approach->waypoints.back(), lifted, "the lift");
        const std::string liftCheck = lift ? checkPathFine(lift.value(), &report) : std::string();
        if (lift && !liftCheck.empty())
          lift = reject(RejectionCode::PathInvalid, "fine re-check of the lift failed at state " + liftCheck + " (" + report.describe() + ")");
        if (lift || distance <= shortest) break;
      }
      scene_.setTargetIgnored(wasIgnored);
      scene_.setHeldBox(wasHeld);
      if (!lift) {
        last = lift.rejection();
        continue;
      }
      auto transit = planToConfiguration(request.start, goal);
      if (!transit) {
        last = transit.rejection();
        continue;
      }
      bool fine = true;
      for (const JointPath* p : {&transit.value(), &approach.value()}) {
        const std::string bad = checkPathFine(*p, &report);
        if (!bad.empty()) {
          last = reject(RejectionCode::PathInvalid, "fine re-check failed at state " + bad + " (" + report.describe() + ")");
          fine = false;
          break;
        }
      }
      if (!fine) continue;
      plan.transit = transit.value();
      plan.approach = approach.value();
      plan.lift = lift.value();
      plan.graspPose = grasp;
      plan.transitTrajectory = timeParameterize(plan.transit, model_->limits(), params_.timing);
      plan.approachTrajectory = timeParameterize(plan.approach, model_->limits(), params_.timing);
      plan.liftTrajectory = timeParameterize(plan.lift, model_->limits(), params_.timing);
      plan.planningSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return plan;
    }
  }
  if (!anyIk) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "pre-grasp pose unreachable: no inverse-kinematics solution within the joint limits "
                  "(TCP target %.2f m from the arm's base)",
                  request.graspPose.translation().norm());
    return reject(RejectionCode::Unreachable, text);
  }
  return last;  // why the last candidate failed (or that every pre-grasp configuration collides)
}

}  // namespace pats::motion
