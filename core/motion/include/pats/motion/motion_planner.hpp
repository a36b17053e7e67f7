#pragma once
// Joint-space planning (OMPL RRTConnect + simplification), straight Cartesian segments,
// fine-resolution path checks, and the whole grasp motion: transit → approach → lift.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pats/motion/arm_model.hpp"
#include "pats/motion/collision_scene.hpp"
#include "pats/motion/inverse_kinematics.hpp"
#include "pats/motion/outcome.hpp"
#include "pats/motion/time_parameterization.hpp"

namespace pats::motion {

/// \brief Planner settings.
struct PlannerParams {
  double planningTime = 2.0;          ///< s per OMPL attempt
  int planningAttempts = 2;           ///< OMPL attempts per goal configuration
  /// Non-zero: reseeds OMPL's process-wide seed generator and the IK restarts before each request,
  /// so a request planned twice gives the same path (tests). 0: nondeterministic.
  std::uint32_t seed = 0;
  double coarseCheckStep = 0.02;      ///< rad, OMPL's motion-validation step (joint space)
  double fineCheckStep = 0.005;       ///< rad, re-check step of every returned path
  int shortcutSteps = 0;              ///< OMPL shortcut attempts (0: OMPL's default)
  int smoothingSteps = 3;             ///< B-spline smoothing passes after shortcutting
  double cartesianStep = 0.005;       ///< m, spacing of IK waypoints on straight segments
  double cartesianMaxJointStep = 0.1; ///< rad, larger jumps between Cartesian waypoints = not followable
  std::size_t goalCandidates = 6;     ///< distinct IK solutions of the pre-grasp tried
  IkParams ik;
  TimingParams timing;
};

/// \brief A grasp motion request, every pose in the `base` frame.
struct GraspMotionRequest {
  Eigen::VectorXd start;                      ///< current joint configuration
  Eigen::Isometry3d graspPose = Eigen::Isometry3d::Identity();  ///< TCP at the grasp; z = approach
  double approachDistance = 0.12;             ///< m, pre-grasp = graspPose − approachDistance·z
  Eigen::Vector3d liftDirection = Eigen::Vector3d::UnitZ();  ///< unit, usually against gravity
  double liftDistance = 0.10;                 ///< m, straight lift after closing the hand
  /// m: when the full lift is blocked (a board above a tall object), shorter lifts down to this
  /// are tried.
  double minLiftDistance = 0.03;
  /// The object to be grasped as a box (base frame at the grasp, centre pose and half extents
  /// in m; zero extents: not modelled). From the lift on it moves with the hand and is checked
  /// against the environment.
  Eigen::Isometry3d objectPose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d objectHalfExtents = Eigen::Vector3d::Zero();
  bool allowFlippedYaw = true;  ///< a parallel hand grasps the same with yaw + π: try both
  /// Further TCP poses at the grasp (base frame, z = approach), tried in order after
  /// `graspPose` fails (each with its yaw flip too when allowed); e.g. the same side grasp with
  /// the approach tilted about the closing axis, which reaches where the wrist cannot.
  std::vector<Eigen::Isometry3d> alternativeGrasps;
};

/// \brief The planned grasp motion: three paths, each timed from rest to rest.
struct GraspMotionPlan {
  JointPath transit;   ///< start → pre-grasp (OMPL)
  JointPath approach;  ///< pre-grasp → grasp (straight line of the TCP)
  JointPath lift;      ///< grasp → lifted (straight line)
  Trajectory transitTrajectory, approachTrajectory, liftTrajectory;
  Eigen::Isometry3d graspPose = Eigen::Isometry3d::Identity();  ///< as used (maybe yaw-flipped)
  double planningSeconds = 0.0;  ///< wall time of the whole request
  std::size_t goalsTried = 0;    ///< pre-grasp IK solutions tried
  [[nodiscard]] double duration() const {
    return transitTrajectory.duration() + approachTrajectory.duration() + liftTrajectory.duration();
  }
};

/// \brief What collisionFreeGoals found for one pose.
struct GoalSearch {
  std::vector<Eigen::VectorXd> goals;  ///< collision-free solutions, nearest the seed first
  bool anyIk = false;                  ///< some solution within the joint limits existed
  /// The first refused solution's collision ("panda_link5 vs shelf board", CollisionReport::describe),
  /// empty when none was refused.
  std::string firstCollision;
};

/// \brief Up to `maxGoals` distinct IK solutions of `pose` (base frame) that are free in `scene`
/// as it is set now: the restarts go on past colliding ones (the first solutions of a pose often
/// put the elbow into a shelf or a neighbour). Uses `ik`'s random sequence; same thread as both.
[[nodiscard]] GoalSearch collisionFreeGoals(InverseKinematics& ik, CollisionScene& scene, const Eigen::Isometry3d& pose,
                                            const Eigen::VectorXd& seed, std::size_t maxGoals);

/// \brief Plans for one arm in one CollisionScene. Not thread-safe (owns IK and uses the scene);
/// the scene must outlive the planner and must not be used elsewhere meanwhile.
class MotionPlanner {
 public:
  MotionPlanner(CollisionScene& scene, PlannerParams params = {});
  ~MotionPlanner();

  /// \brief Collision-free joint path start → goal (OMPL RRTConnect, shortcut + smoothed).
  [[nodiscard]] Outcome<JointPath> planToConfiguration(const Eigen::VectorXd& start, const Eigen::VectorXd& goal);

  /// \brief The TCP on a straight line (position lerp, orientation slerp) from FK(start) to `to`,
  /// IK waypoint by waypoint from `start`; each waypoint within limits, collision-free, and no
  /// joint jumping more than cartesianMaxJointStep.
  [[nodiscard]] Outcome<JointPath> planCartesianLine(const Eigen::VectorXd& start, const Eigen::Isometry3d& to,
                                                     const std::string& what);

  /// \brief The full grasp motion (ALGORITHMS.md §5.5): an IK solution of the pre-grasp from
  /// which the straight approach and the lift are free, then a joint-space path to it; every
  /// path re-checked at fine resolution and timed. Rejections say which step failed and why.
  [[nodiscard]] Outcome<GraspMotionPlan> planGrasp(const GraspMotionRequest& request);

  /// \brief First state along the path (interpolated at fineCheckStep) that is out of limits or
  /// in collision, as "index/total"; empty when the whole path is valid.
  [[nodiscard]] std::string checkPathFine(const JointPath& path, CollisionReport* report = nullptr);

  [[nodiscard]] const PlannerParams& params() const { return params_; }

 private:
  CollisionScene& scene_;
  std::shared_ptr<const ArmModel> model_;
  PlannerParams params_;
  InverseKinematics ik_;
};

}  // namespace pats::motion
