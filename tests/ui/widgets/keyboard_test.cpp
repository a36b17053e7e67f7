// Keyboard-only operation of the operator window: the image's pixel cursor (arrows, Shift for
// big steps, Enter taps in the current mode: select, grasp point; Enter confirms while a
// proposal is offered; + zooms about the cursor and the view follows it), Tab through every
// control with a visible focus ring and Enter clicking the focused button, Space STOP whatever
// has the focus, the tree browser's rows by Up / Down / Enter without the scale shortcuts firing.
#include <gtest/gtest.h>

#include <QAbstractButton>
#include <QAction>
#include <QToolButton>
#include <set>

#include "harness.hpp"
#include "pats/ui/control_panel.hpp"
#include "pats/ui/operator_actions.hpp"
#include "pats/ui/test/golden.hpp"
#include "pats/ui/tree_browser.hpp"

namespace pats::ui::testing {
namespace {

using session::WorkflowState;

class Keyboard : public OperatorWindowTest {
 protected:
  /// Moves the scene view's cursor to within a small step of `target` by arrow keys, big steps
  /// (Shift) while far.
  void moveCursorTo(cv::Point target) {
    SceneView& view = h_->window.sceneView();
    constexpr int kSmall = 4, kBig = 32;
    for (int guard = 0; guard < 500; ++guard) {
      const cv::Point c = view.cursorPixel();
      const int dx = target.x - c.x, dy = target.y - c.y;
      if (std::abs(dx) < kSmall && std::abs(dy) < kSmall) return;
      const bool horizontal = std::abs(dx) >= kSmall;
      const int d = horizontal ? dx : dy;
      const int key =
          horizontal ? (d > 0 ? Qt::Key_Right : Qt::Key_Left) : (d > 0 ? Qt::Key_Down : Qt::Key_Up);
      press(key, std::abs(d) >= kBig ? Qt::ShiftModifier : Qt::NoModifier);
    }
    FAIL() << "the cursor did not reach the target";
  }
};

TEST_F(Keyboard, SelectsGraspsAndConfirmsWithArrowsAndEnter) {
  activate();
  SceneView& view = h_->window.sceneView();
  ASSERT_EQ(QApplication::focusWidget(), &view) << "the image has the focus first";
  const cv::Point centre = scene_->objectCentre(objectA());
  const cv::Point start = view.cursorPixel();
  moveCursorTo(centre);
  const cv::Point cursor = view.cursorPixel();
  EXPECT_NE(cursor, start);
  EXPECT_EQ(h_->controller.state(), WorkflowState::kLive) << "arrows only move the cursor";
  press(Qt::Key_Return);
  ASSERT_TRUE(
      test::waitUntil([&] { return h_->controller.state() == WorkflowState::kSelecting; }))
      << h_->controller.lastMessage().toStdString();
  const auto* sel = h_->controller.workflow().selection();
  ASSERT_NE(sel, nullptr);
  EXPECT_TRUE(sel->contains(cursor.x, cursor.y));
  EXPECT_TRUE(sel->contains(centre.x, centre.y));
  EXPECT_TRUE(test::matchesGolden(h_->grab(), "operator_keyboard_cursor"));

  // G: the grasp tool; Enter: the grasp point at the cursor.
  press(Qt::Key_G);
  EXPECT_EQ(h_->controller.tool(), Tool::kGraspPoint);
  press(Qt::Key_Enter, Qt::KeypadModifier);
  ASSERT_EQ(h_->controller.state(), WorkflowState::kAwaitingGraspProposal)
      << h_->controller.lastMessage().toStdString();
  ASSERT_EQ(h_->link.grasps.size(), 1u);
  EXPECT_EQ(h_->link.grasps.back().pixel, cursor);
  const auto& req = h_->link.grasps.back();
  h_->link.push(scene_->topGraspAt(req.id, req.pixel, 0.062));
  h_->deliver();
  ASSERT_EQ(h_->controller.state(), WorkflowState::kGraspProposalShown);
  // With Confirm offered, Enter on the image confirms (its shortcut), it does not tap again.
  press(Qt::Key_Return);
  EXPECT_EQ(h_->controller.state(), WorkflowState::kExecuting);
  EXPECT_EQ(h_->link.confirms.size(), 1u);
  EXPECT_EQ(h_->link.grasps.size(), 1u);
}

TEST_F(Keyboard, TabReachesEveryEnabledButtonAndEnterClicksTheFocusedOne) {
  selectA();
  test::settle(30);
  activate();
  std::set<QWidget*> reached;
  for (int i = 0; i < 80; ++i) {
    reached.insert(QApplication::focusWidget());
    press(Qt::Key_Tab);
  }
  EXPECT_EQ(h_->link.stops, 0);
  EXPECT_EQ(h_->controller.state(), WorkflowState::kSelecting) << "Tab acts on nothing";
  EXPECT_TRUE(reached.count(&h_->window.sceneView()));
  EXPECT_TRUE(reached.count(h_->window.treeBrowser().rows()));
  int buttons = 0;
  for (QAbstractButton* b : h_->window.findChildren<QAbstractButton*>()) {
    if (!b->isVisible() || !b->isEnabled()) continue;
    ++buttons;
    EXPECT_TRUE(reached.count(b)) << b->text().toStdString() << " is not reached by Tab";
  }
  EXPECT_GE(buttons, 12);

  // The focused button shows the white ring; Enter clicks it.
  const OperatorActions& actions = h_->window.actions();
  QToolButton* add = h_->window.controlPanel().buttonFor(actions.add);
  ASSERT_NE(add, nullptr);
  const QPoint edgeAt = add->mapTo(&h_->window, QPoint(1, add->height() / 2));
  const auto edge = [&] { return test::capture(h_->window).pixel(edgeAt); };
  h_->window.sceneView().setFocus(Qt::TabFocusReason);
  test::settle(20);
  const QRgb unfocused = edge();
  add->setFocus(Qt::TabFocusReason);
  test::settle(20);
  const QRgb focused = edge();
  EXPECT_NE(focused, unfocused);
  EXPECT_GE(qRed(focused), 230);
  EXPECT_GE(qGreen(focused), 230);
  EXPECT_GE(qBlue(focused), 230);
  press(Qt::Key_Return);
  EXPECT_EQ(h_->controller.tool(), Tool::kAdd);
  EXPECT_EQ(h_->controller.state(), WorkflowState::kSelecting);
  // Space is STOP, also with a button focused.
  press(Qt::Key_Space);
  EXPECT_EQ(h_->link.stops, 1);
  EXPECT_EQ(h_->controller.state(), WorkflowState::kStopped);
}

TEST_F(Keyboard, TreeRowsTakeUpDownAndEnter) {
  selectA();
  test::settle(30);
  activate();
  TreeBrowser& tree = h_->window.treeBrowser();
  const auto ladder = tree.ladder();
  ASSERT_GE(ladder.size(), 3u);
  const auto* sel = h_->controller.workflow().selection();
  const vision::NodeId before = sel->activeNode();
  tree.rows()->setFocus(Qt::TabFocusReason);
  test::settle(10);
  const std::size_t activeRow =
      static_cast<std::size_t>(std::find(ladder.begin(), ladder.end(), before) - ladder.begin());
  ASSERT_LT(activeRow, ladder.size());
  const bool down = activeRow + 1 < ladder.size();
  press(down ? Qt::Key_Down : Qt::Key_Up);
  EXPECT_EQ(sel->activeNode(), before) << "the arrows move the rows' cursor, not the scale";
  press(Qt::Key_Return);
  EXPECT_EQ(sel->activeNode(), ladder[down ? activeRow + 1 : activeRow - 1]);
  EXPECT_EQ(h_->controller.state(), WorkflowState::kSelecting);
}

// With the image focused, + zooms about the cursor and the view follows the cursor (the
// keyboard's pan).
TEST_F(Keyboard, ZoomsAboutTheCursorAndFollowsIt) {
  activate();
  SceneView& view = h_->window.sceneView();
  ASSERT_EQ(QApplication::focusWidget(), &view);
  moveCursorTo(scene_->objectCentre(objectA()));
  const QPointF before = view.widgetPointOf(view.cursorPixel());
  for (int i = 0; i < 3; ++i) press(Qt::Key_Plus);
  EXPECT_GT(view.zoom(), 1.5);
  // Horizontally the anchor holds; vertically the letterboxed image cannot pan yet.
  EXPECT_NEAR(view.widgetPointOf(view.cursorPixel()).x(), before.x(), 1.5);
  EXPECT_TRUE(QRectF(view.rect()).contains(view.widgetPointOf(view.cursorPixel())));
  for (int i = 0; i < 25; ++i) press(Qt::Key_Right, Qt::ShiftModifier);
  const QPointF after = view.widgetPointOf(view.cursorPixel());
  EXPECT_TRUE(QRectF(view.rect()).contains(after)) << after.x() << ", " << after.y();
  EXPECT_EQ(h_->controller.state(), WorkflowState::kLive);
}

}  // namespace
}  // namespace pats::ui::testing
