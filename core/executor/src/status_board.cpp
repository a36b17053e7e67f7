#include "pats/executor/status_board.hpp"

#include <algorithm>
#include <utility>

namespace pats::executor {

StatusBoard::StatusBoard(Publish publish) : publish_(std::move(publish)) {}

void StatusBoard::planning(std::string_view id) {
  const std::lock_guard<std::mutex> lock(mutex_);
  value_.state = ExecutorState::kPlanning;
  value_.phase = Phase::kPlanning;
  value_.progress = 0.0F;
  value_.currentRequestId = id;
  value_.message = "planning request ";
  value_.message += id;
  publishLocked();
}

void StatusBoard::proposed(std::string_view id, std::string_view message) {
  const std::lock_guard<std::mutex> lock(mutex_);
  value_.state = ExecutorState::kAwaitingConfirmation;
  value_.phase = Phase::kPlanning;
  value_.progress = 0.0F;
  value_.currentRequestId = id;
  value_.message = message;
  publishLocked();
}

void StatusBoard::executing(std::string_view id, Phase phase, float progress) {
  const std::lock_guard<std::mutex> lock(mutex_);
  value_.state = ExecutorState::kExecuting;
  value_.phase = phase;
  value_.progress = std::clamp(progress, 0.0F, 1.0F);
  value_.currentRequestId = id;
  value_.message = toString(phase);
  publishLocked();
}

void StatusBoard::progress(std::string_view id, float progress) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (value_.currentRequestId != id) return;
  const float clamped = std::clamp(progress, 0.0F, 1.0F);
  if (clamped == value_.progress) return;
  value_.progress = clamped;
  publishLocked();
}

void StatusBoard::finished(std::string_view id, Result result, std::string_view message,
                           bool holding) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const bool succeeded = result == Result::kSucceeded;
  const bool stopped = result == Result::kStopped;
  value_.state = stopped ? ExecutorState::kStopped
                         : ExecutorState::kIdle;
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
  value_.currentRequestId.clear();
  value_.holding = holding;
  value_.lastResult = result;
  value_.lastRequestId = id;
  value_.message = message;
  publishLocked();
}

void StatusBoard::rejected(std::string_view id, std::string_view message) {
  const std::lock_guard<std::mutex> lock(mutex_);
  value_.lastResult = Result::kRejected;
  value_.lastRequestId = id;
  value_.message = message;
  publishLocked();
}

void StatusBoard::setHolding(bool holding) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (value_.holding == holding) return;
  value_.holding = holding;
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
