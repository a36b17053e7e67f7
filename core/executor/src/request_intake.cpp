#include "pats/executor/request_intake.hpp"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "pats/comms/executor_protocol.hpp"
#include "pats/comms/pose_conversion.hpp"
#include "pats/executor/trajectory_building.hpp"

namespace pats::executor {

namespace {

comms::Rejection rejection(std::uint8_t code, std::string reason) {
  return comms::Rejection{code, std::move(reason)};
}

// The mask's bytes (checkGraspRequest has validated it as mono8 of step × height bytes).
grasp::Mask copyMask(const comms::msg::Image& image) {
  grasp::Mask mask;
  mask.width = static_cast<int>(image.width_);
  mask.height = static_cast<int>(image.height_);
  mask.data.resize(static_cast<std::size_t>(image.width_) * image.height_);
  const auto data = comms::viewSequence(image.data_);
  if (image.step_ < image.width_ ||
      data.size() < static_cast<std::size_t>(image.step_) * image.height_) {
    throw std::invalid_argument("mask step or data length does not match its size");
  }
  for (std::uint32_t row = 0; row < image.height_; ++row) {
    std::memcpy(mask.data.data() + static_cast<std::size_t>(row) * image.width_,
                data.data() + static_cast<std::size_t>(row) * image.step_, image.width_);
  }
  return mask;
}

double secondsBetween(std::int64_t a_ns, std::int64_t b_ns) {
  return static_cast<double>(b_ns - a_ns) * 1e-9;
}

}  // namespace

GraspJob takeGraspRequest(const comms::msg::GraspRequest& request, comms::Clock::time_point now) {
  GraspJob job;
  job.id = std::string(comms::viewString(request.request_id_));
  job.expiry = comms::toTimePoint(request.expiry_);
  job.snapshotNs = stampNanoseconds(request.snapshot_stamp_);
  job.pixel = grasp::Pixel{static_cast<int>(request.pixel_u_), static_cast<int>(request.pixel_v_)};
  job.invalid = comms::checkGraspRequest(request, now);
  if (!job.invalid) {
    try {
      job.mask = copyMask(request.mask_);
    } catch (const std::exception& error) {
      job.invalid = rejection(pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_,
                              std::string("the mask cannot be read: ") + error.what());
    }
  }
  return job;
}

PlaceJob takePlaceRequest(const comms::msg::PlaceRequest& request, comms::Clock::time_point now) {
  PlaceJob job;
  job.id = std::string(comms::viewString(request.request_id_));
  job.graspRequestId = std::string(comms::viewString(request.grasp_request_id_));
  job.expiry = comms::toTimePoint(request.expiry_);
  job.snapshotNs = stampNanoseconds(request.snapshot_stamp_);
  job.pixel = grasp::Pixel{static_cast<int>(request.pixel_u_), static_cast<int>(request.pixel_v_)};
  job.invalid = comms::checkPlaceRequest(request, now);
  return job;
}

std::optional<comms::Rejection> checkNotExpired(comms::Clock::time_point expiry,
                                                comms::Clock::time_point now) {
  if (now <= expiry) return std::nullopt;
  const double late = std::chrono::duration<double>(now - expiry).count();
  char text[160];
  std::snprintf(text, sizeof text, "the request expired %.1f s ago; nothing was done", late);
  return rejection(pats_msgs_msg_dds__Plan_Constants_REJECT_EXPIRED_, text);
}

PairedCloud pairWithCloud(std::int64_t snapshot_ns, const CloudRing& ring) {
  PairedCloud out;
  out.cloud = ring.find(snapshot_ns);
  if (out.cloud) return out;
  const auto range = ring.stampRange();
  char text[240];
  if (!range) {
    std::snprintf(text, sizeof text,
                  "no camera cloud has arrived yet: the executor cannot see the scene of this "
                  "snapshot (is the depth camera publishing?)");
  } else if (snapshot_ns < range->first) {
    std::snprintf(text, sizeof text,
                  "the snapshot is too old: its cloud was dropped (the executor keeps clouds "
                  "back to %.1f s before the newest); take a new snapshot",
                  secondsBetween(range->first, range->second));
  } else {
    std::snprintf(text, sizeof text,
                  "no camera cloud with the snapshot's stamp (%.3f s %s the newest); take a new "
                  "snapshot",
                  std::abs(secondsBetween(snapshot_ns, range->second)),
                  snapshot_ns > range->second ? "after" : "before");
  }
  out.rejection = rejection(pats_msgs_msg_dds__Plan_Constants_REJECT_NO_SNAPSHOT_, text);
  return out;
}

std::optional<comms::Rejection> checkAgainstCloud(const GraspJob& job, const CameraCloud& cloud) {
  if (job.mask.width != cloud.cloud.width || job.mask.height != cloud.cloud.height) {
    return rejection(pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_,
                     "the mask is " + std::to_string(job.mask.width) + "x" +
                         std::to_string(job.mask.height) + " but the camera cloud is " +
                         std::to_string(cloud.cloud.width) + "x" +
                         std::to_string(cloud.cloud.height));
  }
  if (!cloud.cloud.contains(job.pixel.u, job.pixel.v)) {
    return rejection(pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_,
                     "the grasp point lies outside the camera image");
  }
  return std::nullopt;
}

std::optional<comms::Rejection> checkAgainstCloud(const PlaceJob& job, const CameraCloud& cloud) {
  if (!cloud.cloud.contains(job.pixel.u, job.pixel.v)) {
    return rejection(pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_,
                     "the place point (" + std::to_string(job.pixel.u) + ", " +
                         std::to_string(job.pixel.v) + ") lies outside the " +
                         std::to_string(cloud.cloud.width) + "x" +
                         std::to_string(cloud.cloud.height) + " camera image");
  }
  return std::nullopt;
}

comms::Message<comms::msg::Plan> makeProposal(const std::string& id, const ProposalContent& content,
                                              comms::Clock::time_point expiry,
                                              const motion::Trajectory& transit,
                                              const std::vector<std::string>& joint_names,
                                              comms::Clock::time_point now) {
  comms::Message<comms::msg::Plan> plan;
  comms::setHeader(plan->header_, now, comms::protocol::kBaseFrame);
  comms::assignString(plan->request_id_, id);
  plan->kind_ = content.kind;
  plan->accepted_ = true;
  plan->reject_code_ = pats_msgs_msg_dds__Plan_Constants_REJECT_NONE_;
  plan->expiry_ = comms::toTimeMsg(expiry);
  plan->pose_ = comms::toPoseMsg(content.pose);
  plan->approach_type_ = content.approachType;
  plan->width_ = content.width;
  plan->approach_ = comms::toVector3Msg(content.approach.normalized());
  plan->approach_distance_ = content.approachDistance;
  fillJointTrajectory(plan->trajectory_, transit, joint_names, now, comms::protocol::kBaseFrame);
  return plan;
}

}  // namespace pats::executor
