#include "pats/executor/status_board.hpp"

#include <algorithm>
#include <utility>

#include "pats/comms/executor_protocol.hpp"
#include "pats/comms/messages.hpp"

namespace pats::executor {

namespace protocol = comms::protocol;

StatusBoard::StatusBoard(Publish publish) : publish_(std::move(publish)) {
  value_.state = pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_IDLE_;
  value_.lastResult = pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_NONE_;
}

void StatusBoard::planning(std::string_view id) {
  const std::lock_guard<std::mutex> lock(mutex_);
  value_.state = pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_PLANNING_;
  value_.phase = protocol::kPlanningPhase;
  value_.progress = 0.0F;
  value_.currentRequestId = id;
  value_.message = "planning request ";
  value_.message += id;
  publishLocked();
}

void StatusBoard::proposed(std::string_view id, std::string_view message) {
  const std::lock_guard<std::mutex> lock(mutex_);
  value_.state = pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_AWAITING_CONFIRMATION_;
  value_.phase = protocol::kPlanningPhase;
  value_.progress = 0.0F;
  value_.currentRequestId = id;
  value_.message = message;
  publishLocked();
}

void StatusBoard::executing(std::string_view id, std::string_view phase, float progress) {
  const std::lock_guard<std::mutex> lock(mutex_);
  value_.state = pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_EXECUTING_;
  value_.phase = phase;
  value_.progress = std::clamp(progress, 0.0F, 1.0F);
  value_.currentRequestId = id;
  value_.message = phase;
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

void StatusBoard::finished(std::string_view id, std::uint8_t result, std::string_view message,
                           bool holding) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const bool succeeded = result == pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_SUCCEEDED_;
  const bool stopped = result == pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_STOPPED_;
  value_.state = stopped ? pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_STOPPED_
                         : pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_IDLE_;
  if (succeeded) {
    value_.phase = holding ? protocol::kHoldingPhase : protocol::kDonePhase;
    value_.progress = 1.0F;
  } else if (stopped) {
    value_.phase = protocol::kStoppedPhase;
  } else if (result == pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_FAILED_) {
    value_.phase = protocol::kFailedPhase;
  } else {
    value_.phase.clear();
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
  value_.lastResult = pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_REJECTED_;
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
