// DdsRobotLink on real Cyclone: the wire form of what it sends, foreign and malformed answers,
// results reported once, round-trip figures, a late joiner, liveliness of a killed executor
// process, and against a scripted executor in another process: a whole pick-and-place, a stop,
// an expired request rejected and a cancelled proposal.
#include <gtest/gtest.h>

#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "pats/common/child_process.hpp"
#include "hand_built_tree.hpp"
#include "pats/comms/executor_protocol.hpp"
#include "pats/comms/request_validation.hpp"
#include "pats/session/workflow.hpp"
#include "robot_side.hpp"

namespace pats::comms {
namespace {

using namespace std::chrono_literals;
using session::RequestId;
using session::RequestKind;

constexpr std::chrono::seconds kDeadline{30};

/// Polls `link` until a message satisfying `accept` arrives (others are discarded).
template <class T>
std::optional<T> waitFor(session::RobotLink& link, std::chrono::seconds timeout = kDeadline) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    while (auto m = link.poll()) {
      if (auto* t = std::get_if<T>(&*m)) return *t;
    }
    std::this_thread::sleep_for(2ms);
  }
  return std::nullopt;
}

std::vector<session::RobotMessage> drain(session::RobotLink& link) {
  std::vector<session::RobotMessage> out;
  while (auto m = link.poll()) out.push_back(std::move(*m));
  return out;
}

session::GraspRequest graspRequest(RequestId id) {
  session::GraspRequest r;
  r.id = id;
  r.snapshotStamp = session::SystemClock().now() - 50'000'000;
  r.expiry = session::SystemClock().now() + 5'000'000'000;
  r.pixel = {3, 2};
  r.mask = session::testing::rectMask({8, 4}, {cv::Rect(2, 1, 3, 2)});
  return r;
}

Message<msg::Plan> acceptedPlan(const std::string& id) {
  session::Proposal p;
  p.requestId = 1;
  p.kind = RequestKind::kGrasp;
  p.feasible = true;
  p.pose.orientation = {0, 0, 0, 1};
  p.approach = {0, 0, -1};
  Message<msg::Plan> plan = toPlanMsg(p, session::SystemClock().now());
  assignString(plan->request_id_, id);
  return plan;
}

class DdsRobotLinkTest : public ::testing::Test {
 protected:
  void start(dds_domainid_t domain) { side = std::make_unique<testing::DdsRobotSide>(domain); }
  DdsRobotLink& link() { return side->ddsLink(); }
  std::unique_ptr<testing::DdsRobotSide> side;
};

TEST_F(DdsRobotLinkTest, SendsRequestsAndCommandsInTheWireForm) {
  start(75);
  // A raw reader next to the scripted robot sees the samples as an executor would.
  Participant executor(75);
  const TopicCatalog topics;
  Reader<msg::GraspRequest> grasps(executor, topics.graspRequest(), commandQos());
  Reader<msg::Command> commands(executor, topics.command(), commandQos());
  ASSERT_TRUE(grasps.waitForWriters(1, kDeadline));
  ASSERT_TRUE(commands.waitForWriters(1, kDeadline));

  const session::GraspRequest request = graspRequest(42);
  const session::TimeNs sentFrom = session::SystemClock().now();
  link().sendGrasp(request);
  auto wire = grasps.take(kDeadline);
  ASSERT_TRUE(wire.has_value());
  EXPECT_EQ(viewString((*wire)->request_id_), "42");
  EXPECT_EQ(viewString((*wire)->header_.frame_id_), protocol::kCameraOpticalFrame);
  EXPECT_GE(timeNsFromMsg((*wire)->header_.stamp_), sentFrom);
  EXPECT_EQ(timeNsFromMsg((*wire)->expiry_), request.expiry);
  EXPECT_EQ(timeNsFromMsg((*wire)->snapshot_stamp_), request.snapshotStamp);
  EXPECT_EQ((*wire)->pixel_u_, 3u);
  EXPECT_EQ((*wire)->pixel_v_, 2u);
  EXPECT_EQ(viewString((*wire)->mask_.encoding_), "mono8");
  EXPECT_EQ((*wire)->mask_.width_, 8u);
  EXPECT_EQ((*wire)->mask_.height_, 4u);
  EXPECT_EQ(timeNsFromMsg((*wire)->mask_.header_.stamp_), request.snapshotStamp);
  EXPECT_FALSE(checkGraspRequest(**wire, Clock::now()).has_value());

  link().confirm(42);
  link().stop();
  auto confirm = commands.take(kDeadline);
  auto stop = commands.take(kDeadline);
  ASSERT_TRUE(confirm && stop);
  EXPECT_EQ((*confirm)->action_, pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_);
  EXPECT_EQ(viewString((*confirm)->request_id_), "42");
  EXPECT_GT(timeNsFromMsg((*confirm)->expiry_), timeNsFromMsg((*confirm)->header_.stamp_));
  EXPECT_FALSE(checkCommand(**confirm, Clock::now()).has_value());
  EXPECT_EQ((*stop)->action_, pats_msgs_msg_dds__Command_Constants_ACTION_STOP_);
  EXPECT_TRUE(viewString((*stop)->request_id_).empty());
  EXPECT_TRUE(isZero((*stop)->expiry_));  // STOP never expires
  EXPECT_FALSE(checkCommand(**stop, Clock::now() + 1h).has_value());
}

