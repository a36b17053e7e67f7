#pragma once
/// \file
/// \brief Grasp and place planning in the robot base frame: geometry (pats::grasp, in the
/// camera frame) + collision scene from the same cloud + motion (pats::motion).
///
/// Frames: clouds in the camera optical frame, `base_from_camera` maps them to `base`; every
/// pose and path of the results is in `base` (grasp::HeldObject stays in the camera frame, as
/// the place geometry needs it). Units: metres, radians, seconds.
/// Threading: not thread-safe (owns one collision scene and planner); use it from the
/// executor's planning thread only. The model is shared read-only.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "arm_self_filter.hpp"
#include "camera_cloud.hpp"
#include "pats/common/outcome.hpp"
#include "pats/comms/request_validation.hpp"
#include "pats/grasp/grasp_planner.hpp"
#include "pats/grasp/place_planner.hpp"
#include "pats/motion/arm_model.hpp"
#include "pats/motion/collision_scene.hpp"
#include "pats/motion/motion_planner.hpp"

namespace pats::executor {

/// \brief A value or a Plan rejection (REJECT_* code and reason).
template <class T>
using PlanOutcome = BasicOutcome<T, comms::Rejection>;

/// \brief Planner settings.
struct TaskPlannerOptions {
  double speedLimitScale = 0.5;    ///< fraction of the joints' velocity / acceleration limits
  double liftDistance = 0.10;      ///< m, straight up after closing the hand
  /// m, after the lift of a side grasp: straight back out along the approach, level, the way the
  /// hand came in (known free space: a shelf's hidden parts are not in the cloud)
  double withdrawDistance = 0.15;
  double planningTime = 2.0;       ///< s per OMPL attempt
  std::uint32_t seed = 0;          ///< non-zero: deterministic planning (tests)
  double armFilterMargin = 0.03;   ///< m, cloud points this close to the arm's surface are the arm
  double handFilterRadius = 0.15;  ///< m, ... this close to the TCP are the hand (and what it holds)
  double placeAreaRadius = 0.08;   ///< m, support points this close to a place target are no
                                   ///< obstacle while lowering, releasing and retreating
  /// The hand is pre-shaped: it opens to the object's width plus this (m) before the approach,
  /// not to its full aperture, and the collision model's fingers stand at that opening (a
  /// fully open hand would touch neighbouring objects that the closing hand never reaches).
  double preshapeClearance = 0.02;
  /// m, target-object points this close to the grasp point are no obstacle on the approach
  /// (where the fingers touch it); the rest of the object is, until it is held.
  double targetContactRadius = motion::EnvironmentParams{}.targetContactRadius;
  double aperture = 0.08;          ///< m, the hand's widest opening
  /// The finger joint whose position is half the opening (Panda: panda_finger_joint1; the other
  /// finger mimics it); empty for a robot without one (the model's own finger positions are used).
  std::string fingerJoint = "panda_finger_joint1";
};

/// \brief A planned grasp: the geometry, the motion to execute, and what the place needs.
struct PlannedGrasp {
  grasp::GraspProposal geometry;  ///< camera frame
  Eigen::Isometry3d graspPose = Eigen::Isometry3d::Identity();  ///< TCP at the grasp (base)
  motion::GraspMotionPlan motion;  ///< transit, approach, lift (timed)
  double preshape = 0.08;          ///< m, hand opening for the approach (and the place's release)
  /// Lifted → withdrawn (side grasps; straight, level, against the approach); empty for a top
  /// grasp or when the straight line is blocked (the carry then starts at the lift's end).
  motion::Trajectory withdraw;
  /// Lifted / withdrawn → home (out of the camera's view of the scene); empty when none was found.
  motion::Trajectory carry;
  grasp::HeldObject held;  ///< camera frame
  Eigen::VectorXd start;   ///< configuration the plan starts from
};

/// \brief A planned place.
struct PlannedPlace {
  grasp::PlaceProposal geometry;  ///< camera frame
  Eigen::Isometry3d releasePose = Eigen::Isometry3d::Identity();  ///< TCP at release (base)
  Eigen::Vector3d lowerDirection = -Eigen::Vector3d::UnitZ();     ///< unit (base)
  double lowerDistance = 0.0;
  motion::Trajectory transit;  ///< start → pre-place
  motion::Trajectory lower;    ///< pre-place → release (straight)
  motion::Trajectory retreat;  ///< release → retreat point (straight, along the gripper axis)
  motion::Trajectory home;     ///< retreat point → home; empty when none was found
  double releaseOpening = 0.08;  ///< m, how far the hand opens to let go
  Eigen::VectorXd start;
};

/// \brief The release poses tried for a place, in `base` (z up), the first being `release`: the hand
/// and the object it holds turned about the vertical through the TCP only, so the object stands as
/// at the grasp (top grasps: also the other way round; side grasps: the heading ±30°).
std::vector<Eigen::Isometry3d> releaseCandidates(const Eigen::Isometry3d& release, grasp::GraspType type);

class TaskPlanner {
 public:
  TaskPlanner(std::shared_ptr<const motion::ArmModel> model, TaskPlannerOptions options);
  ~TaskPlanner();
  TaskPlanner(const TaskPlanner&) = delete;
  TaskPlanner& operator=(const TaskPlanner&) = delete;

  /// \brief The model's chain joint names (the order of every configuration here).
  const std::vector<std::string>& jointNames() const { return joint_names_; }
  const motion::ArmModel& model() const { return *model_; }
  /// \brief m, length of the straight final approach of a grasp.
  double approachDistance() const { return grasp_geometry_.params().approachDistance; }

  /// \brief Grasp of the object `mask` selects at `pixel`, from `start`; the carry returns
  /// to `home`. Rejections: REJECT_NO_GRASP (geometry), REJECT_NO_PATH (motion), with reasons.
  PlanOutcome<PlannedGrasp> planGrasp(const CameraCloud& cloud, const grasp::Mask& mask,
                                      grasp::Pixel pixel, const Eigen::Isometry3d& base_from_camera,
                                      const Eigen::VectorXd& start, const Eigen::VectorXd& home);

  /// \brief Place of `held` at the surface under `pixel`, from `start`, then home; the hand
  /// opens to `opening` (m) to release it (the grasp's preshape).
  PlanOutcome<PlannedPlace> planPlace(const CameraCloud& cloud, grasp::Pixel pixel,
                                      const Eigen::Isometry3d& base_from_camera,
                                      const grasp::HeldObject& held, const Eigen::VectorXd& start,
                                      const Eigen::VectorXd& home, double opening = 0.08);

  /// \brief The hand opening (m) used for an object `width` wide: width + preshapeClearance,
  /// rounded up to 5 mm, at most the aperture.
  double preshapeFor(double width) const;

 private:
  motion::EnvironmentCloud environment(const CameraCloud& cloud,
                                       const Eigen::Isometry3d& base_from_camera,
                                       const Eigen::VectorXd& start,
                                       const std::vector<std::uint8_t>* target_mask) const;
  motion::Trajectory timed(const motion::JointPath& path) const;

  // The arm with its fingers at one opening: model, collision scene, planner, IK.
  struct Rig;
  Rig& rigFor(double opening);

  std::shared_ptr<const motion::ArmModel> model_;
  TaskPlannerOptions options_;
  std::vector<std::string> joint_names_;
  ArmSelfFilter self_filter_;
  grasp::GraspPlanner grasp_geometry_;
  grasp::PlacePlanner place_geometry_;
  motion::PlannerParams planner_params_;
  std::map<int, std::unique_ptr<Rig>> rigs_;  ///< by opening in mm
};

}  // namespace pats::executor
