#include "pats/comms/dds_robot_link.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <utility>
#include <vector>

#include "pats/comms/dds_error.hpp"
#include "pats/comms/executor_protocol.hpp"
#include "pats/comms/qos.hpp"
#include "pats/comms/session_conversion.hpp"
#include "pats/session/clock.hpp"

namespace pats::comms {

namespace {

constexpr std::uint8_t kConfirm = pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_;
constexpr std::uint8_t kCancel = pats_msgs_msg_dds__Command_Constants_ACTION_CANCEL_;
constexpr std::uint8_t kStop = pats_msgs_msg_dds__Command_Constants_ACTION_STOP_;
constexpr std::uint8_t kResultNone = pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_NONE_;

session::TimeNs wallNow() { return session::SystemClock().now(); }

void logToStderr(const std::string& line) {
  std::fprintf(stderr, "pats DdsRobotLink: %s\n", line.c_str());
}

/// Runs `write`, turning any failure into a LinkError naming `what`.
template <class Write>
void sendOrThrow(const char* what, Write&& write) {
  try {
    write();
  } catch (const std::exception& e) {
    std::string text = "cannot send the ";
    text += what;
    text += ": ";
    text += e.what();
    throw session::LinkError(text);
  }
}

}  // namespace

DdsRobotLink::DdsRobotLink(const Participant& participant, const TopicCatalog& topics)
    : logSink_(logToStderr),
      graspWriter_(participant, topics.graspRequest(), commandQos()),
      placeWriter_(participant, topics.placeRequest(), commandQos()),
      commandWriter_(participant, topics.command(), commandQos()),
      planReader_(participant, topics.plan(), reliableQos(),
                  [this](const msg::Plan& plan, const SampleMeta&) { onPlan(plan); }),
      statusReader_(participant, topics.status(), statusQos(),
                    [this](const msg::ExecutorStatus& s, const SampleMeta&) { onStatus(s); }) {}

DdsRobotLink::~DdsRobotLink() = default;

void DdsRobotLink::remember(session::RequestId id, session::RequestKind kind,
                            session::TimeNs sentAt) {
  std::lock_guard lock(mutex_);
  SentRequest record;
  record.kind = kind;
  record.sentAt = sentAt;
  record.sentSteady = std::chrono::steady_clock::now();
  if (requests_.insert_or_assign(id, record).second) requestOrder_.push_back(id);
  while (requestOrder_.size() > kRememberedRequests) {
    requests_.erase(requestOrder_.front());
    requestOrder_.pop_front();
  }
}

void DdsRobotLink::forget(session::RequestId id) {
  std::lock_guard lock(mutex_);
  requests_.erase(id);
  requestOrder_.erase(std::remove(requestOrder_.begin(), requestOrder_.end(), id),
                      requestOrder_.end());
}

void DdsRobotLink::sendGrasp(const session::GraspRequest& request) {
  const session::TimeNs now = wallNow();
  Message<msg::GraspRequest> sample;
  sendOrThrow("grasp request", [&] { sample = toGraspRequestMsg(request, now); });
  // Remembered before writing: an executor in this process may answer within write().
  remember(request.id, session::RequestKind::kGrasp, now);
  try {
    sendOrThrow("grasp request", [&] { graspWriter_.write(*sample); });
  } catch (...) {
    forget(request.id);
    throw;
  }
  std::lock_guard lock(mutex_);
  ++counters_.graspsSent;
}

void DdsRobotLink::sendPlace(const session::PlaceRequest& request) {
  const session::TimeNs now = wallNow();
  Message<msg::PlaceRequest> sample;
  sendOrThrow("place request", [&] { sample = toPlaceRequestMsg(request, now); });
  remember(request.id, session::RequestKind::kPlace, now);
  try {
    sendOrThrow("place request", [&] { placeWriter_.write(*sample); });
  } catch (...) {
    forget(request.id);
    throw;
  }
  std::lock_guard lock(mutex_);
  ++counters_.placesSent;
}

void DdsRobotLink::sendCommand(std::uint8_t action, session::RequestId id, const char* what) {
  const session::TimeNs now = wallNow();
  sendOrThrow(what, [&] {
    const Message<msg::Command> command = toCommandMsg(action, id, now, now + kCommandTimeToLive);
    commandWriter_.write(*command);
  });
  std::lock_guard lock(mutex_);
  ++counters_.commandsSent;
}

void DdsRobotLink::confirm(session::RequestId id) { sendCommand(kConfirm, id, "confirm"); }
void DdsRobotLink::cancel(session::RequestId id) { sendCommand(kCancel, id, "cancel"); }
void DdsRobotLink::stop() { sendCommand(kStop, session::kNoRequest, "stop"); }

std::optional<session::RobotMessage> DdsRobotLink::poll() {
  std::lock_guard lock(mutex_);
  if (inbox_.empty()) return std::nullopt;
  session::RobotMessage message = std::move(inbox_.front());
  inbox_.pop_front();
  return message;
}

void DdsRobotLink::setWakeup(std::function<void()> wakeup) {
  std::lock_guard lock(wakeupMutex_);
  wakeup_ = std::move(wakeup);
}

void DdsRobotLink::setLogSink(LinkLogSink sink) {
  std::lock_guard lock(sinkMutex_);
  logSink_ = std::move(sink);
}

bool DdsRobotLink::executorAlive() const {
  return statusReader_.livelinessStatus().alive_count > 0;
}

bool DdsRobotLink::requestsMatched() const {
  return graspWriter_.matchedReaders() > 0 && placeWriter_.matchedReaders() > 0 &&
         commandWriter_.matchedReaders() > 0;
}

std::optional<double> DdsRobotLink::lastRoundTripMs() const {
  std::lock_guard lock(mutex_);
  return roundTripMs_;
}

LinkCounters DdsRobotLink::counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

void DdsRobotLink::onPlan(const msg::Plan& plan) {
  // Every path ends in one locked section that counts the sample together with its effect, so
  // a reader of counters() sees the message queued once the sample is counted.
  if (!protocol::requestIdFromWire(viewString(plan.request_id_))) {
    std::lock_guard lock(mutex_);
    ++counters_.plansReceived;
    ++counters_.foreign;
    return;
  }
  session::Proposal proposal;
  try {
    proposal = toProposal(plan);
  } catch (const std::exception& e) {
    drop(std::string("Plan for request '") + std::string(viewString(plan.request_id_)) +
             "': " + e.what(),
         &LinkCounters::plansReceived);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    const auto it = requests_.find(proposal.requestId);
    if (it != requests_.end()) {
      SentRequest& sent = it->second;
      const session::TimeNs planned = timeNsFromMsg(plan.header_.stamp_);
      proposal.planningTime = std::max(0.0, static_cast<double>(planned - sent.sentAt) * 1e-9);
      if (!sent.planned) {
        sent.planned = true;
        roundTripMs_ = std::chrono::duration<double, std::milli>(
                           std::chrono::steady_clock::now() - sent.sentSteady)
                           .count();
      }
    }
    inbox_.push_back(std::move(proposal));
    ++counters_.plansReceived;
  }
  wake();
}

void DdsRobotLink::onStatus(const msg::ExecutorStatus& status) {
  session::RobotStatus robotStatus;
  try {
    robotStatus = toRobotStatus(status);
  } catch (const std::exception& e) {
    drop(std::string("ExecutorStatus: ") + e.what(), &LinkCounters::statusesReceived);
    return;
  }
  const bool names_result = status.last_result_ != kResultNone;
  const std::optional<std::uint64_t> id =
      protocol::requestIdFromWire(viewString(status.last_request_id_));
  const std::optional<session::Outcome> outcome = outcomeFromWire(status.last_result_);
  if (names_result && !outcome) {
    drop("ExecutorStatus last_result " + std::to_string(status.last_result_) + " is unknown",
         &LinkCounters::statusesReceived);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    ++counters_.statusesReceived;
    inbox_.push_back(robotStatus);
    if (names_result && !id) ++counters_.foreign;  // another client's request
    const auto it = (names_result && id) ? requests_.find(*id) : requests_.end();
    if (it != requests_.end() && !it->second.finished) {
      it->second.finished = true;
      inbox_.push_back(session::RobotResult{*id, it->second.kind, *outcome, status.holding_,
                                            robotStatus.message});
    }
  }
  wake();
}

void DdsRobotLink::drop(std::string reason, std::uint64_t LinkCounters::*received) {
  {
    std::lock_guard lock(mutex_);
    ++(counters_.*received);
    ++counters_.dropped;
    counters_.lastDropReason = reason;
  }
  std::lock_guard lock(sinkMutex_);
  if (logSink_) logSink_("dropped " + reason);
}

void DdsRobotLink::wake() {
  std::lock_guard lock(wakeupMutex_);
  if (wakeup_) wakeup_();
}

}  // namespace pats::comms
