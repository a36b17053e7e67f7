#pragma once

#include <mujoco/mujoco.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace pats::sim::test {

/// Test helper: the scene's model loaded into MuJoCo directly, for damped least-squares IK of
/// the Panda's TCP and collision checks of arm configurations. Independent of pats::sim, so
/// the tests can check the simulator against it. World frame = base frame (panda_link0 sits at
/// the origin in the shipped scenes).
class SceneIk {
 public:
  explicit SceneIk(const std::filesystem::path& scene_file);
  ~SceneIk();
  SceneIk(const SceneIk&) = delete;
  SceneIk& operator=(const SceneIk&) = delete;

  /// Arm configuration placing the TCP at `target`, or nullopt if none is found from `seed`.
  std::optional<std::vector<double>> solve(const Eigen::Isometry3d& target, const std::vector<double>& seed) const;
  /// TCP pose for arm configuration q.
  Eigen::Isometry3d tcp(const std::vector<double>& q) const;
  /// Names of the non-robot bodies the robot touches in configuration q (objects excluded when
  /// `ignore_objects`).
  std::vector<std::string> robotContacts(const std::vector<double>& q, bool ignore_objects) const;

  /// Hand pointing down, fingers closing along the base y axis.
  static Eigen::Isometry3d topDown(const Eigen::Vector3d& position);
  /// Hand pointing along +x (into the cabinet), tilted down by `pitch` and turned by `yaw`
  /// about z (rad), fingers closing horizontally.
  static Eigen::Isometry3d frontal(const Eigen::Vector3d& position, double yaw = 0.0, double pitch = 0.0);
  /// solve() from each seed in turn; the first solution found.
  std::optional<std::vector<double>> solveFromSeeds(const Eigen::Isometry3d& target,
                                                    const std::vector<std::vector<double>>& seeds) const;

 private:
  void setArm(const std::vector<double>& q) const;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  int site_ = -1;
};

}  // namespace pats::sim::test
