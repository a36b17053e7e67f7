#pragma once
// Inverse kinematics of an ArmModel: damped least squares on KDL's Jacobian, joint limits
// enforced at every step, random restarts.

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pats/motion/arm_model.hpp"
#include "pats/motion/outcome.hpp"

namespace KDL {
class ChainJntToJacSolver;
}

namespace pats::motion {

/// \brief IK settings.
struct IkParams {
  int restarts = 40;                  ///< random seeds tried after the caller's seed
  double positionTolerance = 1e-4;    ///< m
  double orientationTolerance = 1e-3; ///< rad
  double distinctSolutions = 0.1;     ///< rad (∞-norm): solutions closer than this are one
  std::uint32_t seed = 1;             ///< random restarts are deterministic for a given seed
  int maxIterations = 150;            ///< damped least-squares steps per attempt
  double damping = 0.05;              ///< initial Levenberg–Marquardt damping λ
  double maxStep = 0.3;               ///< rad, largest joint change per step
};

/// \brief IK solver bound to one ArmModel. Not thread-safe (owns a solver and an RNG): use one
/// per thread. Keeps the model alive.
class InverseKinematics {
 public:
  explicit InverseKinematics(std::shared_ptr<const ArmModel> model, IkParams params = {});
  ~InverseKinematics();
  InverseKinematics(const InverseKinematics&) = delete;
  InverseKinematics& operator=(const InverseKinematics&) = delete;

  /// \brief One solution for base → TCP = `target`, starting from `seed` (then random restarts).
  /// Rejects with Unreachable and the distance from the base when no attempt converges within
  /// the joint limits.
  [[nodiscard]] Outcome<Eigen::VectorXd> solve(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed);

  /// \brief Only the seed, no restarts: for following a Cartesian path continuously.
  [[nodiscard]] Outcome<Eigen::VectorXd> solveNear(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed);

  /// \brief Up to `maxSolutions` distinct solutions (the seed first, then random restarts),
  /// sorted by distance to the seed.
  [[nodiscard]] std::vector<Eigen::VectorXd> solveAll(const Eigen::Isometry3d& target,
                                                      const Eigen::VectorXd& seed, std::size_t maxSolutions);

  /// \brief The same, counting only solutions `accept` takes (e.g. collision-free ones): the
  /// restarts go on past refused solutions, so a pose whose first solutions all collide still
  /// finds the free ones among the `IkParams::restarts` seeds. `accept` runs on this thread.
  [[nodiscard]] std::vector<Eigen::VectorXd> solveAll(const Eigen::Isometry3d& target,
                                                      const Eigen::VectorXd& seed, std::size_t maxSolutions,
                                                      const std::function<bool(const Eigen::VectorXd&)>& accept);

  /// \brief Restarts the random sequence (deterministic tests).
  void reseed(std::uint32_t seed) { rng_.seed(seed); }

 private:
  bool attempt(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed, Eigen::VectorXd& out);
  Eigen::VectorXd randomConfiguration();
  Rejection unreachable(const Eigen::Isometry3d& target) const;

  std::shared_ptr<const ArmModel> model_;
  IkParams params_;
  std::unique_ptr<KDL::ChainJntToJacSolver> jacobian_;
  std::mt19937 rng_;
};

}  // namespace pats::motion
