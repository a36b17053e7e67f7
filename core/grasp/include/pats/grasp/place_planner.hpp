#pragma once
// Place geometry: the 3-D point under a tap and the held object's pose above it (ALGORITHMS.md §5.6).

#include <cstddef>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pats/grasp/grasp_planner.hpp"
#include "pats/grasp/organized_cloud.hpp"
#include "pats/grasp/outcome.hpp"
#include "pats/grasp/plane_fit.hpp"

namespace pats::grasp {

/// \brief What is known of the held object, from its GraspProposal.
struct HeldObject {
  GraspType type = GraspType::Top;
  double tcpHeightAboveBottom = 0.0;  ///< m, TCP above the object's lowest point
  /// TCP orientation at the grasp as executed (columns x, y, z), in the frame of the place cloud.
  /// The release keeps it (nearest rotation if not exactly orthonormal), so the object stands as it
  /// stood at the grasp; callers may turn it about gravity only.
  Eigen::Matrix3d tcpOrientation = Eigen::Matrix3d::Identity();
  /// The object as a box fixed to the TCP (centre pose in the TCP frame, half extents in m;
  /// zero extents: unknown), for collision checks while it is carried and set down.
  Eigen::Isometry3d tcpFromBox = Eigen::Isometry3d::Identity();
  Eigen::Vector3d boxHalfExtents = Eigen::Vector3d::Zero();

  /// \brief From a proposal made in the same frame as the place cloud.
  static HeldObject fromProposal(const GraspProposal& proposal);
};

/// \brief Place parameters.
struct PlaceParams {
  int depthSearchRadius = 6;          ///< px, nearest valid point to the tap within this window
  double supportRadius = 0.04;        ///< m, cloud points this close to the target fit its surface
  int supportWindow = 30;             ///< px, window searched for those points
  std::size_t minSupportPoints = 30;  ///< fewer → rejection
  PlaneFitParams surfaceFit{0.008, 200, 0.999, 20, 3};
  double horizontalTolerance = 0.26;  ///< rad (15°), steeper surfaces are not horizontal
  double placeClearance = 0.01;       ///< m, the object's bottom is released this far above
  double lowerDistance = 0.12;        ///< m, straight lowering from the pre-place point
  double retreatDistance = 0.12;      ///< m, retreat backwards along the gripper axis
};

/// \brief A place proposal in the cloud's frame, metres.
struct PlaceProposal {
  Eigen::Vector3d targetPoint = Eigen::Vector3d::Zero();   ///< surface point under the tap
  Eigen::Vector3d surfaceNormal = Eigen::Vector3d::UnitZ();///< towards the camera
  double tiltAngle = 0.0;                                  ///< rad, surface normal vs up
  Eigen::Isometry3d tcpPose = Eigen::Isometry3d::Identity(); ///< TCP at release
  Eigen::Vector3d prePlacePoint = Eigen::Vector3d::Zero(); ///< TCP before lowering (above)
  Eigen::Vector3d retreatPoint = Eigen::Vector3d::Zero();  ///< TCP after opening and retreating
};

/// \brief Stateless place geometry; thread-safe.
class PlacePlanner {
 public:
  explicit PlacePlanner(PlaceParams params = {}) : params_(params) {}

  /// \brief Where and how to release `held` at the tapped `pixel` of `cloud`.
  /// \param gravity in the cloud's frame (any length > 0).
  /// The release pose keeps held.tcpOrientation; its TCP is tcpHeightAboveBottom + placeClearance
  /// above the target along -gravity.
  /// \return the proposal or a rejection ("no valid depth under the tap",
  ///         "target not on a horizontal surface (tilted 35°)", …).
  [[nodiscard]] Outcome<PlaceProposal> planPlace(const OrganizedCloud& cloud, Pixel pixel,
                                                 const Eigen::Vector3d& gravity,
                                                 const HeldObject& held) const;

  /// \brief The nearest valid pixel to `pixel` within `radius` (Chebyshev window), or {-1,-1}.
  [[nodiscard]] static Pixel nearestValidPixel(const OrganizedCloud& cloud, Pixel pixel, int radius);

  [[nodiscard]] const PlaceParams& params() const { return params_; }

 private:
  PlaceParams params_;
};

}  // namespace pats::grasp
