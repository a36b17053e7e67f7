#pragma once
// Collision checking of an ArmModel against itself and the environment (FCL + octomap).

#include <memory>
#include <optional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pats/motion/arm_model.hpp"

namespace pats::motion {

/// \brief How the environment octree is built from a cloud.
struct EnvironmentParams {
  double resolution = 0.01;          ///< m, octree voxel edge
  double maxRange = 1.5;             ///< m, points farther from the base are ignored
  double targetContactRadius = 0.06; ///< m, target points this close to the grasp point are removed
  double baseClearanceRadius = 0.12; ///< m, points this close to the base origin are the robot / its mount
};

/// \brief Environment points in the `base` frame; `target[i]` marks points of the object to grasp.
struct EnvironmentCloud {
  std::vector<Eigen::Vector3d> points;
  std::vector<bool> target;  ///< empty or one flag per point
};

/// \brief The first colliding pair found (link names, or "environment").
struct CollisionReport {
  bool collision = false;
  std::string first;
  std::string second;
  /// m, base frame: where a link meets the environment (NaN for a self-collision)
  Eigen::Vector3d where = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// \brief "link – other", and for the environment "at (x, y, z) m" in the base frame.
  [[nodiscard]] std::string describe() const;
};

/// \brief An object the hand carries, modelled as a box fixed to the TCP.
struct HeldBox {
  Eigen::Isometry3d tcpFromBox = Eigen::Isometry3d::Identity();  ///< box centre and axes, TCP frame
  Eigen::Vector3d halfExtents = Eigen::Vector3d::Zero();         ///< m
};

/// \brief Self-collision (every link pair except the model's disabled pairs) and collision with
/// environment objects (an octree from a cloud, boxes). Links fixed to the base are not checked
/// against the environment: the cloud around the base is the robot's own mount.
/// Not thread-safe (checks move the FCL objects); use one scene per thread.
class CollisionScene {
 public:
  explicit CollisionScene(std::shared_ptr<const ArmModel> model);
  ~CollisionScene();
  CollisionScene(const CollisionScene&) = delete;
  CollisionScene& operator=(const CollisionScene&) = delete;

  /// \brief Replaces the environment octrees: occupied voxels from `cloud` (base frame), minus the
  /// target points within params.targetContactRadius of `graspPoint` (where the fingers touch it).
  /// The target's remaining points form a second octree ("target object") that
  /// setTargetIgnored(true) switches off once the object is held (the lift carries it).
  /// Returns the number of occupied voxels (both octrees).
  std::size_t setEnvironmentCloud(const EnvironmentCloud& cloud, const Eigen::Vector3d& graspPoint,
                                  const EnvironmentParams& params = {});
  /// \brief Adds a box obstacle (edges in m) at `pose` (base frame, box centre), reported as `name`.
  void addBox(const Eigen::Vector3d& size, const Eigen::Isometry3d& pose, const std::string& name = "box obstacle");
  /// \brief Removes the boxes added with `name`.
  void removeBoxes(const std::string& name);
  /// \brief Removes every environment object.
  void clearEnvironment();
  /// \brief While true, the "target object" octree is not an obstacle (the hand holds it).
  void setTargetIgnored(bool ignored) { targetIgnored_ = ignored; }
  [[nodiscard]] bool targetIgnored() const { return targetIgnored_; }
  /// \brief The object in the hand (nullopt: none): checked against every environment object
  /// except the target's own points, and reported as "held object".
  void setHeldBox(std::optional<HeldBox> box);
  [[nodiscard]] const std::optional<HeldBox>& heldBox() const { return heldBox_; }

  /// \brief True when q is in collision (self or environment); `report` names the first pair.
  bool inCollision(const Eigen::VectorXd& q, CollisionReport* report = nullptr);
  /// \brief Self-collision only.
  bool inSelfCollision(const Eigen::VectorXd& q, CollisionReport* report = nullptr);

  [[nodiscard]] const ArmModel& model() const { return *model_; }
  [[nodiscard]] const std::shared_ptr<const ArmModel>& sharedModel() const { return model_; }
  [[nodiscard]] std::size_t enabledSelfPairs() const;

 private:
  struct Impl;
  void place(const Eigen::VectorXd& q);
  bool checkSelf(CollisionReport* report);
  bool checkEnvironment(CollisionReport* report);

  std::shared_ptr<const ArmModel> model_;
  std::unique_ptr<Impl> impl_;
  bool targetIgnored_ = false;
  std::optional<HeldBox> heldBox_;
};

}  // namespace pats::motion
