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
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pats/executor/arm_self_filter.hpp"
#include "pats/executor/camera_cloud.hpp"
#include "pats/common/outcome.hpp"
#include "pats/executor/vocabulary.hpp"
#include "pats/grasp/grasp_planner.hpp"
#include "pats/grasp/place_planner.hpp"
#include "pats/motion/arm_model.hpp"
#include "pats/motion/collision_scene.hpp"
#include "pats/motion/motion_planner.hpp"

namespace pats::executor {

/// \brief A value or a rejection (its code and reason).
template <class T>
using PlanOutcome = BasicOutcome<T, Rejection>;

/// \brief Planner settings.
struct TaskPlannerOptions {
  double speedLimitScale = 0.5;    ///< fraction of the joints' velocity / acceleration limits
  double liftDistance = 0.10;      ///< m, straight up after closing the hand
  /// m, after the lift of a side grasp: straight back out along the approach, level, the way the
  /// hand came in (known free space: a shelf's hidden parts are not in the cloud)
  double withdrawDistance = 0.25;  // (60 % of it when the whole way is blocked)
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
  /// rad: a side grasp is also tried with its approach tilted downwards about the closing axis
  /// by these angles, in order, when the level approach fails (the pads still meet the same
  /// faces). The Panda's wrist cannot point its tool straight along the forearm, so some level
  /// approaches in front of the base have no IK solution; tilted ones do, and they keep the
  /// wrist above the hand, clear of the table at the place.
  std::vector<double> sideGraspTilts{0.26, 0.52};
  /// m, the box the arm's base stands on (top face at the base origin, centred under it; the
  /// simulated Panda's pedestal by default), and the floor it stands on (a plane at its
  /// bottom): known obstacles the camera rarely sees. A zero height means none.
  Eigen::Vector3d mountSize{0.32, 0.32, 0.45};
  /// The held object is modelled as a box around its visible points (grown to at least its
  /// width in depth, the hidden back) plus this margin (m) on every side but the bottom...
  double heldBoxMargin = 0.005;
  /// ... whose bottom is this far (m) above the object's lowest point, so the surface it stands
  /// on (at the grasp) or is set down on (at the release) is not a collision.
  double heldBoxBottomClearance = 0.02;
  /// When the object's top is hidden behind something nearer the camera (a shelf board above it),
  /// its box reaches up to this far (m) below that occluder (the shortest lift, 3 cm, and room).
  double heldBoxHiddenTopReserve = 0.05;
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

/// \brief The release poses tried for a place, in `base` (z up): `release` and the hand with the
/// object it holds turned about the vertical through the TCP only, so the object stands as at the
/// grasp. Top grasps: `release` first, then the other way round. Side grasps: first the heading
/// that points the approach away from the base over the target (the forearm then passes over
/// the free space in front of it, not over objects set down beside it) and ±30° of it, then the
/// grasp's own heading and ±30° of it (those not within 15° of an earlier one).
std::vector<Eigen::Isometry3d> releaseCandidates(const Eigen::Isometry3d& release, grasp::GraspType type);

/// \brief The object of `mask` as a box in `base` for a grasp approached along `approach` (unit,
/// base): axes x = the horizontal part of the approach (the closing axis for a vertical
/// approach), z = up; bounding its visible points within `radius` of `grasp_point`, at least
/// `min_depth` deep along x (its hidden back), grown by `margin` except at the bottom, which is
/// raised by `bottom_clearance`. When most of its top edge in the image is hidden behind
/// something nearer the camera (occluderAboveTop), the top reaches up to `hidden_top_reserve`
/// below that occluder. Zero half extents when fewer than 10 points remain.
std::pair<Eigen::Isometry3d, Eigen::Vector3d> objectBox(const CameraCloud& cloud, const std::vector<std::uint8_t>& mask,
                                                        const Eigen::Isometry3d& base_from_camera,
                                                        const Eigen::Vector3d& grasp_point,
                                                        const Eigen::Vector3d& approach, double min_depth,
                                                        double margin, double bottom_clearance,
                                                        double hidden_top_reserve, double radius = 0.3);

/// \brief Base height (m) of what hides the top of `mask`'s object: in each image column the first
/// valid pixel above its topmost mask pixel (within 3 px), when it is at least 3 cm nearer the
/// camera; the median of those heights when at least a third of the columns are hidden so,
/// nullopt otherwise (the top is seen). `mask` has the cloud's size (else nullopt).
std::optional<double> occluderAboveTop(const CameraCloud& cloud, const std::vector<std::uint8_t>& mask,
                                       const Eigen::Isometry3d& base_from_camera);

/// \brief `grasp` (base, z = approach, y = closing axis) turned about its closing axis by each of
/// `tilts` (rad), the way that points the approach further down.
std::vector<Eigen::Isometry3d> tiltedDown(const Eigen::Isometry3d& grasp, const std::vector<double>& tilts);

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
  /// to `home`. Rejections: kNoGrasp (geometry), kNoPath (motion), with reasons.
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
