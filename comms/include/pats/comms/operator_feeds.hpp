#pragma once
/// \file
/// \brief The operator station's live inputs over DDS: the latest colour frame, cloud preview
/// and joint state, and the health (rate, age, staleness) of the topics the operator relies on.
///
/// Topics (TopicCatalog names) and QoS (comms/qos.hpp), as INTERFACES.md gives them:
/// - `/camera/color/image_raw` (sensorQos): rgb8 or bgr8 → BGR cv::Mat (ColorFrame);
/// - `/camera/color/camera_info` (latchedQos): health only;
/// - `/joint_states` (sensorQos): JointSnapshot;
/// - `<robot>/cloud_preview` (sensorQos): organized PointCloud2 (x, y, z FLOAT32, optional rgb,
///   any point_step) → session::PreviewCloud via point_cloud_conversion.hpp;
/// - `<robot>/status` (statusQos): health only (DdsRobotLink consumes the content).
/// A malformed sample (unsupported encoding, inconsistent sizes, missing fields, names and
/// positions of different lengths) is dropped: counted in TopicHealth::dropped, the reason in
/// TopicHealth::lastDropReason and handed to the log sink; the previous value stays the latest.
///
/// Threading: samples are converted on Cyclone's threads (for a writer in the same process, on
/// the writing thread); every accessor is thread-safe and returns a copy (or a shared immutable
/// cloud). The destructor waits for callbacks in progress; afterwards no wakeup runs.

#include <opencv2/core/mat.hpp>

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "pats/comms/messages.hpp"
#include "pats/comms/participant.hpp"
#include "pats/comms/reader.hpp"
#include "pats/comms/topic_names.hpp"
#include "pats/session/preview_cloud.hpp"
#include "pats/session/snapshot.hpp"

namespace pats::comms {

struct ColorFrame {
  session::TimeNs stamp = 0;  ///< image header stamp (the snapshot stamp of a later request)
  std::string frameId;        ///< image header frame (the camera optical frame)
  cv::Mat image;              ///< CV_8UC3, BGR, owned
};

struct JointSnapshot {
  session::TimeNs stamp = 0;
  std::vector<std::string> names;
  std::vector<double> positions;  ///< rad (revolute) or m (prismatic), one per name
};

struct TopicHealth {
  std::string topic;  ///< ROS name, e.g. "/camera/color/image_raw"
  double rateHz = 0;  ///< valid samples over the last ~2 s (0 with fewer than two)
  double ageSeconds = std::numeric_limits<double>::infinity();  ///< since the last valid sample
  std::uint64_t samples = 0;  ///< valid samples so far
  bool stale = true;          ///< no valid sample within OperatorFeedsOptions::staleAfter
  std::uint64_t dropped = 0;  ///< malformed samples so far
  std::string lastDropReason;
};

struct OperatorFeedsOptions {
  double staleAfter = 1.0;  ///< s without a sample after which a topic is stale
};

/// One line per dropped sample (called on Cyclone's threads; must not throw).
using FeedsLogSink = std::function<void(const std::string& line)>;

class OperatorFeeds {
 public:
  /// `participant` and `topics` are borrowed and must outlive the feeds.
  /// \throws DdsError if a reader cannot be created.
  OperatorFeeds(const Participant& participant, const TopicCatalog& topics,
                OperatorFeedsOptions options = {});
  ~OperatorFeeds();
  OperatorFeeds(const OperatorFeeds&) = delete;
  OperatorFeeds& operator=(const OperatorFeeds&) = delete;

  std::optional<ColorFrame> latestColor() const;
  /// The latest /pats/cloud_preview, nullptr if none arrived yet.
  std::shared_ptr<const session::PreviewCloud> latestCloud() const;
  std::optional<JointSnapshot> latestJoints() const;
  /// Colour image, camera info, joint states, cloud preview, executor status (in this order).
  std::vector<TopicHealth> health() const;
  /// Called (on Cyclone's threads) after a new colour frame or cloud preview was stored.
  /// Replacing it waits for a call in progress; the callback must not call setWakeup.
  void setWakeup(std::function<void()> wakeup);
  /// Where drop reasons go (default: one line on stderr).
  void setLogSink(FeedsLogSink sink);

 private:
  /// Arrival statistics of one topic (guarded by OperatorFeeds::mutex_).
  struct Tracker {
    std::string topic;
    std::deque<std::chrono::steady_clock::time_point> recent;  ///< arrivals in the window
    std::optional<std::chrono::steady_clock::time_point> last;
    std::uint64_t samples = 0;
    std::uint64_t dropped = 0;
    std::string lastDropReason;
  };
  enum TopicIndex { kColor, kCameraInfo, kJoints, kCloud, kStatus, kTopicCount };

  void arrived(TopicIndex topic);
  void drop(TopicIndex topic, const std::string& reason);
  void wake();
  void onColor(const msg::Image& image);
  void onJoints(const msg::JointState& joints);
  void onCloud(const msg::PointCloud2& cloud);

  OperatorFeedsOptions options_;
  mutable std::mutex mutex_;  ///< guards the latest values and the trackers
  std::optional<ColorFrame> color_;
  std::shared_ptr<const session::PreviewCloud> cloud_;
  std::optional<JointSnapshot> joints_;
  std::vector<Tracker> trackers_;

  std::mutex sinkMutex_;
  FeedsLogSink logSink_;
  std::mutex wakeupMutex_;
  std::function<void()> wakeup_;

  // Declared last: destroyed first, so no callback touches the state above once it goes.
  Reader<msg::Image> colorReader_;
  Reader<msg::CameraInfo> cameraInfoReader_;
  Reader<msg::JointState> jointReader_;
  Reader<msg::PointCloud2> cloudReader_;
  Reader<msg::ExecutorStatus> statusReader_;
};

}  // namespace pats::comms
