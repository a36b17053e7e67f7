#include "pats/motion/inverse_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Dense>
#include <kdl/chain.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>

#include "kdl_conversions.hpp"

namespace pats::motion {

namespace {
// Levenberg–Marquardt damping adaptation.
constexpr double kDampingDecrease = 0.5;
constexpr double kDampingIncrease = 4.0;
constexpr double kMinDamping = 1e-4;
constexpr double kMaxDamping = 10.0;
// Orientation error weight relative to position (m per rad): both count at the hand's scale.
constexpr double kOrientationWeight = 0.2;

// 6-vector error (position; weighted rotation vector), both in the base frame.
Eigen::Matrix<double, 6, 1> poseError(const Eigen::Isometry3d& target, const Eigen::Isometry3d& current) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - current.translation();
  const Eigen::AngleAxisd rot(target.linear() * current.linear().transpose());
  e.tail<3>() = kOrientationWeight * rot.angle() * rot.axis();
  return e;
}
}  // namespace

InverseKinematics::InverseKinematics(std::shared_ptr<const ArmModel> model, IkParams params)
    : model_(std::move(model)),
      params_(params),
      jacobian_(std::make_unique<KDL::ChainJntToJacSolver>(model_->kdlChain())),
      rng_(params.seed) {}

InverseKinematics::~InverseKinematics() = default;

Eigen::VectorXd InverseKinematics::randomConfiguration() {
  Eigen::VectorXd q(model_->dof());
  for (int i = 0; i < model_->dof(); ++i) {
    const auto& l = model_->limits()[static_cast<std::size_t>(i)];
    q[i] = std::uniform_real_distribution<double>(l.lower, l.upper)(rng_);
  }
  return q;
}

bool InverseKinematics::attempt(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed,
                                Eigen::VectorXd& out) {
  const int n = model_->dof();
  Eigen::VectorXd q = model_->clampToLimits(seed);
  KDL::JntArray kq(static_cast<unsigned>(n));
  KDL::Jacobian jac(static_cast<unsigned>(n));
  auto converged = [&](const Eigen::Isometry3d& current) {
    const double dp = (current.translation() - target.translation()).norm();
    const double dr = Eigen::AngleAxisd(current.linear().transpose() * target.linear()).angle();
    return dp <= params_.positionTolerance && std::abs(dr) <= params_.orientationTolerance;
  };
  Eigen::Isometry3d current = model_->forwardKinematics(q);
  Eigen::Matrix<double, 6, 1> error = poseError(target, current);
  double lambda = params_.damping;
  Eigen::Matrix<double, 6, 6> weight = Eigen::Matrix<double, 6, 6>::Identity();
  weight.bottomRightCorner<3, 3>() *= kOrientationWeight;
  for (int it = 0; it < params_.maxIterations; ++it) {
    if (converged(current)) {
      out = q;
      return true;
    }
    for (int i = 0; i < n; ++i) kq(static_cast<unsigned>(i)) = q[i];
    jacobian_->JntToJac(kq, jac);
    const Eigen::MatrixXd J = weight * jac.data;
    const Eigen::Matrix<double, 6, 6> JJt = J * J.transpose();
    // Try damped steps until one lowers the error (Levenberg–Marquardt).
    bool improved = false;
    while (!improved && lambda <= kMaxDamping) {
      const Eigen::Matrix<double, 6, 6> A = JJt + lambda * lambda * Eigen::Matrix<double, 6, 6>::Identity();
      Eigen::VectorXd dq = J.transpose() * A.ldlt().solve(error);
      const double biggest = dq.lpNorm<Eigen::Infinity>();
      if (biggest > params_.maxStep) dq *= params_.maxStep / biggest;
      const Eigen::VectorXd candidate = model_->clampToLimits(q + dq);
      const Eigen::Isometry3d next = model_->forwardKinematics(candidate);
      const auto nextError = poseError(target, next);
      if (nextError.norm() < error.norm()) {
        q = candidate;
        current = next;
        error = nextError;
        lambda = std::max(kMinDamping, lambda * kDampingDecrease);
        improved = true;
      } else {
        lambda *= kDampingIncrease;
      }
    }
    if (!improved) break;  // stuck at a joint limit or a local minimum: restart elsewhere
  }
  if (!converged(current)) return false;
  out = q;
  return true;
}

Rejection InverseKinematics::unreachable(const Eigen::Isometry3d& target) const {
  char text[160];
  std::snprintf(text, sizeof text,
                "pose unreachable: no inverse-kinematics solution within the joint limits "
                "(target %.2f m from the arm's base)",
                target.translation().norm());
  return reject(RejectionCode::Unreachable, text);
}

Outcome<Eigen::VectorXd> InverseKinematics::solveNear(const Eigen::Isometry3d& target,
                                                      const Eigen::VectorXd& seed) {
  if (seed.size() != model_->dof() || !seed.allFinite() || !target.matrix().allFinite())
    return reject(RejectionCode::InvalidInput, "IK: seed or target is malformed");
  Eigen::VectorXd q;
  if (attempt(target, seed, q)) return q;
  return unreachable(target);
}

Outcome<Eigen::VectorXd> InverseKinematics::solve(const Eigen::Isometry3d& target,
                                                  const Eigen::VectorXd& seed) {
  if (seed.size() != model_->dof() || !seed.allFinite() || !target.matrix().allFinite())
    return reject(RejectionCode::InvalidInput, "IK: seed or target is malformed");
  Eigen::VectorXd q;
  if (attempt(target, seed, q)) return q;
  for (int r = 0; r < params_.restarts; ++r) {
    if (attempt(target, randomConfiguration(), q)) return q;
  }
  return unreachable(target);
}

std::vector<Eigen::VectorXd> InverseKinematics::solveAll(const Eigen::Isometry3d& target,
                                                         const Eigen::VectorXd& seed,
                                                         std::size_t maxSolutions) {
  return solveAll(target, seed, maxSolutions, [](const Eigen::VectorXd&) { return true; });
}

std::vector<Eigen::VectorXd> InverseKinematics::solveAll(
    const Eigen::Isometry3d& target, const Eigen::VectorXd& seed, std::size_t maxSolutions,
    const std::function<bool(const Eigen::VectorXd&)>& accept) {
  std::vector<Eigen::VectorXd> solutions;
  if (seed.size() != model_->dof() || !seed.allFinite() || !target.matrix().allFinite()) return solutions;
  std::vector<Eigen::VectorXd> refused;
  const auto near = [&](const std::vector<Eigen::VectorXd>& seen, const Eigen::VectorXd& q) {
    return std::any_of(seen.begin(), seen.end(), [&](const Eigen::VectorXd& s) {
      return (s - q).lpNorm<Eigen::Infinity>() < params_.distinctSolutions;
    });
  };
  auto consider = [&](const Eigen::VectorXd& start) {
    Eigen::VectorXd q;
    if (!attempt(target, start, q) || near(solutions, q) || near(refused, q)) return;
    (accept(q) ? solutions : refused).push_back(q);
  };
  consider(seed);
  for (int r = 0; r < params_.restarts && solutions.size() < maxSolutions; ++r) consider(randomConfiguration());
  std::sort(solutions.begin(), solutions.end(), [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return (a - seed).squaredNorm() < (b - seed).squaredNorm();
  });
  return solutions;
}

}  // namespace pats::motion