TEST_F(DdsRobotLinkTest, InvalidRequestsThrowAndSendNothing) {
  start(76);
  session::GraspRequest noMask = graspRequest(7);
  noMask.mask = cv::Mat1b();
  EXPECT_THROW(link().sendGrasp(noMask), session::LinkError);
  session::GraspRequest outside = graspRequest(8);
  outside.pixel = {8, 0};
  EXPECT_THROW(link().sendGrasp(outside), session::LinkError);
  EXPECT_THROW(link().sendGrasp(graspRequest(session::kNoRequest)), session::LinkError);
  EXPECT_THROW(link().confirm(session::kNoRequest), session::LinkError);
  EXPECT_EQ(link().counters().graspsSent, 0u);
  EXPECT_EQ(link().counters().commandsSent, 0u);
  side->sync();
  EXPECT_TRUE(side->received().grasps.empty());
}

TEST_F(DdsRobotLinkTest, ForeignAnswersAreIgnoredAndResultsReportedOnce) {
  start(77);
  link().sendGrasp(graspRequest(5));
  side->sync();
  // Another client's plan: not queued.
  side->planWriter().write(*acceptedPlan("operator-b/17"));
  side->countPlan();
  side->sync();
  EXPECT_TRUE(drain(link()).empty());
  EXPECT_EQ(link().counters().foreign, 1u);

  // A status naming another client's current request still tells the robot's phase.
  session::RobotStatus busy{0, session::Phase::kApproaching, 0.25, false, "busy", 0};
  Message<msg::ExecutorStatus> foreign = toStatusMsg(busy, std::nullopt);
  assignString(foreign->current_request_id_, "operator-b/17");
  side->statusWriter().write(*foreign);
  side->countStatus();
  side->sync();
  auto messages = drain(link());
  ASSERT_EQ(messages.size(), 1u);
  const auto& s = std::get<session::RobotStatus>(messages[0]);
  EXPECT_EQ(s.requestId, session::kNoRequest);
  EXPECT_EQ(s.phase, session::Phase::kApproaching);

  // The periodic status repeats the last result: reported once.
  side->finish(session::RobotResult{5, RequestKind::kGrasp, session::Outcome::kFailed, false,
                                    "slipped"});
  side->report(session::RobotStatus{0, session::Phase::kIdle, 0, false, "idle", 0});
  side->report(session::RobotStatus{0, session::Phase::kIdle, 0, false, "idle", 0});
  side->sync();
  int results = 0;
  int statuses = 0;
  for (const auto& m : drain(link())) {
    if (const auto* r = std::get_if<session::RobotResult>(&m)) {
      ++results;
      EXPECT_EQ(r->requestId, 5u);
      EXPECT_EQ(r->kind, RequestKind::kGrasp);
      EXPECT_EQ(r->outcome, session::Outcome::kFailed);
      EXPECT_EQ(r->message, "slipped");
    }
    statuses += std::holds_alternative<session::RobotStatus>(m) ? 1 : 0;
  }
  EXPECT_EQ(results, 1);
  EXPECT_EQ(statuses, 3);
  // A result for a request this link never sent is not reported.
  side->finish(session::RobotResult{99, RequestKind::kPlace, session::Outcome::kSucceeded, false,
                                    ""});
  side->sync();
  for (const auto& m : drain(link())) EXPECT_FALSE(std::holds_alternative<session::RobotResult>(m));
}

