// The station's side of the fail-safe command path (docs/interfaces.md §3.3, §4.5): the deadman
// heartbeat comes from a timer of the GUI thread at the configured rate and stops while that
// thread is blocked; a STOP is repeated every 100 ms until a status acknowledges it; "STOP not
// acknowledged" and the latch show in the status strip and the phase strip (goldens
// `operator_stop_unacknowledged`, `operator_latched`); Confirm is refused while latched and
// Resume is its own action, button and shortcut.
#include <gtest/gtest.h>

#include <QAction>
#include <QElapsedTimer>
#include <QLabel>
#include <QToolButton>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "harness.hpp"
#include "pats/ui/control_panel.hpp"
#include "pats/ui/help_overlay.hpp"
#include "pats/ui/operator_actions.hpp"
#include "pats/ui/status_strip.hpp"
#include "pats/ui/test/golden.hpp"

namespace pats::ui::testing {
namespace {

using session::Latch;
using session::Phase;
using session::WorkflowState;
using SteadyClock = std::chrono::steady_clock;

double msBetween(SteadyClock::time_point a, SteadyClock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

session::RobotStatus latched(Latch latch, bool byThisStation, bool acknowledged) {
  session::RobotStatus s;
  s.phase = Phase::kStopped;
  s.message = "stopped";
  s.latch = latch;
  s.latchedByThisStation = byThisStation;
  s.stopAcknowledged = acknowledged;
  return s;
}

TEST(FailSafeHeartbeat, BeatsAtTheRateWhileTheEventLoopRunsAndNotWhileTheGuiThreadIsBlocked) {
  session::testing::FakeRobotLink link;
  session::testing::ManualClock clock;
  OperatorController controller(link, clock);  // 20 Hz by default
  ASSERT_TRUE(test::waitUntil([&] { return link.heartbeats >= 21; }, 10'000));
  std::vector<double> gaps;
  for (std::size_t i = 1; i < link.heartbeatTimes.size(); ++i)
    gaps.push_back(msBetween(link.heartbeatTimes[i - 1], link.heartbeatTimes[i]));
  std::sort(gaps.begin(), gaps.end());
  const double median = gaps[gaps.size() / 2];
  std::printf("figure: heartbeat gaps at 20 Hz: median %.1f ms, max %.1f ms over %zu beats\n",
              median, gaps.back(), link.heartbeatTimes.size());
  EXPECT_GT(median, 40.0);
  EXPECT_LT(median, 60.0);

  // A frozen GUI: nothing beats while its thread is blocked.
  const int before = link.heartbeats;
  const auto blockStart = SteadyClock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // the GUI thread, blocked
  const auto blockEnd = SteadyClock::now();
  EXPECT_EQ(link.heartbeats, before);
  ASSERT_TRUE(test::waitUntil([&] { return link.heartbeats >= before + 5; }, 10'000));
  for (const auto& t : link.heartbeatTimes)
    EXPECT_FALSE(t > blockStart && t < blockEnd) << "a beat while the GUI thread was blocked";
  // The first beat after the block: the gap spans the whole block.
  const auto after = std::find_if(link.heartbeatTimes.begin(), link.heartbeatTimes.end(),
                                  [&](const auto& t) { return t >= blockEnd; });
  ASSERT_NE(after, link.heartbeatTimes.end());
  ASSERT_NE(after, link.heartbeatTimes.begin());
  EXPECT_GE(msBetween(*(after - 1), *after), 600.0);
}

TEST(FailSafeHeartbeat, TheRateIsConfigurableAndBelowTenHertzRefused) {
  session::testing::FakeRobotLink link;
  session::testing::ManualClock clock;
  ControllerOptions slow;
  slow.heartbeatHz = 5;
  EXPECT_THROW(OperatorController(link, clock, slow), std::invalid_argument);
  EXPECT_EQ(OperatorController::heartbeatPeriod(10), std::chrono::milliseconds(100));
  EXPECT_EQ(OperatorController::heartbeatPeriod(20), std::chrono::milliseconds(50));
  EXPECT_THROW(OperatorController::heartbeatPeriod(9.9), std::invalid_argument);
  ControllerOptions fast;
  fast.heartbeatHz = 50;
  OperatorController controller(link, clock, fast);
  ASSERT_TRUE(test::waitUntil([&] { return link.heartbeats >= 26; }, 10'000));
  std::vector<double> gaps;
  for (std::size_t i = 1; i < link.heartbeatTimes.size(); ++i)
    gaps.push_back(msBetween(link.heartbeatTimes[i - 1], link.heartbeatTimes[i]));
  std::sort(gaps.begin(), gaps.end());
  EXPECT_LT(gaps[gaps.size() / 2], 30.0);  // 20 ms, not the default's 50 ms
}

TEST(FailSafeHeartbeat, AFailingHeartbeatIsShownAndTheStationGoesOn) {
  session::testing::FakeRobotLink link;
  session::testing::ManualClock clock;
  OperatorController controller(link, clock);
  QString warning;
  QObject::connect(&controller, &OperatorController::messagePosted,
                   [&](const QString& text, bool isWarning) {
                     if (isWarning) warning = text;
                   });
  link.failSends = true;
  ASSERT_TRUE(test::waitUntil([&] { return !controller.workflow().heartbeatFailure().empty(); }));
  EXPECT_TRUE(warning.contains("heartbeat failing")) << warning.toStdString();
  link.failSends = false;
  ASSERT_TRUE(test::waitUntil([&] { return controller.workflow().heartbeatFailure().empty(); }));
  EXPECT_GT(link.heartbeats, 0);
}

TEST(FailSafeStop, RepeatedEvery100MsUntilAStatusAcknowledgesIt) {
  session::testing::FakeRobotLink link;
  session::testing::ManualClock clock;
  OperatorController controller(link, clock);
  QElapsedTimer since;
  since.start();
  ASSERT_TRUE(controller.stop());
  EXPECT_EQ(link.stops, 1);
  ASSERT_TRUE(test::waitUntil([&] { return link.stops >= 8; }, 10'000));
  const double elapsed = static_cast<double>(since.elapsed());
  // 7 repeats at 100 ms: at least ~0.6 s, and (with a loaded host) well under the wait's bound.
  EXPECT_GE(elapsed, 600.0);
  EXPECT_LE(link.stops, static_cast<int>(elapsed / 100.0) + 2);
  std::printf("figure: %d STOPs in %.0f ms before the acknowledgement\n", link.stops, elapsed);
  // Acknowledged: the repeats end (checked over 10 more beats, 0.5 s of the event loop).
  link.push(latched(Latch::kStop, true, true));
  ASSERT_TRUE(test::waitUntil([&] { return !controller.workflow().stopUnacknowledged(); }));
  const int stops = link.stops;
  const int beats = link.heartbeats;
  ASSERT_TRUE(test::waitUntil([&] { return link.heartbeats >= beats + 10; }, 10'000));
  EXPECT_EQ(link.stops, stops);
}

class FailSafeWindow : public OperatorWindowTest {
 protected:
  QToolButton* button(QAction* a) { return h_->window.controlPanel().buttonFor(a); }
  QString message() { return h_->window.statusStrip().messageLabel().text(); }
  QString chip() { return h_->window.statusStrip().executorText(); }
  /// Walks to a shown grasp proposal on object A.
  void proposeGrasp() {
    selectA();
    h_->window.actions().graspPoint->trigger();
    h_->tapPixel(scene_->objectCentre(objectA()));
    ASSERT_EQ(h_->link.grasps.size(), 1u);
    const auto& req = h_->link.grasps.back();
    h_->link.push(scene_->topGraspAt(req.id, req.pixel, 0.062));
    h_->deliver();
    ASSERT_EQ(h_->controller.state(), WorkflowState::kGraspProposalShown);
  }
};

TEST_F(FailSafeWindow, StopNotAcknowledgedThenLatchedThenResumed) {
  proposeGrasp();
  const auto& req = h_->link.grasps.back();
  ASSERT_TRUE(h_->controller.confirm());
  h_->link.push(session::RobotStatus{req.id, Phase::kApproaching, 0.4, false, "approaching", 0});
  h_->deliver();
  QAction* resume = h_->window.actions().resume;
  ASSERT_NE(button(resume), nullptr);
  EXPECT_EQ(button(resume)->accessibleName(), "Resume");
  EXPECT_EQ(resume->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_R));
  EXPECT_FALSE(resume->isEnabled());

  // STOP pressed: red, unacknowledged, until the robot's status echoes it.
  QTest::mouseClick(button(h_->window.actions().stop), Qt::LeftButton);
  ASSERT_EQ(h_->controller.state(), WorkflowState::kStopped);
  EXPECT_EQ(chip(), "STOP NOT ACKNOWLEDGED");
  EXPECT_TRUE(message().startsWith("STOP not acknowledged")) << message().toStdString();
  EXPECT_TRUE(h_->window.statusStrip().messageLabel().styleSheet().contains("#FF6B6B"));
  EXPECT_FALSE(resume->isEnabled());
  // The link goes on answering with the old status: still unacknowledged.
  h_->link.push(session::RobotStatus{req.id, Phase::kApproaching, 0.5, false, "approaching", 0});
  h_->deliver();
  EXPECT_EQ(chip(), "STOP NOT ACKNOWLEDGED");
  EXPECT_TRUE(test::matchesGolden(h_->grab(), "operator_stop_unacknowledged"));

  // Acknowledged and latched by this station's STOP.
  h_->link.push(latched(Latch::kStop, true, true));
  h_->deliver();
  EXPECT_EQ(chip(), "LATCHED · press Resume");
  EXPECT_TRUE(message().startsWith("Stopped (STOP from this station) — press Resume"))
      << message().toStdString();
  EXPECT_TRUE(resume->isEnabled());
  EXPECT_TRUE(button(resume)->isEnabled());
  EXPECT_TRUE(test::matchesGolden(h_->grab(), "operator_latched"));

  // Resume by its shortcut: sent once; the window waits for the robot to clear the latch.
  activate();
  EXPECT_EQ(h_->link.resumes, 0);
  press(Qt::Key_R, Qt::ControlModifier);
  EXPECT_EQ(h_->link.resumes, 1);
  EXPECT_EQ(chip(), "LATCHED · press Resume");
  session::RobotStatus released;
  released.phase = Phase::kIdle;
  released.message = "idle";
  h_->link.push(released);
  h_->deliver();
  EXPECT_FALSE(resume->isEnabled());
  EXPECT_EQ(chip(), "STOPPED");
  EXPECT_EQ(message(), "idle");
}

TEST_F(FailSafeWindow, ConfirmIsRefusedWhileAnotherStationsStopLatchesTheRobot) {
  proposeGrasp();
  QAction* confirm = h_->window.actions().confirm;
  EXPECT_TRUE(confirm->isEnabled());
  h_->link.push(latched(Latch::kStop, false, false));
  h_->deliver();
  EXPECT_EQ(chip(), "LATCHED · press Resume");
  EXPECT_TRUE(message().startsWith("Stopped (STOP from another station) — press Resume"))
      << message().toStdString();
  EXPECT_FALSE(confirm->isEnabled());
  EXPECT_FALSE(button(confirm)->isEnabled());
  // Enter (Confirm's key) neither confirms nor resumes.
  activate();
  press(Qt::Key_Return);
  EXPECT_TRUE(h_->link.confirms.empty());
  EXPECT_EQ(h_->link.resumes, 0);
  EXPECT_FALSE(h_->controller.confirm().ok);
  EXPECT_TRUE(h_->link.confirms.empty());
  QTest::mouseClick(button(h_->window.actions().resume), Qt::LeftButton);
  EXPECT_EQ(h_->link.resumes, 1);
}

TEST_F(FailSafeWindow, StationLostAndBusyForAnotherStationAreNamed) {
  h_->link.push(latched(Latch::kStationLost, true, false));
  h_->deliver();
  EXPECT_EQ(chip(), "LATCHED · press Resume");
  EXPECT_TRUE(message().startsWith("Station lost — press Resume")) << message().toStdString();
  session::RobotStatus busy;
  busy.phase = Phase::kApproaching;
  busy.message = "approaching";
  busy.busyForAnotherStation = true;
  h_->link.push(busy);
  h_->deliver();
  EXPECT_EQ(chip(), "BUSY · another station");
  EXPECT_EQ(message(), "the robot is working for another station · approaching");
  EXPECT_FALSE(h_->window.actions().resume->isEnabled());
}

TEST_F(FailSafeWindow, TheHelpOverlayNamesTheStation) {
  h_->window.helpOverlay().setStationInfo("Station 3f2a09c1d4e5b677 · DDS domain 7");
  EXPECT_TRUE(h_->window.helpOverlay().accessibleDescription().contains("3f2a09c1d4e5b677"));
}

}  // namespace
}  // namespace pats::ui::testing
