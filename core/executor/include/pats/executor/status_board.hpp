#pragma once
/// \file
/// \brief The executor's status (pats_msgs/ExecutorStatus) as one thread-safe value, and the
/// rules by which it changes. Every change is handed to the publish callback at once (under
/// the board's lock, so subscribers see changes in order); republish() repeats the last one.
///
/// Sequencing (phase strings of comms/executor_protocol.hpp):
/// - planning(id): STATE_PLANNING, phase "planning", current = id.
/// - proposed(id): STATE_AWAITING_CONFIRMATION, phase "planning" done, current = id.
/// - executing(id, phase, progress): STATE_EXECUTING.
/// - finished(id, result, ...): current cleared; STATE_IDLE (STATE_STOPPED for
///   RESULT_STOPPED); phase "holding" / "done" on success, "failed" / "stopped" otherwise,
///   empty after a rejection or cancellation; last_result / last_request_id set.
/// - rejected(id, message): only last_result = REJECTED / last_request_id = id change; a
///   request being planned or executed is not disturbed (a confirm for a stale id must not
///   change what the arm is doing).

#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>

namespace pats::executor {

/// \brief The content of an ExecutorStatus sample (constants as in ExecutorStatus.msg).
struct StatusValue {
  std::uint8_t state = 0;  ///< STATE_*
  std::string phase;
  float progress = 0.0F;   ///< 0..1
  std::string currentRequestId;
  bool holding = false;
  std::uint8_t lastResult = 0;  ///< RESULT_*
  std::string lastRequestId;
  std::string message;
};

/// \brief Thread-safe; the callback runs on the thread making the change, under the lock (it
/// must not call back into the board).
class StatusBoard {
 public:
  using Publish = std::function<void(const StatusValue&)>;
  explicit StatusBoard(Publish publish);

  void planning(std::string_view id);
  void proposed(std::string_view id, std::string_view message);
  void executing(std::string_view id, std::string_view phase, float progress);
  /// \brief Progress of the running request (no-op when `id` is not current).
  void progress(std::string_view id, float progress);
  void finished(std::string_view id, std::uint8_t result, std::string_view message, bool holding);
  void rejected(std::string_view id, std::string_view message);
  void setHolding(bool holding);
  /// \brief A message without a state change (e.g. "waiting for the camera pose").
  void note(std::string_view message);

  StatusValue value() const;
  void republish();

 private:
  void publishLocked();
  Publish publish_;
  mutable std::mutex mutex_;
  StatusValue value_;
};

}  // namespace pats::executor
