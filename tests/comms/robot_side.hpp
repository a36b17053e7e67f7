#pragma once
// The robot end of a session::RobotLink, as a workflow scenario drives it, in two flavours:
// - FakeRobotSide: the session tests' in-memory FakeRobotLink (messages pushed directly);
// - DdsRobotSide: a DdsRobotLink on one participant and, on a second participant in the same
//   process, a scripted robot that reads grasp_request / place_request / command and writes
//   plan / status with the pats_msgs types (real Cyclone over the loopback config).
// A scenario written against RobotSide runs unchanged on both.

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "pats/comms/dds_environment.hpp"
#include "pats/comms/dds_robot_link.hpp"
#include "pats/comms/executor_protocol.hpp"
#include "pats/comms/participant.hpp"
#include "pats/comms/reader.hpp"
#include "pats/comms/session_conversion.hpp"
#include "pats/comms/topic_names.hpp"
#include "pats/comms/writer.hpp"
#include "pats/session/clock.hpp"
#include "pats/session/testing/fake_robot_link.hpp"

namespace pats::comms::testing {

/// What the operator side sent, as the robot received it.
struct Received {
  std::vector<session::GraspRequest> grasps;
  std::vector<session::PlaceRequest> places;
  std::vector<session::RequestId> confirms;
  std::vector<session::RequestId> cancels;
  int stops = 0;
  int resumes = 0;
};

class RobotSide {
 public:
  virtual ~RobotSide() = default;
  virtual session::RobotLink& link() = 0;
  /// Robot → operator.
  virtual void propose(const session::Proposal& proposal) = 0;
  virtual void report(const session::RobotStatus& status) = 0;
  /// The end of a request (over DDS: a status naming it in last_request_id / last_result).
  virtual void finish(const session::RobotResult& result) = 0;
  /// Returns once everything sent either way has reached the other end (queued in the link,
  /// recorded by the robot). Fails the test after a generous deadline.
  virtual void sync() = 0;
  /// What the robot received so far (call sync() first).
  virtual Received received() const = 0;
};

class FakeRobotSide final : public RobotSide {
 public:
  session::RobotLink& link() override { return link_; }
  void propose(const session::Proposal& p) override { link_.push(p); }
  void report(const session::RobotStatus& s) override { link_.push(s); }
  void finish(const session::RobotResult& r) override { link_.push(r); }
  void sync() override {}
  Received received() const override {
    return {link_.grasps, link_.places, link_.confirms, link_.cancels, link_.stops, link_.resumes};
  }

 private:
  session::testing::FakeRobotLink link_;
};

class DdsRobotSide final : public RobotSide {
 public:
  static constexpr std::chrono::seconds kDeadline{30};

  explicit DdsRobotSide(dds_domainid_t domain)
      : operator_(prepared(domain)),
        robot_(domain),
        link_(operator_, topics_),
        grasps_(robot_, topics_.graspRequest(), commandQos(),
                [this](const msg::GraspRequest& m, const SampleMeta&) {
                  std::lock_guard lock(mutex_);
                  received_.grasps.push_back(fromGraspRequestMsg(m));
                }),
        places_(robot_, topics_.placeRequest(), commandQos(),
                [this](const msg::PlaceRequest& m, const SampleMeta&) {
                  std::lock_guard lock(mutex_);
                  received_.places.push_back(fromPlaceRequestMsg(m));
                }),
        commands_(robot_, topics_.command(), commandQos(),
                  [this](const msg::Command& m, const SampleMeta&) { onCommand(m); }),
        plans_(robot_, topics_.plan(), reliableQos()),
        status_(robot_, topics_.status(), statusQos()) {
    const bool matched = grasps_.waitForWriters(1, kDeadline) &&
                         places_.waitForWriters(1, kDeadline) &&
                         commands_.waitForWriters(1, kDeadline) &&
                         plans_.waitForReaders(1, kDeadline) &&
                         status_.waitForReaders(1, kDeadline);
    if (!matched) throw std::runtime_error("robot side and DdsRobotLink did not match");
  }

