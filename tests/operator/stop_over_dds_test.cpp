// The station's STOP, latch and Resume over DDS: an OperatorController on a real DdsRobotLink
// against comms' scripted executor peer (a separate process that latches on STOP, echoes the
// STOP's station and command id in its status and releases the latch on RESUME) on a private
// loopback domain. The heartbeat goes out over DDS from the controller's GUI-thread timer.
#include <gtest/gtest.h>
#include <unistd.h>

#include <QElapsedTimer>
#include <QTest>
#include <cstdio>
#include <memory>

#include "pats/comms/dds_environment.hpp"
#include "pats/comms/dds_robot_link.hpp"
#include "pats/comms/participant.hpp"
#include "pats/comms/topic_names.hpp"
#include "pats/session/clock.hpp"
#include "pats/ui/operator_controller.hpp"
#include "supervised_child.hpp"

namespace pats::operator_app {
namespace {

using session::Hold;
using session::Latch;

constexpr int kMatchMs = 30'000;
constexpr int kAnswerMs = 10'000;

/// 230 … 231 … 232 are the highest domains Cyclone takes: 230 + pid % 3, away from the robot
/// demo's 200 … 229 and the embedded default's 100 … 199.
int privateDomain() { return 230 + static_cast<int>(getpid() % 3); }

TEST(OperatorStopOverDds, UnacknowledgedUntilTheEchoThenLatchedUntilResume) {
  comms::useLoopbackConfigUnlessUserSet();  // the peer inherits it
  const int domain = privateDomain();
  SupervisedChild peer("scripted-executor", PATS_COMMS_TEST_PEER,
                       {"scripted-executor", QString::number(domain)});
  ASSERT_TRUE(peer.start());
  const comms::Participant participant(domain);
  const comms::TopicCatalog topics("/pats");
  comms::DdsRobotLink link(participant, topics);
  session::SystemClock clock;
  ui::OperatorController controller(link, clock);
  ui::LinkHealth alive;  // what OperatorApp's health timer would report once the peer answers
  alive.executorAlive = true;
  alive.everConnected = true;
  controller.setLinkHealth(alive);
  ASSERT_TRUE(
      QTest::qWaitFor([&] { return link.executorAlive() && link.requestsMatched(); }, kMatchMs))
      << "the scripted executor's status or command reader never matched";
  ASSERT_TRUE(QTest::qWaitFor([&] { return link.counters().heartbeatsSent >= 5; }, kAnswerMs));
  EXPECT_EQ(controller.workflow().hold().hold, Hold::kNone);
  EXPECT_FALSE(controller.resume().ok);

  const std::uint64_t beatsBefore = link.counters().heartbeatsSent;
  QElapsedTimer sinceStop;
  sinceStop.start();
  ASSERT_TRUE(controller.stop());
  EXPECT_TRUE(controller.workflow().stopUnacknowledged());
  EXPECT_EQ(controller.stationStatus().activity, ui::StationActivity::kStopUnacknowledged);
  ASSERT_TRUE(
      QTest::qWaitFor([&] { return !controller.workflow().stopUnacknowledged(); }, kAnswerMs))
      << "no status echoed the STOP";
  const qint64 ackMs = sinceStop.elapsed();
  std::printf("figure: STOP acknowledged %lld ms after the press over DDS, %llu STOP(s) sent; "
              "%llu heartbeats meanwhile\n",
              static_cast<long long>(ackMs),
              static_cast<unsigned long long>(controller.workflow().stopsSent()),
              static_cast<unsigned long long>(link.counters().heartbeatsSent - beatsBefore));
  const session::HoldNotice latched = controller.workflow().hold();
  EXPECT_EQ(latched.hold, Hold::kLatched);
  EXPECT_EQ(latched.latch, Latch::kStop);
  EXPECT_TRUE(latched.latchedByThisStation);
  EXPECT_EQ(latched.text, "Stopped (STOP from this station) — press Resume");
  EXPECT_EQ(controller.stationStatus().activity, ui::StationActivity::kLatched);
  EXPECT_GE(link.counters().commandsSent, 1u);

  ASSERT_TRUE(controller.resume());
  ASSERT_TRUE(
      QTest::qWaitFor([&] { return controller.workflow().hold().hold == Hold::kNone; }, kAnswerMs))
      << "the latch was never released: " << controller.workflow().hold().text;
  EXPECT_FALSE(controller.workflow().resumeOffered());
  peer.stop();
}

}  // namespace
}  // namespace pats::operator_app
