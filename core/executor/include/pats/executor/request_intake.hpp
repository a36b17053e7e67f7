#pragma once
/// \file
/// \brief Grasp and place requests taken off the wire: copied out of the DDS sample (the
/// listener's reference dies with the call), checked, and paired with their cloud; the Plan
/// messages that answer them.
///
/// Reject codes (Plan.msg): expired → REJECT_EXPIRED; empty id, malformed mask, pixel outside
/// → REJECT_INVALID (comms::checkGraspRequest); no cloud with the snapshot stamp →
/// REJECT_NO_SNAPSHOT; a mask not of the cloud's size → REJECT_INVALID.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "pats/executor/camera_cloud.hpp"
#include "pats/executor/cloud_ring.hpp"
#include "pats/comms/message.hpp"
#include "pats/comms/request_validation.hpp"
#include "pats/comms/time_conversion.hpp"
#include "pats/grasp/organized_cloud.hpp"
#include "pats/motion/time_parameterization.hpp"

namespace pats::executor {

/// \brief A grasp request as the planner works on it. `invalid` holds the rejection found
/// when it was taken (the rest may then be incomplete).
struct GraspJob {
  std::string id;
  comms::Clock::time_point expiry;
  std::int64_t snapshotNs = 0;
  grasp::Pixel pixel;
  grasp::Mask mask;  ///< 0 / nonzero, the snapshot's size
  std::optional<comms::Rejection> invalid;
};

/// \brief A place request as the planner works on it.
struct PlaceJob {
  std::string id;
  std::string graspRequestId;
  comms::Clock::time_point expiry;
  std::int64_t snapshotNs = 0;
  grasp::Pixel pixel;
  std::optional<comms::Rejection> invalid;
};

/// \brief Copies and checks a grasp request (never throws on a malformed sample).
GraspJob takeGraspRequest(const comms::msg::GraspRequest& request, comms::Clock::time_point now);
/// \brief Copies and checks a place request (never throws on a malformed sample).
PlaceJob takePlaceRequest(const comms::msg::PlaceRequest& request, comms::Clock::time_point now);

/// \brief REJECT_EXPIRED with a reason if `now` is past `expiry`.
std::optional<comms::Rejection> checkNotExpired(comms::Clock::time_point expiry,
                                                comms::Clock::time_point now);

/// \brief The cloud of the snapshot, or REJECT_NO_SNAPSHOT with what the ring holds.
struct PairedCloud {
  std::shared_ptr<const CameraCloud> cloud;
  std::optional<comms::Rejection> rejection;
};
PairedCloud pairWithCloud(std::int64_t snapshot_ns, const CloudRing& ring);

/// \brief REJECT_INVALID when the mask or pixel does not fit the cloud.
std::optional<comms::Rejection> checkAgainstCloud(const GraspJob& job, const CameraCloud& cloud);
std::optional<comms::Rejection> checkAgainstCloud(const PlaceJob& job, const CameraCloud& cloud);

/// \brief What an accepted Plan proposes (base frame, metres).
struct ProposalContent {
  std::uint8_t kind = 0;          ///< Plan KIND_*
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< TCP at grasp / release
  std::uint8_t approachType = 0;  ///< Plan APPROACH_*
  double width = 0.0;
  Eigen::Vector3d approach = -Eigen::Vector3d::UnitZ();  ///< unit
  double approachDistance = 0.0;
};

/// \brief An accepted Plan for `id` with `transit` (the timed motion to the pre-grasp /
/// pre-place, joints named `joint_names`), frame "base".
comms::Message<comms::msg::Plan> makeProposal(const std::string& id, const ProposalContent& content,
                                              comms::Clock::time_point expiry,
                                              const motion::Trajectory& transit,
                                              const std::vector<std::string>& joint_names,
                                              comms::Clock::time_point now);

}  // namespace pats::executor
