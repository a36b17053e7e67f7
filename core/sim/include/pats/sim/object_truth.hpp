#pragma once

#include <string>

#include <Eigen/Geometry>

namespace pats::sim {

/// \brief Ground truth about one movable object of the scene (for trial harnesses and tests;
/// a real robot would not know it).
struct ObjectTruth {
  std::string name;                                                    ///< MJCF body name
  Eigen::Isometry3d base_from_object = Eigen::Isometry3d::Identity();  ///< pose in base (m)
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  ///< of its box in its own frame (m)
  double mass_kg = 0.0;
  bool upright = false;  ///< object z axis within kUprightTolerance of the base's z axis
};

/// \brief Largest tilt (rad) of an object's z axis from vertical that still counts as upright.
inline constexpr double kUprightTolerance = 0.2;

}  // namespace pats::sim
