#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "pats/sim/camera_info.hpp"
#include "pats/sim/gripper_state.hpp"
#include "pats/sim/joint_state.hpp"
#include "pats/sim/joint_trajectory.hpp"
#include "pats/sim/object_truth.hpp"
#include "pats/sim/rgbd_frame.hpp"
#include "pats/sim/segmentation_image.hpp"
#include "pats/sim/trajectory_follower.hpp"

namespace pats::sim {

/// \brief Number of arm joints of the Panda.
inline constexpr std::size_t kArmJointCount = 7;
/// \brief Arm pose at load (rad): elbow up, hand low and to the side, out of the camera's view
/// of the shelves and the table.
inline constexpr std::array<double, kArmJointCount> kHomeArmPositions = {2.85, 0.9, 0.0,  -1.6,
                                                                         0.0,  2.4, 0.785};
/// \brief Widest opening of the hand (m).
inline constexpr double kGripperMaxWidth = 0.08;
/// \brief Default finger speed (m/s of opening) and the hand's maximum.
inline constexpr double kGripperDefaultSpeed = 0.1;
inline constexpr double kGripperMaxSpeed = 0.2;
/// \brief Default and largest squeezing force (N) of the hand (Franka: 70 N continuous, 140 N
/// peak).
inline constexpr double kGripperDefaultForce = 40.0;
inline constexpr double kGripperMaxForce = 140.0;

/// \brief One physics step of the arm: what its servos were told and where it ended up.
struct StepSample {
  double sim_time_s = 0.0;                           ///< simulation time after the step
  std::array<double, kArmJointCount> commanded{};    ///< servo setpoint of the step (rad)
  std::array<double, kArmJointCount> commanded_velocity{};  ///< its velocity (rad/s)
  std::array<double, kArmJointCount> measured{};     ///< joint positions after the step (rad)
};

/// \brief Name of the place table's top geom, present in every scene.
inline constexpr const char* kPlaceTableGeom = "table_top";

/// \brief A box geom: its pose in base and its half extents along its own axes (m).
struct SurfaceBox {
  Eigen::Isometry3d base_from_box = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
};

/// \brief One contact of the current state (ground truth, for diagnostics and tests): the two
/// geoms' bodies (MJCF names; "world" for static geoms), the point in base (m) and the contact
/// force (N) split into its part along the contact normal and the part across it (friction).
struct ContactTruth {
  std::string body1;
  std::string body2;
  std::string geom1;  ///< geom names, empty for unnamed geoms
  std::string geom2;
  Eigen::Vector3d position_base = Eigen::Vector3d::Zero();
  double normal_force_n = 0.0;
  double friction_force_n = 0.0;
};

/// \brief How a scene is loaded.
struct SimulatorOptions {
  std::uint64_t seed = 0;                 ///< seeds every random choice: same seed, same run
  double object_position_jitter_m = 0.0;  ///< objects start uniformly within ± this (x, y)
  double object_yaw_jitter_rad = 0.0;     ///< and turned uniformly within ± this about z
  std::array<double, kArmJointCount> initial_arm_positions = kHomeArmPositions;  ///< rad
  double settle_time_s = 0.3;       ///< physics run at load so objects come to rest
  TrajectoryTolerances tolerances;  ///< for followTrajectory()
  /// Colour renders with the lights' shadows. Off roughly halves the time of a software-rendered
  /// RGB-D frame (core/sim/README.md, "Camera rate"); depth and segmentation are unaffected.
  bool camera_shadows = true;
};

/// \brief The simulated robot and its world: a MuJoCo scene with the Panda (7 DOF + hand on
/// position servos), furniture, movable objects and an Xtion-like RGB-D camera rendered
/// off-screen through OSMesa (no display needed).
///
/// Frames: every pose is in the robot's `base` frame (panda_link0; x forward, z up); camera
/// data are in `camera_color_optical_frame` (kCameraOpticalFrame). Units SI. Time is simulation
/// time, starting at 0 at load (before settling) and advancing only in step()/advance(); it runs as
/// fast as the caller steps, so pace it with RealTimePacer for real time or `speed` × real time.
///
/// Control: the arm holds its last setpoint with position servos (plus the gravity and
/// Coriolis compensation a real Panda's controller applies); followTrajectory() feeds them
/// setpoints. The gripper is a width servo on the two coupled fingers whose force is clamped
/// at the commanded limit: whether an object is held is decided by contact and friction, never
/// by attaching it.
///
/// Thread-safety: every member function may be called from any thread; calls are serialized
/// on an internal mutex. renderRgbd()/renderSegmentation() copy the state under that mutex
/// and render outside it (on their own mutex), so a driver can step the physics in one thread
/// while another thread renders and publishes. The Simulator owns its MuJoCo model, data and
/// GL context; nothing returned refers into it.
class Simulator {
 public:
  /// \brief Loads an MJCF scene file. \throws SimError if the file is missing or does not
  /// compile, lacks the Panda, the camera `xtion` or the `table_top` geom, or OSMesa fails.
  explicit Simulator(const std::filesystem::path& scene_file, const SimulatorOptions& options = {});
  /// \brief Loads a shipped scene by name (cabinet1, cabinet2, tabletop). \throws SimError.
  static std::unique_ptr<Simulator> loadScene(std::string_view scene_name,
                                              const SimulatorOptions& options = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;
  Simulator(Simulator&&) = delete;
  Simulator& operator=(Simulator&&) = delete;

  /// \brief Name of the loaded scene (the MJCF file's stem).
  const std::string& sceneName() const;

  // ---- physics ----
  /// \brief Simulation time (s).
  double time() const;
  /// \brief Physics step (s).
  double timestep() const;
  /// \brief Advances the physics by `steps` steps (≥ 0). \throws SimError if negative.
  void step(int steps = 1);
  /// \brief Advances the physics by `seconds` (rounded to whole steps; ≥ 0, finite).
  void advance(double seconds);
  /// \brief Calls `observer` after every physics step with the arm's setpoint and position
  /// (empty: none). It runs on the stepping thread under the physics lock: it must be quick and
  /// must not call this Simulator. Set it before stepping starts.
  void setStepObserver(std::function<void(const StepSample&)> observer);

  // ---- robot ----
  /// \brief panda_joint1 … panda_joint7.
  const std::vector<std::string>& armJointNames() const;
  /// \brief The arm's limits (official Franka values) used to validate trajectories.
  const JointLimits& armLimits() const;
  /// \brief Arm joints then the two finger joints.
  JointState jointState() const;
  /// \brief Replaces what the arm follows with `trajectory`, whose time_from_start counts from
  /// simulation time `start_time_s` (none: now), as ros2_control's joint trajectory controller
  /// does (TrajectoryFollower::replace): from max(start, now), its points up to then skipped,
  /// from the setpoint of that instant to its first point to come; a later start lets the
  /// current trajectory go on until then. An empty trajectory holds the current setpoint's
  /// position at once. \throws SimError for a bad trajectory (normalizeTrajectory from that
  /// junction, or a non-finite start); the arm then keeps doing what it did.
  void followTrajectory(const JointTrajectory& trajectory,
                        std::optional<double> start_time_s = std::nullopt);
  /// \brief The arm's setpoint now: what the servos are commanded (rad, rad/s).
  TrajectoryFollower::Setpoint armSetpoint() const;
  /// \brief Outcome of the most recent trajectory.
  TrajectoryResult trajectoryResult() const;
  /// \brief Stops at once: the running execution ends as kStopped, the arm holds the
  /// position measured now; moving fingers stop where they are, a grasp keeps squeezing.
  void stop();
  /// \brief Moves the fingers to `width_m` (0 … 0.08) at `speed_mps` with the default force
  /// limit, like franka_gripper's move. \throws SimError for out-of-range or non-finite values.
  void gripperMove(double width_m, double speed_mps = kGripperDefaultSpeed);
  /// \brief Closes the fingers at `speed_mps` squeezing with at most `force_n` (0 < f ≤ 140).
  /// \throws SimError for out-of-range or non-finite values.
  void gripperGrasp(double force_n = kGripperDefaultForce, double speed_mps = kGripperDefaultSpeed);
  /// \brief Stops moving fingers where they are; a grasp that holds something (its fingers
  /// held apart by it) keeps squeezing. The arm is not affected.
  void gripperStop();
  /// \brief Opening, command and whether something is grasped.
  GripperState gripperState() const;
  /// \brief Pose of the tool centre point (0.1034 m beyond the hand flange, between the pads).
  Eigen::Isometry3d tcpPose() const;

  // ---- camera ----
  /// \brief Intrinsics (640×480, fx = fy = 525) and pose of the camera.
  CameraInfo cameraInfo() const;
  /// \brief Renders colour and depth of the current state and builds the organized cloud.
  RgbdFrame renderRgbd();
  /// \brief Renders which object each pixel shows (same camera, same instant semantics).
  SegmentationImage renderSegmentation();

  // ---- ground truth (not available on a real robot) ----
  /// \brief Every movable object (bodies with a free joint), in model order.
  std::vector<ObjectTruth> objects() const;
  /// \brief One object. \throws SimError for an unknown name.
  ObjectTruth object(std::string_view name) const;
  /// \brief The object touched by both finger pads, if any.
  std::optional<std::string> heldObject() const;
  /// \brief Every active contact of the current state (after the last step).
  std::vector<ContactTruth> contacts() const;
  /// \brief Height (m, base z) of the top face of a named box geom: "shelf_bottom",
  /// "shelf_middle", "cabinet_top", "table_top". \throws SimError for an unknown geom.
  double surfaceHeight(std::string_view geom_name) const;
  /// \brief Pose and size of a named box geom (as surfaceHeight). \throws SimError.
  SurfaceBox surfaceBox(std::string_view geom_name) const;
  /// \brief A point on the table top, ≥ `clearance_m` (horizontally) from every object's
  /// bounding circle and from the table's edges, drawn with the simulator's seeded generator;
  /// nullopt if none is found. \throws SimError for a negative or non-finite clearance.
  std::optional<Eigen::Vector3d> freeTableSpot(double clearance_m);
  /// \brief Teleports an object (zero velocity), e.g. to reset a trial. \throws SimError.
  void setObjectPose(std::string_view name, const Eigen::Isometry3d& base_from_object);
  /// \brief Teleports the arm (zero velocity) and holds it there; ends any trajectory as
  /// stopped. \throws SimError for wrong size, non-finite or out-of-limit positions.
  void resetArm(const std::vector<double>& positions);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// \brief Human-readable name of a trajectory status ("succeeded", …).
const char* toString(TrajectoryStatus status);

}  // namespace pats::sim
