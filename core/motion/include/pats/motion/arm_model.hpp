#pragma once
// A serial arm from URDF: kinematic chain (KDL), joint limits, collision geometry per link.

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pats/motion/triangle_mesh.hpp"

namespace KDL {
class Chain;
}

namespace pats::motion {

/// \brief Where the arm's description lives and which part of it to plan for. Nothing here is
/// specific to one robot: the Panda and the iiwa differ only in these values (see
/// `pandaConfig()` / `iiwaConfig()` in robot_configs.hpp).
struct ArmModelConfig {
  std::string urdfPath;
  std::string baseLink;  ///< planning frame `base`
  std::string tipLink;   ///< last link of the chain; the TCP is fixed to it
  Eigen::Isometry3d tcpOffset = Eigen::Isometry3d::Identity();  ///< tip → TCP
  /// Mesh URI prefixes and their replacements, tried in order (e.g. "package://panda_description/"
  /// → "<data>/franka_panda/"); a URI matching none is used as a file path ("file://" stripped).
  std::vector<std::pair<std::string, std::string>> meshUriPrefixes;
  std::string srdfPath;  ///< optional: `disable_collisions` pairs for self-collision
  /// Optional YAML files overriding joint limits, in franka_ros style (`joint1: limit: lower/upper/
  /// velocity`) or MoveIt style (`joint_limits: <joint>: max_velocity/max_acceleration`). Applied in order.
  std::vector<std::string> limitFiles;
  std::string limitFileJointPrefix;  ///< prefix added to names in limit files ("panda_" → panda_joint1)
  double defaultMaxAcceleration = 2.0;  ///< rad/s² (m/s²) for joints without an acceleration limit
  /// Positions of movable joints outside the chain (fingers); default: their upper limit (open hand).
  std::map<std::string, double> auxiliaryJointPositions;
};

/// \brief Limits of one chain joint (radians or metres, per second, per second²).
struct JointLimit {
  std::string name;
  double lower = 0.0;
  double upper = 0.0;
  double maxVelocity = 0.0;
  double maxAcceleration = 0.0;
};

/// \brief One collision shape of a link (a triangle mesh or a primitive), in the link's frame.
struct CollisionShape {
  enum class Kind { Mesh, Box, Sphere, Cylinder };
  Kind kind = Kind::Mesh;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< link → shape
  TriangleMesh mesh;                                         ///< Kind::Mesh
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box: edges; sphere: (r,·,·); cylinder: (r, length, ·)
};

/// \brief A link with collision geometry, placed relative to a chain frame.
struct CollisionLink {
  std::string name;
  int chainFrame = -1;  ///< −1: fixed to the base (never moves); k: the frame after chain joint k's segment
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();  ///< chain frame → link
  std::vector<CollisionShape> shapes;
  std::string parentWithGeometry;  ///< nearest ancestor link that has geometry ("" for the root)
};

/// \brief The arm. Immutable after load(); const methods are thread-safe.
class ArmModel {
 public:
  /// \brief Parses the URDF (and SRDF / limit files), builds the chain base → tip and loads
  /// the collision meshes. Throws MotionError with the file and the cause.
  static std::shared_ptr<const ArmModel> load(const ArmModelConfig& config);

  /// \brief Number of chain joints (revolute or prismatic).
  [[nodiscard]] int dof() const { return static_cast<int>(limits_.size()); }
  [[nodiscard]] const std::vector<JointLimit>& limits() const { return limits_; }
  [[nodiscard]] const ArmModelConfig& config() const { return config_; }
  [[nodiscard]] const std::vector<CollisionLink>& collisionLinks() const { return links_; }
  /// \brief Pairs of link names exempt from self-collision checks (SRDF + adjacent links).
  [[nodiscard]] const std::vector<std::pair<std::string, std::string>>& disabledPairs() const {
    return disabled_;
  }

  /// \brief SRDF `group_state`s that set every chain joint (e.g. the Panda's "ready"), by name.
  [[nodiscard]] const std::map<std::string, Eigen::VectorXd>& namedStates() const { return named_; }

  /// \brief True when q has dof() finite entries inside [lower − tol, upper + tol].
  [[nodiscard]] bool withinLimits(const Eigen::VectorXd& q, double tolerance = 1e-9) const;
  /// \brief q clamped into the limits.
  [[nodiscard]] Eigen::VectorXd clampToLimits(const Eigen::VectorXd& q) const;
  /// \brief Middle of the joint ranges.
  [[nodiscard]] Eigen::VectorXd midConfiguration() const;

  /// \brief base → TCP at q (metres); q must have dof() entries.
  [[nodiscard]] Eigen::Isometry3d forwardKinematics(const Eigen::VectorXd& q) const;
  /// \brief base → frame after each chain segment (size = number of segments, fixed ones included).
  [[nodiscard]] std::vector<Eigen::Isometry3d> chainFrames(const Eigen::VectorXd& q) const;
  /// \brief base → link for every collisionLinks() entry, in the same order.
  [[nodiscard]] std::vector<Eigen::Isometry3d> collisionLinkPoses(const Eigen::VectorXd& q) const;

  /// \brief The KDL chain base → TCP (tip segments + a fixed TCP segment); used by IK.
  [[nodiscard]] const KDL::Chain& kdlChain() const { return *chain_; }

  ArmModel(const ArmModel&) = delete;
  ArmModel& operator=(const ArmModel&) = delete;
  ~ArmModel();

 private:
  ArmModel() = default;
  ArmModelConfig config_;
  std::vector<JointLimit> limits_;
  std::vector<CollisionLink> links_;
  std::vector<std::pair<std::string, std::string>> disabled_;
  std::map<std::string, Eigen::VectorXd> named_;
  std::unique_ptr<KDL::Chain> chain_;
};

}  // namespace pats::motion
