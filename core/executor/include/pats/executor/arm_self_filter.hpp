#pragma once
/// \file
/// \brief Which cloud points show the arm itself: the camera sees the robot, and its own
/// surface must not become an obstacle of the collision scene (the start configuration would
/// collide with itself).
///
/// The filter samples the surface of every collision shape of the arm once (link frames,
/// spacing `sampleSpacing`), places the samples at a configuration and marks the points within
/// `margin` of a sample; points within `handRadius` of the TCP are marked too (the fingers and
/// whatever they hold). Frames: points and model in `base`. Units: metres.
/// Threading: immutable after construction; mark() is const and thread-safe.

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "pats/motion/arm_model.hpp"

namespace pats::executor {

struct ArmSelfFilterParams {
  double sampleSpacing = 0.01;  ///< m, largest gap between surface samples
  double margin = 0.03;         ///< m, cloud points this close to the arm's surface are the arm
  double handRadius = 0.15;     ///< m, ... this close to the TCP are the hand and what it holds
};

class ArmSelfFilter {
 public:
  /// \throws std::invalid_argument for a non-positive spacing or margin.
  ArmSelfFilter(std::shared_ptr<const motion::ArmModel> model, ArmSelfFilterParams params = {});

  /// \brief One flag per point: true when it belongs to the arm at configuration `q`.
  std::vector<bool> mark(const std::vector<Eigen::Vector3d>& points_in_base, const Eigen::VectorXd& q) const;

  /// \brief Surface samples of collision link `link` in the link's frame.
  const std::vector<Eigen::Vector3d>& samples(std::size_t link) const { return samples_[link]; }
  const ArmSelfFilterParams& params() const { return params_; }

 private:
  std::shared_ptr<const motion::ArmModel> model_;
  ArmSelfFilterParams params_;
  std::vector<std::vector<Eigen::Vector3d>> samples_;  ///< per collision link
};

}  // namespace pats::executor
