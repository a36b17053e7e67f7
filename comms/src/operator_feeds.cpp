#include "pats/comms/operator_feeds.hpp"

#include <cstdio>
#include <exception>
#include <utility>

#include "pats/comms/qos.hpp"
#include "pats/comms/session_conversion.hpp"

namespace pats::comms {

namespace {

/// Window of the rate estimate.
constexpr std::chrono::seconds kRateWindow{2};

void logToStderr(const std::string& line) {
  std::fprintf(stderr, "pats OperatorFeeds: %s\n", line.c_str());
}

/// The ROS name of a DDS topic name ("rt/camera/..." → "/camera/...").
std::string rosName(const std::string& dds_name) {
  return dds_name.rfind("rt/", 0) == 0 ? dds_name.substr(2) : dds_name;
}

}  // namespace

OperatorFeeds::OperatorFeeds(const Participant& participant, const TopicCatalog& topics,
                             OperatorFeedsOptions options)
    : options_(options),
      trackers_(kTopicCount),
      logSink_(logToStderr),
      colorReader_(participant, topics.colorImage(), sensorQos(),
                   [this](const msg::Image& m, const SampleMeta&) { onColor(m); }),
      cameraInfoReader_(participant, topics.colorCameraInfo(), latchedQos(),
                        [this](const msg::CameraInfo&, const SampleMeta&) { arrived(kCameraInfo); }),
      jointReader_(participant, topics.jointStates(), sensorQos(),
                   [this](const msg::JointState& m, const SampleMeta&) { onJoints(m); }),
      cloudReader_(participant, topics.cloudPreview(), sensorQos(),
                   [this](const msg::PointCloud2& m, const SampleMeta&) { onCloud(m); }),
      statusReader_(participant, topics.status(), statusQos(),
                    [this](const msg::ExecutorStatus&, const SampleMeta&) { arrived(kStatus); }) {
  // No callback can run before the readers exist, but the names are read under the lock anyway.
  std::lock_guard lock(mutex_);
  trackers_[kColor].topic = rosName(topics.colorImage());
  trackers_[kCameraInfo].topic = rosName(topics.colorCameraInfo());
  trackers_[kJoints].topic = rosName(topics.jointStates());
  trackers_[kCloud].topic = rosName(topics.cloudPreview());
  trackers_[kStatus].topic = rosName(topics.status());
}

OperatorFeeds::~OperatorFeeds() = default;

std::optional<ColorFrame> OperatorFeeds::latestColor() const {
  std::lock_guard lock(mutex_);
  return color_;
}

std::shared_ptr<const session::PreviewCloud> OperatorFeeds::latestCloud() const {
  std::lock_guard lock(mutex_);
  return cloud_;
}

std::optional<JointSnapshot> OperatorFeeds::latestJoints() const {
  std::lock_guard lock(mutex_);
  return joints_;
}

std::vector<TopicHealth> OperatorFeeds::health() const {
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard lock(mutex_);
  std::vector<TopicHealth> out;
  out.reserve(trackers_.size());
  for (const Tracker& t : trackers_) {
    TopicHealth h;
    h.topic = t.topic;
    h.samples = t.samples;
    h.dropped = t.dropped;
    h.lastDropReason = t.lastDropReason;
    std::size_t first = 0;  // the arrivals still inside the window
    while (first < t.recent.size() && now - t.recent[first] > kRateWindow) ++first;
    const std::size_t n = t.recent.size() - first;
    if (n >= 2) {
      const double span =
          std::chrono::duration<double>(t.recent.back() - t.recent[first]).count();
      if (span > 0) h.rateHz = static_cast<double>(n - 1) / span;
    }
    if (t.last) {
      h.ageSeconds = std::chrono::duration<double>(now - *t.last).count();
      h.stale = h.ageSeconds > options_.staleAfter;
    }
    out.push_back(std::move(h));
  }
  return out;
}

void OperatorFeeds::setWakeup(std::function<void()> wakeup) {
  std::lock_guard lock(wakeupMutex_);
  wakeup_ = std::move(wakeup);
}

void OperatorFeeds::setLogSink(FeedsLogSink sink) {
  std::lock_guard lock(sinkMutex_);
  logSink_ = std::move(sink);
}

void OperatorFeeds::arrived(TopicIndex topic) {
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard lock(mutex_);
  Tracker& t = trackers_[topic];
  ++t.samples;
  t.last = now;
  t.recent.push_back(now);
  while (!t.recent.empty() && now - t.recent.front() > kRateWindow) t.recent.pop_front();
}

void OperatorFeeds::drop(TopicIndex topic, const std::string& reason) {
  std::string line;
  {
    std::lock_guard lock(mutex_);
    Tracker& t = trackers_[topic];
    ++t.dropped;
    t.lastDropReason = reason;
    line = "dropped a sample of " + t.topic + ": " + reason;
  }
  std::lock_guard lock(sinkMutex_);
  if (logSink_) logSink_(line);
}

void OperatorFeeds::wake() {
  std::lock_guard lock(wakeupMutex_);
  if (wakeup_) wakeup_();
}

void OperatorFeeds::onColor(const msg::Image& image) {
  ColorFrame frame;
  try {
    frame.image = toBgrImage(image);
  } catch (const std::exception& e) {
    drop(kColor, e.what());
    return;
  }
  frame.stamp = timeNsFromMsg(image.header_.stamp_);
  frame.frameId = std::string(viewString(image.header_.frame_id_));
  {
    std::lock_guard lock(mutex_);
    color_ = std::move(frame);
  }
  arrived(kColor);
  wake();
}

void OperatorFeeds::onJoints(const msg::JointState& joints) {
  JointSnapshot snapshot;
  snapshot.stamp = timeNsFromMsg(joints.header_.stamp_);
  snapshot.names = viewStrings(joints.name_);
  const auto positions = viewSequence(joints.position_);
  snapshot.positions.assign(positions.begin(), positions.end());
  if (snapshot.names.size() != snapshot.positions.size()) {
    drop(kJoints, "JointState has " + std::to_string(snapshot.names.size()) + " names but " +
                      std::to_string(snapshot.positions.size()) + " positions");
    return;
  }
  {
    std::lock_guard lock(mutex_);
    joints_ = std::move(snapshot);
  }
  arrived(kJoints);
}

void OperatorFeeds::onCloud(const msg::PointCloud2& cloud) {
  std::shared_ptr<const session::PreviewCloud> preview;
  try {
    preview = std::make_shared<const session::PreviewCloud>(toPreviewCloud(cloud));
  } catch (const std::exception& e) {
    drop(kCloud, e.what());
    return;
  }
  {
    std::lock_guard lock(mutex_);
    cloud_ = std::move(preview);
  }
  arrived(kCloud);
  wake();
}

}  // namespace pats::comms