  session::RobotLink& link() override { return link_; }
  DdsRobotLink& ddsLink() { return link_; }

  // The robot answers the link's own station (the executor echoes the request's station id).
  void propose(const session::Proposal& p) override {
    plans_.write(*toPlanMsg(p, clock_.now(), link_.stationId()));
    ++plansWritten_;
  }
  void report(const session::RobotStatus& s) override {
    session::RobotStatus stamped = s;
    if (stamped.stamp == 0) stamped.stamp = clock_.now();
    status_.write(*toStatusMsg(stamped, last_, link_.stationId()));
    ++statusesWritten_;
  }
  void finish(const session::RobotResult& r) override {
    last_ = r;
    session::RobotStatus s;
    s.phase = endPhase(r);
    s.holding = r.holding;
    s.message = r.message;
    s.progress = 1.0;
    report(s);
  }
  void sync() override {
    const auto deadline = std::chrono::steady_clock::now() + kDeadline;
    for (;;) {
      const LinkCounters c = link_.counters();
      {
        std::lock_guard lock(mutex_);
        const bool done = c.plansReceived >= plansWritten_ &&
                          c.statusesReceived >= statusesWritten_ &&
                          received_.grasps.size() >= c.graspsSent &&
                          received_.places.size() >= c.placesSent && commands_seen_ >= c.commandsSent;
        if (done) return;
      }
      if (std::chrono::steady_clock::now() > deadline) {
        ADD_FAILURE() << "DDS robot side: samples did not arrive within " << kDeadline.count()
                      << " s";
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  Received received() const override {
    std::lock_guard lock(mutex_);
    return received_;
  }
  /// Raw writers, for malformed samples.
  Writer<msg::Plan>& planWriter() { return plans_; }
  Writer<msg::ExecutorStatus>& statusWriter() { return status_; }
  void countPlan() { ++plansWritten_; }
  void countStatus() { ++statusesWritten_; }
  const TopicCatalog& topics() const { return topics_; }

 private:
  static dds_domainid_t prepared(dds_domainid_t domain) {
    useLoopbackConfigUnlessUserSet();
    return domain;
  }
  static session::Phase endPhase(const session::RobotResult& r) {
    switch (r.outcome) {
      case session::Outcome::kSucceeded:
        return r.kind == session::RequestKind::kGrasp ? session::Phase::kHolding
                                                      : session::Phase::kDone;
      case session::Outcome::kStopped:
        return session::Phase::kStopped;
      case session::Outcome::kFailed:
        return session::Phase::kFailed;
      case session::Outcome::kCancelled:
      case session::Outcome::kRejected:
        return session::Phase::kIdle;
    }
    return session::Phase::kIdle;
  }
  void onCommand(const msg::Command& m) {
    std::lock_guard lock(mutex_);
    ++commands_seen_;
    const auto id = protocol::requestIdFromWire(viewString(m.request_id_));
    switch (m.action_) {
      case pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_:
        received_.confirms.push_back(id.value_or(session::kNoRequest));
        break;
      case pats_msgs_msg_dds__Command_Constants_ACTION_CANCEL_:
        received_.cancels.push_back(id.value_or(session::kNoRequest));
        break;
      case pats_msgs_msg_dds__Command_Constants_ACTION_STOP_:
        ++received_.stops;
        break;
      case pats_msgs_msg_dds__Command_Constants_ACTION_RESUME_:
        ++received_.resumes;
        break;
      default:
        break;
    }
  }

  const TopicCatalog topics_;
  Participant operator_;
  Participant robot_;
  session::SystemClock clock_;
  DdsRobotLink link_;
  mutable std::mutex mutex_;
  Received received_;
  std::uint64_t commands_seen_ = 0;
  std::uint64_t plansWritten_ = 0;
  std::uint64_t statusesWritten_ = 0;
  std::optional<session::RobotResult> last_;
  Reader<msg::GraspRequest> grasps_;
  Reader<msg::PlaceRequest> places_;
  Reader<msg::Command> commands_;
  Writer<msg::Plan> plans_;
  Writer<msg::ExecutorStatus> status_;
};

}  // namespace pats::comms::testing