TEST_F(DdsRobotLinkTest, MalformedPlansAndStatusesAreDroppedWithAReason) {
  start(78);
  std::mutex m;
  std::vector<std::string> lines;
  link().setLogSink([&](const std::string& line) {
    std::lock_guard lock(m);
    lines.push_back(line);
  });
  link().sendGrasp(graspRequest(11));
  side->sync();

  auto nan = acceptedPlan("11");
  nan->pose_.position_.y_ = std::numeric_limits<double>::quiet_NaN();
  side->planWriter().write(*nan);
  side->countPlan();
  side->sync();
  EXPECT_EQ(link().counters().dropped, 1u);
  EXPECT_NE(link().counters().lastDropReason.find("not finite"), std::string::npos)
      << link().counters().lastDropReason;

  auto zeroQuaternion = acceptedPlan("11");
  zeroQuaternion->pose_.orientation_ = msg::Quaternion{0, 0, 0, 0};
  side->planWriter().write(*zeroQuaternion);
  auto halfQuaternion = acceptedPlan("11");
  halfQuaternion->pose_.orientation_ = msg::Quaternion{0, 0, 0, 0.5};
  side->planWriter().write(*halfQuaternion);
  side->countPlan();
  side->countPlan();
  side->sync();
  EXPECT_EQ(link().counters().dropped, 3u);
  EXPECT_NE(link().counters().lastDropReason.find("norm"), std::string::npos);

  Message<msg::ExecutorStatus> dancing =
      toStatusMsg(session::RobotStatus{11, session::Phase::kIdle, 0, false, "", 0}, std::nullopt);
  assignString(dancing->phase_, "dancing");
  side->statusWriter().write(*dancing);
  side->countStatus();
  side->sync();
  EXPECT_EQ(link().counters().dropped, 4u);
  EXPECT_NE(link().counters().lastDropReason.find("'dancing'"), std::string::npos);
  EXPECT_TRUE(drain(link()).empty());
  {
    std::lock_guard lock(m);
    ASSERT_EQ(lines.size(), 4u);
    EXPECT_NE(lines[0].find("dropped Plan for request '11'"), std::string::npos) << lines[0];
  }

  // The link keeps working.
  side->planWriter().write(*acceptedPlan("11"));
  side->countPlan();
  side->sync();
  auto proposal = waitFor<session::Proposal>(link());
  ASSERT_TRUE(proposal.has_value());
  EXPECT_EQ(proposal->requestId, 11u);
  EXPECT_TRUE(proposal->feasible);
  link().setLogSink({});
}

