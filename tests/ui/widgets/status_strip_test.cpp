// The status strip: the state chip says one thing for every workflow state and executor phase
// (no word twice; "AWAITING CONFIRMATION", not the executor's "planning", while Confirm is
// offered), and a long executor message is shown whole, word-wrapped (no elision, no tooltip
// needed), at the pinned 1280×800 and at 1024×600, without resizing the window.
#include <gtest/gtest.h>

#include <QAction>
#include <QLabel>
#include <QRegularExpression>
#include <set>

#include "harness.hpp"
#include "pats/ui/operator_actions.hpp"
#include "pats/ui/status_strip.hpp"
#include "pats/ui/test/golden.hpp"

namespace pats::ui::testing {
namespace {

using session::Phase;
using session::WorkflowState;

constexpr WorkflowState kAllStates[] = {WorkflowState::kLive,
                                        WorkflowState::kSelecting,
                                        WorkflowState::kGraspPointChosen,
                                        WorkflowState::kAwaitingGraspProposal,
                                        WorkflowState::kGraspProposalShown,
                                        WorkflowState::kGraspRejected,
                                        WorkflowState::kExecuting,
                                        WorkflowState::kHolding,
                                        WorkflowState::kPlacePointChosen,
                                        WorkflowState::kAwaitingPlaceProposal,
                                        WorkflowState::kPlaceProposalShown,
                                        WorkflowState::kPlaceRejected,
                                        WorkflowState::kPlacing,
                                        WorkflowState::kDone,
                                        WorkflowState::kFailed,
                                        WorkflowState::kStopped};
constexpr Phase kAllPhases[] = {Phase::kIdle,     Phase::kPlanning,  Phase::kApproaching,
                                Phase::kGrasping, Phase::kLifting,   Phase::kHolding,
                                Phase::kPlacing,  Phase::kReleasing, Phase::kRetreating,
                                Phase::kDone,     Phase::kStopped,   Phase::kFailed};

/// The words of a chip ("·" and "…" are no words).
std::vector<QString> words(const QString& text) {
  QString plain = text;
  plain.remove(QChar(0x2026));
  const QStringList list = plain.split(QRegularExpression("[\\s·]+"), Qt::SkipEmptyParts);
  return {list.begin(), list.end()};
}

TEST(StatusStripStateChip, SaysOneThingInEveryStateAndPhase) {
  LinkHealth alive = Harness::healthy();
  for (const WorkflowState state : kAllStates)
    for (const Phase phase : kAllPhases)
      for (const bool holding : {false, true}) {
        session::RobotStatus status;
        status.phase = phase;
        status.holding = holding;
        status.message = "holding";
        const QString text = StatusStrip::stateText(stationStatus(state, status, alive, 0.04));
        SCOPED_TRACE(std::string(session::toString(state)) + " / " + session::toString(phase) +
                     (holding ? " / holding" : ""));
        ASSERT_FALSE(text.isEmpty());
        std::set<QString> seen;
        for (const QString& w : words(text))
          EXPECT_TRUE(seen.insert(w.toUpper()).second) << "repeated word in " << text.toStdString();
        if (confirmOffered(state)) {
          EXPECT_EQ(text, "AWAITING CONFIRMATION");
        } else {
          EXPECT_FALSE(text.contains("CONFIRM")) << text.toStdString();
        }
      }
  // Without the executor: one alarm, whatever the workflow believes.
  LinkHealth lost = alive;
  lost.executorAlive = false;
  EXPECT_EQ(StatusStrip::stateText(
                stationStatus(WorkflowState::kGraspProposalShown, std::nullopt, lost, 6.5)),
            QString("LINK LOST · reconnecting…"));
  lost.everConnected = false;
  EXPECT_EQ(StatusStrip::stateText(stationStatus(WorkflowState::kLive, std::nullopt, lost, 0)),
            QString("CONNECTING…"));
}

class StatusStripWindow : public OperatorWindowTest {
 protected:
  void pushMessage(const std::string& message) {
    h_->link.push(session::RobotStatus{0, Phase::kIdle, 0, false, message, 0});
    h_->deliver();
  }
};

// The message that used to end in "side grasp, 6.9 cm wid…": whole, on at most two lines.
TEST_F(StatusStripWindow, ShowsALongExecutorMessageWholeAt1280x800And1024x600) {
  const std::string longMessage =
      "side grasp, 6.9 cm wide, approaching from the cabinet's open side at 12 cm/s; then "
      "closing to 6.5 cm and lifting 5 cm before the retreat";
  const QLabel& label = h_->window.statusStrip().messageLabel();
  for (const QSize size : {QSize(1280, 800), QSize(1024, 600)}) {
    SCOPED_TRACE(std::to_string(size.width()) + "x" + std::to_string(size.height()));
    h_->window.resize(size);
    test::settle(50);
    pushMessage("ready");
    EXPECT_EQ(label.text(), "ready");
    const QSize before = h_->window.size();
    pushMessage(longMessage);
    test::settle(30);
    EXPECT_EQ(h_->window.size(), before) << "the strip never resizes the window";
    EXPECT_EQ(h_->window.width(), size.width());
    EXPECT_EQ(label.text().toStdString(), longMessage);
    EXPECT_TRUE(label.isVisible());
    EXPECT_TRUE(label.toolTip().isEmpty());
    EXPECT_GE(label.width(), 400);
    // The whole text fits the label as wrapped: nothing is cut or elided.
    EXPECT_LE(label.heightForWidth(label.width()), label.height())
        << "width " << label.width() << ", height " << label.height();
    const QRect wrapped = label.fontMetrics().boundingRect(
        label.contentsRect(), Qt::TextWordWrap | Qt::AlignLeft, label.text());
    EXPECT_LE(wrapped.height(), label.contentsRect().height());
    EXPECT_GT(wrapped.height(), label.fontMetrics().lineSpacing()) << "it needed two lines";
    if (size.width() == 1024) {
      test::settle(30);
      EXPECT_TRUE(test::matchesGolden(test::capture(h_->window.statusStrip()),
                                      "status_strip_long_message_1024"));
    }
  }
}

// The executor still reports "planning" while its proposal is shown: the chip follows the
// workflow (Confirm is offered), not the executor's phase.
TEST_F(StatusStripWindow, SaysAwaitingConfirmationWhileConfirmIsOffered) {
  selectA();
  h_->window.actions().graspPoint->trigger();
  h_->tapPixel(scene_->objectCentre(objectA()));
  ASSERT_EQ(h_->link.grasps.size(), 1u);
  const auto& req = h_->link.grasps.back();
  h_->link.push(session::RobotStatus{req.id, Phase::kPlanning, 0.5, false, "planning", 0});
  h_->deliver();
  EXPECT_EQ(h_->window.statusStrip().executorText(), "PLANNING");
  h_->link.push(scene_->topGraspAt(req.id, req.pixel, 0.062));
  h_->link.push(session::RobotStatus{req.id, Phase::kPlanning, 1.0, false, "planned", 0});
  h_->deliver();
  ASSERT_EQ(h_->controller.state(), WorkflowState::kGraspProposalShown);
  EXPECT_TRUE(h_->window.actions().confirm->isEnabled());
  EXPECT_EQ(h_->window.statusStrip().executorText(), "AWAITING CONFIRMATION");
}

}  // namespace
}  // namespace pats::ui::testing
