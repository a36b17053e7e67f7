#pragma once
/// \file
/// \brief The short ring of recent camera clouds, looked up by their exact header stamp.
///
/// An operator freezes one camera frame and may refine the selection for a while before the
/// grasp request arrives, so the ring must find a cloud by a stamp that may be many frames
/// old. While the scene is still (the usual case: nothing moves while the operator selects),
/// consecutive clouds are nearly identical; the ring then keeps one cloud and records every
/// stamp it stood for, so a still scene costs one cloud however long the operator takes.
/// A changed cloud starts a new entry; beyond `capacity` entries the oldest is evicted (with
/// all its stamps).

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "pats/executor/camera_cloud.hpp"

namespace pats::executor {

/// \brief Ring settings.
struct CloudRingParams {
  /// Distinct clouds kept: 2 s of a scene that changes in every frame at 10 Hz (the arm
  /// settling at home after a place changes every cloud a little, and the operator's snapshot
  /// from then must still be found ~1 s later); ≈ 6 MB each at 640×480.
  std::size_t capacity = 20;
  std::size_t maxStampsPerEntry = 36000; ///< stamps remembered per cloud (1 h at 10 Hz)
  double duplicateTolerance = 0.003;     ///< m, see nearlyIdentical()
  double duplicateFraction = 0.995;      ///< share of pixels that must agree
};

/// \brief Thread-safe: push from the cloud intake thread, find from a worker.
class CloudRing {
 public:
  explicit CloudRing(CloudRingParams params = {});

  /// \brief Adds a cloud (its stampNs is the key). Returns true when it became a new entry,
  /// false when it was recorded as another stamp of the newest entry (nearly identical).
  /// A null cloud is ignored (returns false).
  bool push(std::shared_ptr<const CameraCloud> cloud);

  /// \brief The cloud recorded under `stamp_ns`, or null.
  std::shared_ptr<const CameraCloud> find(std::int64_t stamp_ns) const;
  /// \brief find(stamp_ns), waiting up to `timeout` while the ring has no cloud that new yet: a
  /// request about a snapshot can overtake its cloud (9.8 MB on its way, a small request
  /// fast). Returns as soon as the cloud is there, or a newer one came without it (null).
  std::shared_ptr<const CameraCloud> waitFor(std::int64_t stamp_ns, std::chrono::milliseconds timeout) const;
  /// \brief The newest cloud (its own stamp), or null when empty.
  std::shared_ptr<const CameraCloud> latest() const;
  /// \brief Oldest and newest stamp held, nullopt when empty.
  std::optional<std::pair<std::int64_t, std::int64_t>> stampRange() const;
  /// \brief Number of distinct clouds held.
  std::size_t size() const;

 private:
  struct Entry {
    std::shared_ptr<const CameraCloud> cloud;
    std::vector<std::int64_t> stamps;  ///< in arrival order
  };
  CloudRingParams params_;
  mutable std::mutex mutex_;
  mutable std::condition_variable pushed_;
  std::deque<Entry> entries_;  ///< oldest first
  std::shared_ptr<const CameraCloud> latest_;
  std::shared_ptr<const CameraCloud> findLocked(std::int64_t stamp_ns) const;
};

}  // namespace pats::executor
