#include "pats/executor/status_board.hpp"

#include <algorithm>
#include <utility>

namespace pats::executor {

StatusBoard::StatusBoard(Publish publish) : publish_(std::move(publish)) {}

void StatusBoard::planning(const RequestRef& request) {
  const std::lock_guard<std::mutex> lock(mutex_);
  value_.state = ExecutorState::kPlanning;
  value_.phase = Phase::kPlanning;
  value_.progress = 0.0F;
  value_.ownerStation = request.station;
  value_.currentRequestId = request.id;
  value_.message = "planning request " + request.id;
  publishLocked();
}

void StatusBoard::proposed(const RequestRef& request, std::string_view message) {
  const std::lock_guard<std::mutex> lock(mutex_);
  value_.state = ExecutorState::kAwaitingConfirmation;
  value_.phase = Phase::kPlanning;
  value_.progress = 0.0F;
  value_.ownerStation = request.station;
  value_.currentRequestId = request.id;
  value_.message = message;
  publishLocked();
}

void StatusBoard::executing(const RequestRef& request, Phase phase, float progress) {
  const std::lock_guard<std::mutex> lock(mutex_);
  value_.state = ExecutorState::kExecuting;
  value_.phase = phase;
  value_.progress = std::clamp(progress, 0.0F, 1.0F);
  value_.ownerStation = request.station;
  value_.currentRequestId = request.id;
  value_.message = toString(phase);
  publishLocked();
}

void StatusBoard::progress(const RequestRef& request, float progress) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (value_.currentRequestId != request.id || value_.ownerStation != request.station) return;
  const float clamped = std::clamp(progress, 0.0F, 1.0F);
  if (clamped == value_.progress) return;
  value_.progress = clamped;
  publishLocked();
}

void StatusBoard::finished(const RequestRef& request, Result result, std::string_view message, bool holding) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const bool succeeded = result == Result::kSucceeded;
  const bool stopped = result == Result::kStopped;
  value_.state = stopped || value_.latch != Latch::kNone ? ExecutorState::kStopped : ExecutorState::kIdle;
  if (succeeded) {
    value_.phase = holding ? Phase::kHolding : Phase::kDone;
    value_.progress = 1.0F;
  } else if (stopped) {
    value_.phase = Phase::kStopped;
  } else if (result == Result::kFailed) {
    value_.phase = Phase::kFailed;
  } else {
    value_.phase = Phase::kNone;
    value_.progress = 0.0F;
  }
  if (value_.currentRequestId == request.id && value_.ownerStation == request.station) {
    value_.currentRequestId.clear();
    value_.ownerStation = common::kNoStation;
  }
  value_.holding = holding;
  value_.lastStation = request.station;
  value_.lastResult = result;
  value_.lastRequestId = request.id;
  value_.message = message;
  publishLocked();
}

void StatusBoard::rejected(const RequestRef& request, std::string_view message) {
  const std::lock_guard<std::mutex> lock(mutex_);
  value_.lastStation = request.station;
  value_.lastResult = Result::kRejected;
  value_.lastRequestId = request.id;
  value_.message = message;
  publishLocked();
}

void StatusBoard::setHolding(bool holding) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (value_.holding == holding) return;
  value_.holding = holding;
  publishLocked();
}

void StatusBoard::latched(Latch latch, StationId station, std::uint64_t command, std::string_view message) {
  const std::lock_guard<std::mutex> lock(mutex_);
  value_.latch = latch;
  value_.latchStation = station;
  value_.latchCommand = command;
  if (value_.state != ExecutorState::kExecuting) value_.state = ExecutorState::kStopped;
  value_.message = message;
  publishLocked();
}

void StatusBoard::released(std::string_view message) {
  const std::lock_guard<std::mutex> lock(mutex_);
  value_.latch = Latch::kNone;
  value_.latchStation = common::kNoStation;
  value_.latchCommand = 0;
  if (value_.state == ExecutorState::kStopped) value_.state = ExecutorState::kIdle;
  value_.message = message;
  publishLocked();
}

void StatusBoard::setQueueLength(std::uint32_t length) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (value_.queueLength == length) return;
  value_.queueLength = length;
  publishLocked();
}

void StatusBoard::note(std::string_view message) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (value_.message == message) return;
  value_.message = message;
  publishLocked();
}

StatusValue StatusBoard::value() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return value_;
}

void StatusBoard::republish() {
  const std::lock_guard<std::mutex> lock(mutex_);
  publishLocked();
}

void StatusBoard::publishLocked() {
  if (publish_) publish_(value_);
}

}  // namespace pats::executor