TEST_F(DdsRobotLinkTest, PlanningTimeAndRoundTrip) {
  start(79);
  EXPECT_FALSE(link().lastRoundTripMs().has_value());
  const session::TimeNs before = session::SystemClock().now();
  link().sendGrasp(graspRequest(21));
  side->sync();
  // The executor stamps its plan 1.5 s after the request was sent (its planning time).
  session::Proposal p;
  p.requestId = 21;
  p.feasible = false;
  p.reason = "no grasp";
  side->planWriter().write(*toPlanMsg(p, before + 1'500'000'000));
  side->countPlan();
  side->sync();
  auto proposal = waitFor<session::Proposal>(link());
  ASSERT_TRUE(proposal.has_value());
  EXPECT_FALSE(proposal->feasible);
  EXPECT_EQ(proposal->reason, "no grasp");
  EXPECT_LE(proposal->planningTime, 1.5);
  EXPECT_GT(proposal->planningTime, 0.0);
  ASSERT_TRUE(link().lastRoundTripMs().has_value());
  EXPECT_GE(*link().lastRoundTripMs(), 0.0);
}

TEST(DdsRobotLinkLateJoinerTest, GetsTheLastStatus) {
  useLoopbackConfigUnlessUserSet();
  constexpr dds_domainid_t kDomain = 80;
  Participant executor(kDomain);
  const TopicCatalog topics;
  Writer<msg::ExecutorStatus> writer(executor, topics.status(), statusQos());
  for (int i = 0; i < 3; ++i) {
    writer.write(*toStatusMsg(session::RobotStatus{0, session::Phase::kHolding, 1.0, true,
                                                   "status " + std::to_string(i), 0},
                              std::nullopt));
  }
  Participant operatorStation(kDomain);
  DdsRobotLink link(operatorStation, topics);
  auto status = waitFor<session::RobotStatus>(link);
  ASSERT_TRUE(status.has_value()) << "the late joiner got no status";
  EXPECT_EQ(status->message, "status 2");
  EXPECT_EQ(status->phase, session::Phase::kHolding);
  EXPECT_TRUE(status->holding);
  EXPECT_TRUE(link.executorAlive());
}

TEST(DdsRobotLinkProcessTest, KilledExecutorIsNoLongerAlive) {
  useLoopbackConfigUnlessUserSet();
  constexpr dds_domainid_t kDomain = 81;
  Participant participant(kDomain);
  const TopicCatalog topics;
  DdsRobotLink link(participant, topics);
  EXPECT_FALSE(link.executorAlive());
  common::ChildProcess child({PATS_COMMS_TEST_PEER, "status-writer", std::to_string(kDomain)});
  ASSERT_TRUE(child.waitForLine("ready", kDeadline));
  ASSERT_TRUE(waitFor<session::RobotStatus>(link).has_value());
  const auto deadline = std::chrono::steady_clock::now() + kDeadline;
  while (!link.executorAlive() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(link.executorAlive());
  child.killNow();
  while (link.executorAlive() && std::chrono::steady_clock::now() < deadline + kDeadline)
    std::this_thread::sleep_for(10ms);
  EXPECT_FALSE(link.executorAlive());
}

/// Runs the workflow against the `scripted-executor` role of comms_test_peer.
class ScriptedExecutorTest : public ::testing::Test {
 protected:
  void SetUp() override { useLoopbackConfigUnlessUserSet(); }

  /// Updates the workflow until `done` holds (woken by the link), or the deadline passes.
  template <class Pred>
  bool until(session::Workflow& wf, Pred done) {
    const auto deadline = std::chrono::steady_clock::now() + kDeadline;
    while (std::chrono::steady_clock::now() < deadline) {
      wf.update();
      if (done()) return true;
      std::unique_lock lock(mutex);
      cv.wait_for(lock, 50ms, [&] { return woken; });
      woken = false;
    }
    wf.update();
    return done();
  }
  void wakeOn(session::RobotLink& link) {
    link.setWakeup([this] {
      std::lock_guard lock(mutex);
      woken = true;
      cv.notify_all();
    });
  }

  std::mutex mutex;
  std::condition_variable cv;
  bool woken = false;
};

TEST_F(ScriptedExecutorTest, PickAndPlaceAcrossProcesses) {
  constexpr dds_domainid_t kDomain = 82;
  Participant participant(kDomain);
  const TopicCatalog topics;
  DdsRobotLink link(participant, topics);
  wakeOn(link);
  common::ChildProcess executor(
      {PATS_COMMS_TEST_PEER, "scripted-executor", std::to_string(kDomain)});
  ASSERT_TRUE(executor.waitForLine("ready", kDeadline));
  const auto matchDeadline = std::chrono::steady_clock::now() + kDeadline;
  // Both directions: the status seen, and the requests' writers matched to the executor's
  // readers (a request sent before that is lost; the two complete independently).
  while (!(link.executorAlive() && link.requestsMatched()) &&
         std::chrono::steady_clock::now() < matchDeadline)
    std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(link.executorAlive());
  ASSERT_TRUE(link.requestsMatched());

  session::SystemClock clock;
  session::WorkflowOptions options;
  options.requestTimeToLive = 20'000'000'000;
  session::Workflow wf(link, clock, options);
  using WS = session::WorkflowState;
  std::vector<session::Phase> phases;
  auto snapshot = session::testing::smallSnapshot(clock.now());
  ASSERT_TRUE(wf.beginSelection(snapshot, 0, 0));
  ASSERT_TRUE(wf.chooseGraspPoint(1, 1));
  ASSERT_TRUE(wf.requestGrasp());
  ASSERT_TRUE(until(wf, [&] { return wf.state() == WS::kGraspProposalShown; }))
      << toString(wf.state()) << " " << wf.reason();
  EXPECT_EQ(wf.proposal()->graspType, session::GraspType::kTop);
  EXPECT_GT(wf.proposal()->gripperWidth, 0.0);
  ASSERT_TRUE(wf.confirm());
  ASSERT_TRUE(until(wf, [&] {
    if (wf.taskStatus() && (phases.empty() || phases.back() != wf.taskStatus()->phase))
      phases.push_back(wf.taskStatus()->phase);
    return wf.state() == WS::kHolding;
  })) << toString(wf.state()) << " " << wf.reason();
  EXPECT_FALSE(phases.empty());
  ASSERT_TRUE(wf.choosePlacePoint(6, 3, clock.now()));
  ASSERT_TRUE(wf.requestPlace());
  ASSERT_TRUE(until(wf, [&] { return wf.state() == WS::kPlaceProposalShown; }));
  ASSERT_TRUE(wf.confirm());
  ASSERT_TRUE(until(wf, [&] { return wf.state() == WS::kDone; }))
      << toString(wf.state()) << " " << wf.reason();
  EXPECT_TRUE(link.lastRoundTripMs().has_value());
  EXPECT_EQ(link.counters().dropped, 0u);

  // A second grasp, stopped while it executes: the executor reports the stop.
  ASSERT_TRUE(wf.dismiss());
  ASSERT_TRUE(wf.beginSelection(snapshot, 0, 0));
  ASSERT_TRUE(wf.chooseGraspPoint(1, 1));
  ASSERT_TRUE(wf.requestGrasp());
  ASSERT_TRUE(until(wf, [&] { return wf.state() == WS::kGraspProposalShown; }));
  ASSERT_TRUE(wf.confirm());
  ASSERT_TRUE(wf.stop());
  EXPECT_EQ(wf.state(), WS::kStopped);
  EXPECT_TRUE(executor.waitForLine("stopped", kDeadline));
  link.setWakeup({});
}

/// Polls `link`, keeping every message, until `done(messages)` holds or the deadline passes.
template <class Done>
std::vector<session::RobotMessage> collectUntil(session::RobotLink& link, Done done) {
  std::vector<session::RobotMessage> messages;
  const auto deadline = std::chrono::steady_clock::now() + kDeadline;
  while (!done(messages) && std::chrono::steady_clock::now() < deadline) {
    while (auto m = link.poll()) messages.push_back(std::move(*m));
    std::this_thread::sleep_for(2ms);
  }
  return messages;
}

template <class T>
std::vector<T> only(const std::vector<session::RobotMessage>& messages, RequestId id) {
  std::vector<T> out;
  for (const auto& m : messages) {
    if (const auto* t = std::get_if<T>(&m); t && t->requestId == id) out.push_back(*t);
  }
  return out;
}

TEST_F(ScriptedExecutorTest, ExpiredRequestIsRejectedAndCancelEndsAProposedRequest) {
  constexpr dds_domainid_t kDomain = 83;
  Participant participant(kDomain);
  const TopicCatalog topics;
  DdsRobotLink link(participant, topics);
  common::ChildProcess executor(
      {PATS_COMMS_TEST_PEER, "scripted-executor", std::to_string(kDomain)});
  ASSERT_TRUE(executor.waitForLine("ready", kDeadline));
  const auto matchDeadline = std::chrono::steady_clock::now() + kDeadline;
  // Both directions: the status seen, and the requests' writers matched to the executor's
  // readers (a request sent before that is lost; the two complete independently).
  while (!(link.executorAlive() && link.requestsMatched()) &&
         std::chrono::steady_clock::now() < matchDeadline)
    std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(link.executorAlive());
  ASSERT_TRUE(link.requestsMatched());

  // Expired a second before it was sent: the executor answers with a rejection and ends it.
  session::GraspRequest late = graspRequest(31);
  late.expiry = session::SystemClock().now() - 1'000'000'000;
  link.sendGrasp(late);
  auto messages = collectUntil(link, [](const auto& m) {
    return !only<session::Proposal>(m, 31).empty() && !only<session::RobotResult>(m, 31).empty();
  });
  const auto rejections = only<session::Proposal>(messages, 31);
  ASSERT_EQ(rejections.size(), 1u);
  EXPECT_FALSE(rejections[0].feasible);
  EXPECT_NE(rejections[0].reason.find("expired"), std::string::npos) << rejections[0].reason;
  const auto rejected = only<session::RobotResult>(messages, 31);
  ASSERT_EQ(rejected.size(), 1u);
  EXPECT_EQ(rejected[0].outcome, session::Outcome::kRejected);
  EXPECT_EQ(rejected[0].kind, RequestKind::kGrasp);

  // A valid request is proposed; cancelling it before confirmation ends it as cancelled.
  link.sendGrasp(graspRequest(32));
  messages = collectUntil(link, [](const auto& m) {
    return !only<session::Proposal>(m, 32).empty();
  });
  const auto proposals = only<session::Proposal>(messages, 32);
  ASSERT_EQ(proposals.size(), 1u);
  EXPECT_TRUE(proposals[0].feasible);
  link.cancel(32);
  EXPECT_TRUE(executor.waitForLine("cancelled", kDeadline));
  messages = collectUntil(link, [](const auto& m) {
    return !only<session::RobotResult>(m, 32).empty();
  });
  const auto cancelled = only<session::RobotResult>(messages, 32);
  ASSERT_EQ(cancelled.size(), 1u);
  EXPECT_EQ(cancelled[0].outcome, session::Outcome::kCancelled);
  // The executor's periodic status repeats the last result: still reported once.
  std::this_thread::sleep_for(300ms);
  EXPECT_TRUE(only<session::RobotResult>(drain(link), 32).empty());
  EXPECT_EQ(link.counters().dropped, 0u);
}

}  // namespace
}  // namespace pats::comms
