#include "pats/executor/cloud_ring.hpp"

#include <algorithm>

namespace pats::executor {

CloudRing::CloudRing(CloudRingParams params) : params_(params) {
  if (params_.capacity == 0) params_.capacity = 1;
  if (params_.maxStampsPerEntry == 0) params_.maxStampsPerEntry = 1;
}

bool CloudRing::push(std::shared_ptr<const CameraCloud> cloud) {
  if (!cloud) return false;
  // The comparison reads two immutable clouds: do it outside the lock.
  std::shared_ptr<const CameraCloud> newest;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!entries_.empty()) newest = entries_.back().cloud;
  }
  const bool duplicate = newest && newest->frameId == cloud->frameId &&
                         nearlyIdentical(newest->cloud, cloud->cloud, params_.duplicateTolerance,
                                         params_.duplicateFraction);
  bool added = true;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    latest_ = cloud;
    if (duplicate && !entries_.empty() && entries_.back().cloud == newest) {
      auto& stamps = entries_.back().stamps;
      stamps.push_back(cloud->stampNs);
      if (stamps.size() > params_.maxStampsPerEntry) stamps.erase(stamps.begin());
      added = false;
    } else {
      entries_.push_back(Entry{cloud, {cloud->stampNs}});
      while (entries_.size() > params_.capacity) entries_.pop_front();
    }
  }
  pushed_.notify_all();
  return added;
}

std::shared_ptr<const CameraCloud> CloudRing::find(std::int64_t stamp_ns) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return findLocked(stamp_ns);
}

std::shared_ptr<const CameraCloud> CloudRing::waitFor(std::int64_t stamp_ns,
                                                      std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  std::shared_ptr<const CameraCloud> found;
  pushed_.wait_for(lock, timeout, [&] {
    found = findLocked(stamp_ns);
    return found != nullptr || (latest_ != nullptr && latest_->stampNs > stamp_ns);
  });
  return found;
}

std::shared_ptr<const CameraCloud> CloudRing::findLocked(std::int64_t stamp_ns) const {
  for (auto it = entries_.rbegin(); it != entries_.rend(); ++it) {
    if (std::find(it->stamps.rbegin(), it->stamps.rend(), stamp_ns) != it->stamps.rend()) {
      return it->cloud;
    }
  }
  return nullptr;
}

std::shared_ptr<const CameraCloud> CloudRing::latest() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return latest_;
}

std::optional<std::pair<std::int64_t, std::int64_t>> CloudRing::stampRange() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (entries_.empty()) return std::nullopt;
  std::int64_t lo = entries_.front().stamps.front();
  std::int64_t hi = lo;
  for (const auto& e : entries_) {
    for (const std::int64_t s : e.stamps) {
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
  }
  return std::make_pair(lo, hi);
}

std::size_t CloudRing::size() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

}  // namespace pats::executor
