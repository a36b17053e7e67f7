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
};

/// \brief A planned grasp: the geometry, the motion to execute, and what the place needs.
struct PlannedGrasp {
  grasp::GraspProposal geometry;  ///< camera frame
  Eigen::Isometry3d graspPose = Eigen::Isometry3d::Identity();  ///< TCP at the grasp (base)
  motion::GraspMotionPlan motion;  ///< transit, approach, lift (timed)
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
  Eigen::VectorXd start;
};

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

  /// \brief Place of `held` at the surface under `pixel`, from `start`, then home.
  PlanOutcome<PlannedPlace> planPlace(const CameraCloud& cloud, grasp::Pixel pixel,
                                      const Eigen::Isometry3d& base_from_camera,
                                      const grasp::HeldObject& held, const Eigen::VectorXd& start,
                                      const Eigen::VectorXd& home);

 private:
  motion::EnvironmentCloud environment(const CameraCloud& cloud,
                                       const Eigen::Isometry3d& base_from_camera,
                                       const Eigen::VectorXd& start,
                                       const std::vector<std::uint8_t>* target_mask) const;
  motion::Trajectory timed(const motion::JointPath& path) const;

  std::shared_ptr<const motion::ArmModel> model_;
  TaskPlannerOptions options_;
  std::vector<std::string> joint_names_;
  ArmSelfFilter self_filter_;
  grasp::GraspPlanner grasp_geometry_;
  grasp::PlacePlanner place_geometry_;
  motion::CollisionScene scene_;
  motion::PlannerParams planner_params_;
  motion::MotionPlanner planner_;
  motion::InverseKinematics ik_;
};

}  // namespace pats::executor
