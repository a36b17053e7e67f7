#include "pats/executor/request_intake.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <utility>

namespace pats::executor {

namespace {

Rejection rejection(RejectCode code, std::string reason) { return Rejection{code, std::move(reason)}; }

double secondsBetween(std::int64_t a_ns, std::int64_t b_ns) {
  return static_cast<double>(b_ns - a_ns) * 1e-9;
}

}  // namespace

std::optional<Rejection> checkNotExpired(Clock::time_point expiry, Clock::time_point now) {
  if (now <= expiry) return std::nullopt;
  const double late = std::chrono::duration<double>(now - expiry).count();
  char text[160];
  std::snprintf(text, sizeof text, "the request expired %.1f s ago; nothing was done", late);
  return rejection(RejectCode::kExpired, text);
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
  out.rejection = rejection(RejectCode::kNoSnapshot, text);
  return out;
}

std::optional<Rejection> checkAgainstCloud(const GraspRequest& job, const CameraCloud& cloud) {
  if (job.mask.width != cloud.cloud.width || job.mask.height != cloud.cloud.height) {
    return rejection(RejectCode::kInvalid,
                     "the mask is " + std::to_string(job.mask.width) + "x" +
                         std::to_string(job.mask.height) + " but the camera cloud is " +
                         std::to_string(cloud.cloud.width) + "x" +
                         std::to_string(cloud.cloud.height));
  }
  if (!cloud.cloud.contains(job.pixel.u, job.pixel.v)) {
    return rejection(RejectCode::kInvalid,
                     "the grasp point lies outside the camera image");
  }
  return std::nullopt;
}

std::optional<Rejection> checkAgainstCloud(const PlaceRequest& job, const CameraCloud& cloud) {
  if (!cloud.cloud.contains(job.pixel.u, job.pixel.v)) {
    return rejection(RejectCode::kInvalid,
                     "the place point (" + std::to_string(job.pixel.u) + ", " +
                         std::to_string(job.pixel.v) + ") lies outside the " +
                         std::to_string(cloud.cloud.width) + "x" +
                         std::to_string(cloud.cloud.height) + " camera image");
  }
  return std::nullopt;
}

}  // namespace pats::executor
