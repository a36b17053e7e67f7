#pragma once
/// \file
/// \brief The operator window over a real scene, driven like the product: an OperatorController
/// on session's in-memory FakeRobotLink (what the robot answers is pushed by the test) and a
/// manual clock (so ages and elapsed times in screenshots are fixed), the theme of the app, the
/// pinned window size, and taps delivered as mouse events on the scene view. Test code only.

#include <gtest/gtest.h>

#include <QApplication>
#include <QTest>
#include <QWindow>
#include <functional>
#include <memory>

#include "pats/session/testing/fake_robot_link.hpp"
#include "pats/ui/main_window.hpp"
#ifdef PATS_UI_HAS_CLOUD
#include "pats/ui/cloud_view.hpp"
#endif
#include "pats/ui/operator_controller.hpp"
#include "pats/ui/scene_view.hpp"
#include "pats/ui/test/widget_capture.hpp"
#include "pats/ui/theme.hpp"
#include "scene_fixture.hpp"

namespace pats::ui::testing {

inline constexpr session::TimeNs kMs = 1'000'000;

struct Harness {
  explicit Harness(const RealScene& s)
      : scene(s), clock(s.snapshot->stamp + 40 * kMs), controller(link, clock), window(controller) {}

  /// Live frame (the scene's image stamped like the snapshot), preview cloud, a healthy link.
  void feedLive() {
    controller.setLiveFrame({scene.snapshot->stamp, "camera", scene.labelled.image});
    controller.setPreviewCloud(scene.preview);
    controller.setLinkHealth(healthy());
  }
  static LinkHealth healthy() {
    LinkHealth h;
    h.executorAlive = true;
    h.everConnected = true;
    h.roundTripMs = 3.4;
    h.simulatedRobot = true;
    h.topics = {{"camera", 15.0, 0.04, false},
                {"cloud", 5.0, 0.12, false},
                {"joints", 100, 0.01, false},
                {"status", 10, 0.05, false}};
    return h;
  }
  /// The executor silent after it had answered, every topic `seconds` old and the last frame
  /// as old as they say.
  void loseLink(double seconds) {
    LinkHealth lost = healthy();
    lost.executorAlive = false;
    lost.roundTripMs.reset();
    for (auto& t : lost.topics) {
      t.rateHz = 0;
      t.ageSeconds = seconds;
      t.stale = true;
    }
    controller.setLinkHealth(lost);
    clock.advance(static_cast<session::TimeNs>(seconds * 1000) * kMs);
    window.update();
  }
  bool show() {
    return test::showExposed(window, {MainWindow::kDefaultWidth, MainWindow::kDefaultHeight});
  }
  /// A left click (press + release) on the scene view at image pixel `px`.
  void tapPixel(cv::Point px) {
    SceneView& view = window.sceneView();
    QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier,
                      view.widgetPointOf(px).toPoint());
    test::settle(20);
  }
  /// Delivers what the fake robot pushed (the wakeup posts a queued update).
  void deliver() { test::settle(30); }
  /// The window as drawn; the layout must keep the pinned size whatever it shows.
  QImage grab() {
    test::settle(30);
    // The selection's overlay is built on the scene view's background thread.
    EXPECT_TRUE(test::waitUntil([this] { return window.sceneView().selectionOverlayCurrent(); }));
    test::settle(5);  // its repaint
#ifdef PATS_UI_HAS_CLOUD
    // The 3D view renders on its own thread: wait for the frame with every change so far.
    if (CloudView* cloud = window.cloudView()) {
      EXPECT_TRUE(test::waitUntil([cloud] { return cloud->frameCurrent(); }));
    }
#endif
    EXPECT_EQ(window.size(), QSize(MainWindow::kDefaultWidth, MainWindow::kDefaultHeight));
    return test::capture(window);
  }

  const RealScene& scene;
  session::testing::FakeRobotLink link;
  session::testing::ManualClock clock;
  OperatorController controller;
  MainWindow window;
};

/// A test over the operator window on the real scene, shown at the pinned size and fed live;
/// skipped when the shared data is absent.
class OperatorWindowTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = realScene();
    if (scene_ == nullptr) GTEST_SKIP() << "shared data absent: " PATS_SHARED_DATA_DIR;
    ASSERT_GE(scene_->labelled.objects.size(), 2u);
    static const bool themed = applyTheme(*qApp);
    ASSERT_TRUE(themed);
    h_ = std::make_unique<Harness>(*scene_);
    h_->feedLive();
    ASSERT_TRUE(h_->show());
  }
  int objectA() const { return scene_->labelled.objects[0]; }
  int objectB() const { return scene_->labelled.objects[1]; }
  /// Selects object A with a tap on the (already segmented) snapshot.
  void selectA() {
    ASSERT_TRUE(h_->controller.selectOn(scene_->snapshot, scene_->objectCentre(objectA())));
    ASSERT_EQ(h_->controller.state(), session::WorkflowState::kSelecting);
  }
  /// Makes the window the active one: keys reach its focus widget and window shortcuts only
  /// then (there is no window manager under Xvfb).
  void activate() {
    h_->window.windowHandle()->requestActivate();
    ASSERT_TRUE(QTest::qWaitForWindowActive(&h_->window));
  }
  /// A key press and release on the application's focus widget, as the keyboard would send it.
  static void press(int key, Qt::KeyboardModifiers mods = Qt::NoModifier) {
    QWidget* focus = QApplication::focusWidget();
    ASSERT_NE(focus, nullptr);
    QTest::keyClick(focus, static_cast<Qt::Key>(key), mods);
  }

  const RealScene* scene_ = nullptr;
  std::unique_ptr<Harness> h_;
};

}  // namespace pats::ui::testing
