// Screenshot goldens of the operator window over a real mOSD table scene, segmented by
// pats::vision, driven through the OperatorController on session's FakeRobotLink: live view,
// a selection with an added and a subtracted part, the tree browser after a jump, a grasp
// proposal (ghost gripper), execution, a rejection, the link lost. Each also checks the state
// behind the picture, so a golden cannot pass on a wrong workflow.
#include <gtest/gtest.h>

#include <QLabel>
#include <algorithm>
#include "pats/ui/status_strip.hpp"

#include <QAbstractButton>
#include <QApplication>
#include <QLabel>
#include <QWindow>
#include <QTest>
#include <QToolButton>
#include <QToolTip>
#include <QHelpEvent>

#include <opencv2/imgproc.hpp>

#include "harness.hpp"
#include "pats/ui/status_strip.hpp"
#include "pats/ui/control_panel.hpp"
#include "pats/ui/help_overlay.hpp"
#include "pats/ui/operator_actions.hpp"
#include "pats/ui/status_strip.hpp"
#include "pats/ui/test/golden.hpp"
#include "pats/ui/tree_browser.hpp"

namespace pats::ui::testing {
namespace {

using session::WorkflowState;
using test::matchesGolden;

class WidgetsGolden : public OperatorWindowTest {
 protected:
  /// Grasp point tool, tap on A: a request goes out; answers nothing yet.
  void requestGraspOnA() {
    selectA();
    h_->window.actions().graspPoint->trigger();
    h_->tapPixel(scene_->objectCentre(objectA()));
    ASSERT_EQ(h_->controller.state(), WorkflowState::kAwaitingGraspProposal);
    ASSERT_EQ(h_->link.grasps.size(), 1u);
  }
  void answerGrasp() {
    const auto& req = h_->link.grasps.back();
    h_->link.push(scene_->topGraspAt(req.id, req.pixel, 0.062));
    h_->deliver();
    ASSERT_EQ(h_->controller.state(), WorkflowState::kGraspProposalShown);
  }
};

TEST_F(WidgetsGolden, LiveView) {
  EXPECT_EQ(h_->controller.state(), WorkflowState::kLive);
  EXPECT_TRUE(h_->window.actions().stop->isEnabled());
  EXPECT_FALSE(h_->window.actions().confirm->isEnabled());
  EXPECT_TRUE(matchesGolden(h_->grab(), "operator_live_view"));
}

TEST_F(WidgetsGolden, SelectionWithAddedAndSubtractedParts) {
  // The tap on A selects the most salient segment there: both boxes. Subtract at B (tool
  // button, tap) takes the same segment, so "Down" refines the subtracted part until it is box B
  // alone; then add back a finer part at B's top (its label), again refined with "Down".
  selectA();
  const auto* sel = h_->controller.workflow().selection();
  const auto& tree = sel->snapshot().tree;
  const cv::Point b = scene_->objectCentre(objectB());
  ASSERT_TRUE(sel->contains(b.x, b.y)) << "the first selection should cover both objects";
  const double areaPair = sel->area();
  const double areaB = cv::countNonZero(scene_->labelled.objectMask(objectB()));
  auto tapButton = [&](QAction* a) {
    QTest::mouseClick(h_->window.controlPanel().buttonFor(a), Qt::LeftButton);
  };
  auto activeArea = [&] {
    return static_cast<double>(tree.area(sel->parts()[*sel->activeIndex()].node));
  };
  tapButton(h_->window.actions().subtract);
  EXPECT_EQ(h_->controller.tool(), Tool::kSubtract);
  h_->tapPixel(b);
  ASSERT_EQ(sel->parts().size(), 2u) << h_->controller.lastMessage().toStdString();
  for (int i = 0; i < 12 && activeArea() > 1.3 * areaB; ++i) tapButton(h_->window.actions().down);
  ASSERT_LE(activeArea(), 1.3 * areaB);
  EXPECT_GT(sel->area(), 0.2 * areaPair);
  EXPECT_LT(sel->area(), areaPair);
  EXPECT_FALSE(sel->contains(b.x, b.y));
  const double afterSubtract = sel->area();
  const cv::Rect boxB = cv::boundingRect(scene_->labelled.objectMask(objectB()));
  const cv::Point label(boxB.x + boxB.width / 2, boxB.y + boxB.height / 6);
  tapButton(h_->window.actions().add);
  h_->tapPixel(label);
  ASSERT_EQ(sel->parts().size(), 3u) << h_->controller.lastMessage().toStdString();
  for (int i = 0; i < 12 && activeArea() > 0.3 * areaB; ++i) tapButton(h_->window.actions().down);
  ASSERT_LE(activeArea(), 0.3 * areaB);
  EXPECT_GT(sel->area(), afterSubtract);
  EXPECT_LT(sel->area(), areaPair);
  EXPECT_TRUE(sel->contains(label.x, label.y));
  EXPECT_TRUE(h_->window.actions().undo->toolTip().contains("down", Qt::CaseInsensitive))
      << h_->window.actions().undo->toolTip().toStdString();
  EXPECT_TRUE(matchesGolden(h_->grab(), "operator_selection_add_subtract"));
}

TEST_F(WidgetsGolden, TreeBrowserJump) {
  selectA();
  TreeBrowser& tree = h_->window.treeBrowser();
  ASSERT_TRUE(test::waitUntil([&] { return tree.ladder().size() >= 3; }));  // rebuilt on a timer
  const auto ladder = tree.ladder();
  ASSERT_GE(ladder.size(), 3u);
  const vision::NodeId before = h_->controller.workflow().selection()->activeNode();
  // Tap the row two scales coarser than the active one.
  std::size_t activeRow = 0;
  for (std::size_t i = 0; i < ladder.size(); ++i)
    if (ladder[i] == before) activeRow = i;
  const std::size_t target = std::min(activeRow + 2, ladder.size() - 1);
  ASSERT_NE(target, activeRow);
  const QRect row = tree.rowRect(target);
  ASSERT_FALSE(row.isEmpty());
  QTest::mouseClick(tree.rows(), Qt::LeftButton, Qt::NoModifier, row.center());
  EXPECT_TRUE(test::waitUntil(
      [&] { return h_->controller.workflow().selection()->activeNode() == ladder[target]; }));
  EXPECT_TRUE(matchesGolden(h_->grab(), "operator_tree_browser_jump"));
}

// The rows are painted by one widget: an edit makes no widgets, the thumbnails are made for the
// rows that were painted (not the whole ladder), a press that slides to another row is no tap,
// and each row has its tooltip.
TEST_F(WidgetsGolden, TreeBrowserPaintsItsRowsInOneWidgetAndMakesOnlyTheThumbnailsInView) {
  selectA();
  TreeBrowser& tree = h_->window.treeBrowser();
  QWidget* rows = tree.rows();
  ASSERT_NE(rows, nullptr);
  // The ladder is rebuilt on a timer, scrolled to its active rung by a posted call, and its
  // thumbnails made when the rows in view are painted: wait for all three.
  const auto rowsInView = [&] {
    const QRect visible = rows->visibleRegion().boundingRect();
    std::size_t n = 0;
    for (std::size_t i = 0; i < tree.ladder().size(); ++i)
      n += tree.rowRect(i).intersects(visible) ? 1 : 0;
    return n;
  };
  ASSERT_TRUE(test::waitUntil([&] {
    return tree.ladder().size() >= 3 && rowsInView() > 0 && tree.thumbnailsMade() >= rowsInView();
  })) << tree.ladder().size() << " rungs, " << rowsInView() << " in view, "
      << tree.thumbnailsMade() << " thumbnails";
  const auto ladder = tree.ladder();
  EXPECT_TRUE(rows->findChildren<QWidget*>().isEmpty());
  const qsizetype widgetsBefore = h_->window.findChildren<QWidget*>().size();
  const std::size_t inView = rowsInView();
  if (ladder.size() > inView + 3) {
    EXPECT_LT(tree.thumbnailsMade(), ladder.size());
  }

  // An edit (one scale up) re-fills the rows: no new widget.
  const std::uint64_t revision = h_->controller.workflow().selection()->revision();
  QTest::mouseClick(h_->window.controlPanel().buttonFor(h_->window.actions().up), Qt::LeftButton);
  EXPECT_TRUE(test::waitUntil([&] {
    return h_->controller.workflow().selection()->revision() != revision && !tree.ladder().empty();
  }));
  EXPECT_EQ(h_->window.findChildren<QWidget*>().size(), widgetsBefore);

  // Press on one row, slide to the next, release: no jump.
  const auto* sel = h_->controller.workflow().selection();
  ASSERT_NE(sel, nullptr);
  const vision::NodeId before = sel->activeNode();
  std::size_t from = 0;
  while (from < tree.ladder().size() && tree.ladder()[from] == before) ++from;
  ASSERT_LT(from + 1, tree.ladder().size());
  const QRect a = tree.rowRect(from), b = tree.rowRect(from + 1);
  QTest::mousePress(rows, Qt::LeftButton, Qt::NoModifier, a.center());
  QTest::mouseMove(rows, b.center());
  QTest::mouseRelease(rows, Qt::LeftButton, Qt::NoModifier, b.center());
  test::settle(20);
  EXPECT_EQ(h_->controller.workflow().selection()->activeNode(), before);
  // A tap on it jumps.
  const vision::NodeId tapped = tree.ladder()[from];
  QTest::mouseClick(rows, Qt::LeftButton, Qt::NoModifier, a.center());
  EXPECT_TRUE(test::waitUntil(
      [&] { return h_->controller.workflow().selection()->activeNode() == tapped; }));

  // Each row's tooltip names its scale and says what a tap does; none between rows.
  QHelpEvent help(QEvent::ToolTip, a.center(), rows->mapToGlobal(a.center()));
  QApplication::sendEvent(rows, &help);
  EXPECT_TRUE(QToolTip::isVisible());
  EXPECT_TRUE(QToolTip::text().contains("Tap to jump to this scale")) << QToolTip::text().toStdString();
  QToolTip::hideText();
}

TEST_F(WidgetsGolden, GraspProposal) {
  requestGraspOnA();
  answerGrasp();
  EXPECT_TRUE(h_->window.actions().confirm->isEnabled());
  EXPECT_TRUE(h_->window.controlPanel().planText().contains("Planned in 0.84 s"))
      << h_->window.controlPanel().planText().toStdString();
  EXPECT_TRUE(matchesGolden(h_->grab(), "operator_grasp_proposal"));
}

TEST_F(WidgetsGolden, Executing) {
  requestGraspOnA();
  answerGrasp();
  QToolButton* confirm = h_->window.controlPanel().buttonFor(h_->window.actions().confirm);
  ASSERT_NE(confirm, nullptr);
  QTest::mouseClick(confirm, Qt::LeftButton);
  ASSERT_EQ(h_->controller.state(), WorkflowState::kExecuting);
  ASSERT_EQ(h_->link.confirms.size(), 1u);
  const session::RequestId id = h_->link.confirms.back();
  h_->clock.advance(1200 * kMs);
  h_->link.push(session::RobotStatus{id, session::Phase::kPlanning, 1.0, false, "planned", 0});
  h_->deliver();
  h_->clock.advance(1500 * kMs);
  h_->link.push(
      session::RobotStatus{id, session::Phase::kApproaching, 0.45, false, "approaching", 0});
  h_->deliver();
  h_->clock.advance(700 * kMs);
  h_->controller.setLiveFrame({h_->clock.now() - 45 * kMs, "camera", scene_->labelled.image});
  h_->window.update();
  EXPECT_EQ(h_->controller.state(), WorkflowState::kExecuting);
  ASSERT_TRUE(h_->controller.executionElapsed());
  EXPECT_NEAR(*h_->controller.executionElapsed(), 3.4, 1e-6);
  EXPECT_TRUE(h_->window.statusStrip().executorText().contains("APPROACHING"))
      << h_->window.statusStrip().executorText().toStdString();
  EXPECT_TRUE(matchesGolden(h_->grab(), "operator_executing"));
}

TEST_F(WidgetsGolden, GraspRejected) {
  requestGraspOnA();
  const auto& req = h_->link.grasps.back();
  session::Proposal p;
  p.requestId = req.id;
  p.feasible = false;
  p.reason = "no collision-free approach: the gripper would hit the neighbouring object";
  p.planningTime = 1.92;
  h_->link.push(p);
  h_->deliver();
  ASSERT_EQ(h_->controller.state(), WorkflowState::kGraspRejected);
  EXPECT_FALSE(h_->window.actions().confirm->isEnabled());
  EXPECT_EQ(h_->window.controlPanel().reasonText().toStdString(), p.reason);
  EXPECT_TRUE(matchesGolden(h_->grab(), "operator_grasp_rejected"));
}

TEST_F(WidgetsGolden, LinkLost) {
  h_->loseLink(6.5);
  EXPECT_TRUE(h_->window.statusStrip().executorText().contains("reconnecting"));
  EXPECT_TRUE(matchesGolden(h_->grab(), "operator_link_lost"));
}

// The status strip refreshes four times a second with changing rates and ages, and the
// executor's message can be long: the window keeps its size (a window that grew by 6 px at
// "done" made Qt make a new 1280×800 backing store: a 20–28 ms stall in the demo), and a chip
// whose text stays within its reserved width keeps its place.
TEST_F(WidgetsGolden, TheStatusStripNeverWidensTheWindowAndKeepsItsChipsInPlace) {
  const QSize size(MainWindow::kDefaultWidth, MainWindow::kDefaultHeight);
  ASSERT_EQ(h_->window.size(), size);
  StatusStrip& strip = h_->window.statusStrip();
  const auto chipXs = [&] {
    std::vector<int> xs;
    for (QLabel* label : strip.findChildren<QLabel*>())
      if (label->isVisible() && label->text().contains(" Hz · ")) xs.push_back(label->geometry().right());
    std::sort(xs.begin(), xs.end());
    return xs;
  };
  ASSERT_TRUE(test::waitUntil([&] { return chipXs().size() == 4U; }));
  const std::vector<int> before = chipXs();
  LinkHealth h = Harness::healthy();
  for (auto& t : h.topics) t.ageSeconds = 0.734;  // "… 734 ms"
  h.roundTripMs = 2345.0;
  h_->controller.setLinkHealth(h);
  test::settle(30);
  EXPECT_EQ(chipXs(), before) << "a three-digit age fits the reserved width";
  // Far more than fits: every topic slow and stale for minutes, a crashed child's long report.
  for (auto& t : h.topics) {
    t.rateHz = 99.9;
    t.ageSeconds = 1234;
    t.stale = true;
  }
  h.children = {{"pats-executor", std::string(300, 'x')}};
  h_->controller.setLinkHealth(h);
  test::settle(50);
  EXPECT_EQ(h_->window.size(), size);
  EXPECT_LE(h_->window.minimumSizeHint().width(), size.width());
}

// A new selection's overlay is built and painted into a layer off the GUI thread: right after
// the tap it is not current (the view still shows the old state), then it arrives and repaints
// only draw the layer; after a zoom the view paints it directly until the layer for the new
// view is made.
TEST_F(WidgetsGolden, SelectionOverlayIsCachedAndBlitted) {
  SceneView& view = h_->window.sceneView();
  selectA();
  EXPECT_FALSE(view.selectionOverlayCurrent());
  ASSERT_TRUE(test::waitUntil([&] { return view.selectionOverlayCurrent(); }));
  test::settle(20);
  view.resetPaintStats();
  for (int i = 0; i < 5; ++i) view.repaint();
  EXPECT_EQ(view.paintStats().layerBlits, 5);
  EXPECT_EQ(view.paintStats().directPaints, 0);
  view.zoomBy(1.5, QPointF(view.width() / 2.0, view.height() / 2.0));
  view.repaint();
  EXPECT_GE(view.paintStats().directPaints, 1);
  test::settle(200);  // the layer for the zoomed view
  view.resetPaintStats();
  view.repaint();
  EXPECT_EQ(view.paintStats().layerBlits, 1);
  EXPECT_EQ(view.paintStats().directPaints, 0);
  // An edit (Down) is current again only once its overlay is built.
  const std::uint64_t before = h_->controller.workflow().selection()->revision();
  h_->window.actions().down->trigger();
  ASSERT_NE(h_->controller.workflow().selection()->revision(), before)
      << h_->controller.lastMessage().toStdString();
  EXPECT_FALSE(view.selectionOverlayCurrent());
  EXPECT_TRUE(test::waitUntil([&] { return view.selectionOverlayCurrent(); }));
}

// The camera image is scaled to the view once per frame and view on a background thread; paints
// then draw that copy untransformed, and show the same pixels as drawing the image scaled; after
// a zoom the view scales it directly until the copy for the new view arrives.
TEST_F(WidgetsGolden, TheCameraImageIsDrawnFromACopyScaledOffTheGuiThread) {
  SceneView& view = h_->window.sceneView();
  test::settle(100);
  const QImage fromCopy = view.grab().toImage();
  view.resetPaintStats();
  for (int i = 0; i < 3; ++i) view.repaint();
  EXPECT_EQ(view.paintStats().imageBlits, 3);
  view.zoomBy(1.5, QPointF(view.width() / 2.0, view.height() / 2.0));
  view.resetPaintStats();
  view.repaint();
  EXPECT_EQ(view.paintStats().imageBlits, 0) << "no copy for the zoomed view yet";
  for (int i = 0; i < 200 && view.paintStats().imageBlits == 0; ++i) {
    test::settle(5);
    view.repaint();
  }
  EXPECT_GE(view.paintStats().imageBlits, 1) << "the copy for the zoomed view arrived";
  // Back to the fit view: the first paint scales the image itself, the later ones blit; both
  // the same picture as the copy made before the zoom.
  view.zoomBy(1.0 / 1.5, QPointF(view.width() / 2.0, view.height() / 2.0));
  const QImage direct = view.grab().toImage();
  const test::ImageDiff diff = test::diffImages(direct, fromCopy, 8);
  EXPECT_LE(diff.differingFraction(), 0.002) << diff.differingPixels << " pixels differ, max channel "
                                             << diff.maxChannelDelta;

  // A new camera frame (same size, same view): the paint draws the previous frame's copy, not
  // the new frame scaled on the GUI thread; the new frame's copy follows.
  view.resetPaintStats();
  for (int i = 0; i < 200 && view.paintStats().imageBlits == 0; ++i) {
    test::settle(5);
    view.repaint();
  }
  const QImage before = view.grab().toImage();
  cv::Mat flipped;
  cv::flip(scene_->labelled.image, flipped, 1);
  h_->controller.setLiveFrame({h_->clock.now(), "camera", flipped});
  view.resetPaintStats();
  view.repaint();
  EXPECT_EQ(view.paintStats().imageDirectDraws, 0);
  EXPECT_EQ(view.paintStats().previousFrameBlits, 1);
  EXPECT_LE(test::diffImages(view.grab().toImage(), before, 8).differingFraction(), 0.002);
  for (int i = 0; i < 200 && view.paintStats().imageBlits == view.paintStats().previousFrameBlits; ++i) {
    test::settle(5);
    view.repaint();
  }
  EXPECT_GT(view.paintStats().imageBlits, view.paintStats().previousFrameBlits) << "the new frame's copy arrived";
  EXPECT_EQ(view.paintStats().imageDirectDraws, 0);
  EXPECT_GE(test::diffImages(view.grab().toImage(), before, 8).differingFraction(), 0.2) << "the new frame is shown";
}

// Hover (mouse) previews what a tap would select — dashed outline and a label — without changing
// the selection; press-and-hold does the same for touch.
TEST_F(WidgetsGolden, HoverPreview) {
  selectA();
  const auto* sel = h_->controller.workflow().selection();
  const std::uint64_t revision = sel->revision();
  h_->window.actions().add->trigger();
  const cv::Rect boxB = cv::boundingRect(scene_->labelled.objectMask(objectB()));
  const cv::Point over(boxB.x + boxB.width / 2, boxB.y + boxB.height / 6);
  SceneView& view = h_->window.sceneView();
  QTest::mouseMove(&view, view.widgetPointOf(over).toPoint());
  test::settle(30);
  EXPECT_EQ(sel->revision(), revision) << "a hover must not edit";
  EXPECT_TRUE(matchesGolden(h_->grab(), "operator_hover_preview"));
  // Press and hold, then release without moving: the preview goes, the tap adds.
  QTest::mousePress(&view, Qt::LeftButton, Qt::NoModifier, view.widgetPointOf(over).toPoint());
  test::settle(600);
  QTest::mouseRelease(&view, Qt::LeftButton, Qt::NoModifier, view.widgetPointOf(over).toPoint());
  EXPECT_TRUE(test::waitUntil([&] { return sel->parts().size() == 2u; })) << sel->parts().size();
}

// Every action has a keyboard shortcut, and the help overlay lists them: keys drive the same
// workflow as the buttons (tool, scale, undo, STOP), F1 shows the overlay, a key closes it.
TEST_F(WidgetsGolden, KeyboardShortcutsAndHelpOverlay) {
  for (QAction* a : h_->window.actions().all())
    EXPECT_FALSE(a->shortcut().isEmpty()) << a->text().toStdString();
  selectA();
  // No window manager under Xvfb: make the window the active one by hand (window shortcuts
  // need it; STOP is an application-wide shortcut).
  h_->window.windowHandle()->requestActivate();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&h_->window));
  QWidget* focus = &h_->window;
  QTest::keyClick(focus, Qt::Key_A);
  EXPECT_EQ(h_->controller.tool(), Tool::kAdd);
  QTest::keyClick(focus, Qt::Key_X);
  EXPECT_EQ(h_->controller.tool(), Tool::kSubtract);
  const auto* sel = h_->controller.workflow().selection();
  const vision::NodeId before = sel->activeNode();
  QTest::keyClick(focus, Qt::Key_PageUp);
  EXPECT_NE(sel->activeNode(), before);
  QTest::keyClick(focus, Qt::Key_Z, Qt::ControlModifier);
  EXPECT_EQ(sel->activeNode(), before);
  QTest::keyClick(focus, Qt::Key_F1);
  EXPECT_TRUE(test::waitUntil([&] { return h_->window.helpOverlay().isVisible(); }));
  EXPECT_TRUE(matchesGolden(h_->grab(), "operator_help_overlay"));
  QTest::keyClick(&h_->window.helpOverlay(), Qt::Key_Escape);
  EXPECT_FALSE(h_->window.helpOverlay().isVisible());
  QTest::keyClick(focus, Qt::Key_Space);  // STOP, from anywhere
  EXPECT_EQ(h_->link.stops, 1);
  EXPECT_EQ(h_->controller.state(), WorkflowState::kStopped);
}

}  // namespace
}  // namespace pats::ui::testing
