#pragma once
/// \file
/// \brief The executor's status as one thread-safe value, and the rules by which it changes.
/// Every change is handed to the publish callback at once (under the board's lock, so
/// subscribers see changes in order); republish() repeats the last one.
///
/// Sequencing (requests are named by station and id, RequestRef):
/// - planning(r): kPlanning, phase kPlanning, current = r.
/// - proposed(r): kAwaitingConfirmation, phase kPlanning done, current = r.
/// - executing(r, phase, progress): kExecuting.
/// - finished(r, result, ...): current cleared; kIdle (kStopped for Result::kStopped);
///   phase kHolding / kDone on success, kFailed / kStopped otherwise, kNone after a rejection
///   or cancellation; last result / last request = r.
/// - rejected(r, message): only the last result (kRejected, r) changes; a request being
///   planned or executed is not disturbed (a confirm for a stale id must not change what the
///   arm is doing).
/// - latched(latch, station, command, message): the latch fields (and kStopped while latched);
///   released(message) clears them.

#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>

#include "pats/executor/vocabulary.hpp"

namespace pats::executor {

/// \brief What the executor reports about itself.
struct StatusValue {
  ExecutorState state = ExecutorState::kIdle;
  Phase phase = Phase::kNone;
  float progress = 0.0F;   ///< 0..1
  StationId ownerStation = common::kNoStation;  ///< of the current request
  std::string currentRequestId;
  bool holding = false;
  StationId lastStation = common::kNoStation;  ///< of the last result
  Result lastResult = Result::kNone;
  std::string lastRequestId;
  Latch latch = Latch::kNone;
  StationId latchStation = common::kNoStation;  ///< who stopped it, or the station lost
  std::uint64_t latchCommand = 0;               ///< the STOP that latched it (its echo)
  std::uint32_t queueLength = 0;                ///< requests waiting to be planned
  std::string message;
};

/// \brief Thread-safe; the callback runs on the thread making the change, under the lock (it
/// must not call back into the board).
class StatusBoard {
 public:
  using Publish = std::function<void(const StatusValue&)>;

  explicit StatusBoard(Publish publish);

  void planning(const RequestRef& request);
  void proposed(const RequestRef& request, std::string_view message);
  void executing(const RequestRef& request, Phase phase, float progress);
  /// \brief Progress of the running request (no-op when `request` is not current).
  void progress(const RequestRef& request, float progress);
  void finished(const RequestRef& request, Result result, std::string_view message, bool holding);
  void rejected(const RequestRef& request, std::string_view message);
  void setHolding(bool holding);
  /// \brief The executor refuses motion until released: why, who, which STOP.
  void latched(Latch latch, StationId station, std::uint64_t command, std::string_view message);
  /// \brief The latch is released.
  void released(std::string_view message);
  void setQueueLength(std::uint32_t length);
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
