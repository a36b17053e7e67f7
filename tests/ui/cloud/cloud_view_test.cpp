// The cloud view under Xvfb + Mesa llvmpipe: a real mOSD scene with a selected object, a ghost
// gripper and a place target against its golden screenshot; the highlight's pixel mapping; bad
// clouds; mouse and touch camera moves.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <limits>
#include <memory>
#include <vector>
#include <algorithm>

#include <gtest/gtest.h>
#include <QPointingDevice>
#include <QTest>

#include "mosd_preview.hpp"
#include "pats/common/thread_priority.hpp"
#include "pats/ui/cloud_view.hpp"
#include "pats/ui/test/golden.hpp"
#include "pats/ui/test/widget_capture.hpp"

namespace pats::ui::test {
namespace {

constexpr QSize kViewSize(800, 600);
constexpr int kObject = 3;  // the dark can on the left (test31)

double distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

/// Waits until the frame shown includes every change made so far (the render thread renders
/// them), then captures the widget.
QImage renderNow(CloudView& view) {
  EXPECT_TRUE(waitUntil([&] { return view.frameCurrent(); })) << "no frame from the render thread";
  return capture(view);
}

class CloudViewMosd : public ::testing::Test {
 protected:
  // Loaded once for the suite; skipped (as the project's data-driven tests are) when the shared
  // data is not there, a failure when it is there but cannot be read.
  void SetUp() override {
    const std::string file = std::string(PATS_SHARED_DATA_DIR) + "/rgbd/pcl_mosd/test31.pcd";
    if (!std::filesystem::exists(file)) GTEST_SKIP() << "no mOSD scene at " << file;
    if (!preview_) preview_ = std::make_unique<MosdPreview>(loadMosdPreview("test31.pcd", 2));
  }
  static void TearDownTestSuite() { preview_.reset(); }
  static std::unique_ptr<MosdPreview> preview_;
};
std::unique_ptr<MosdPreview> CloudViewMosd::preview_;

TEST_F(CloudViewMosd, SelectionProposalAndPlaceTargetMatchGolden) {
  const MosdPreview& p = *preview_;
  ASSERT_EQ(p.cloud->width, 320);
  ASSERT_EQ(p.cloud->height, 240);
  CloudView view;
  view.setViewpoint(p.cameraInBase());
  view.setCloud(p.cloud);
  const cv::Mat1b mask = p.scene.objectMask(kObject);
  view.setHighlight(mask);
  view.showProposal(topGraspProposal(p, kObject));
  view.setPlaceTarget(tablePointNear(p, kObject, {-0.05, 0.15}));
  ASSERT_TRUE(showExposed(view, kViewSize));

  // Counted independently on the full-resolution scene: preview point (r, c) is pixel (2c, 2r).
  std::size_t finite = 0, selected = 0;
  for (int v = 0; v < 480; v += 2)
    for (int u = 0; u < 640; u += 2) {
      const cv::Vec3d q = p.pointInBase(u, v);
      if (!std::isfinite(q[0])) continue;
      ++finite;
      if (mask(v, u) != 0) ++selected;
    }
  EXPECT_EQ(view.visiblePoints(), finite);
  EXPECT_EQ(view.highlightedPoints(), selected);
  EXPECT_GT(selected, 500u);

  const QImage image = renderNow(view);
  ASSERT_EQ(image.size(), kViewSize);
  EXPECT_GT(view.lastFrameMs(), 0.0);
  // Not a black or empty frame: most of the view is cloud, and the accents are there.
  const QRgb corner = image.pixel(2, image.height() - 3);
  EXPECT_GT(nonBackgroundFraction(image, corner, 24), 0.3);
  int amber = 0, green = 0, magenta = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const QRgb c = image.pixel(x, y);
      const int r = qRed(c), g = qGreen(c), b = qBlue(c);
      if (r > 150 && g > 90 && g < 200 && b < 60 && r > g + 40) ++amber;
      if (g > 120 && g > r + 40 && g > b + 20) ++green;
      if (r > 120 && b > 100 && g < 90) ++magenta;
    }
  EXPECT_GT(amber, 2000) << "selection highlight";
  EXPECT_GT(green, 800) << "ghost gripper";
  EXPECT_GT(magenta, 150) << "place target";
  EXPECT_TRUE(matchesGolden(image, "cloud_view_mosd_selection",
                            GoldenOptions{.channelTolerance = 24, .allowedFraction = 0.01}));
}

TEST_F(CloudViewMosd, WithoutViewpointLooksFromTheRobotsSide) {
  // No camera pose known (no /tf_static yet): the default eye is above the base origin, looking
  // down at 45° or more, at the main window's side-panel size (300 × 250).
  const MosdPreview& p = *preview_;
  CloudView view;
  view.setCloud(p.cloud);
  view.setHighlight(p.scene.objectMask(kObject));
  view.showProposal(topGraspProposal(p, kObject));
  ASSERT_TRUE(showExposed(view, QSize(300, 250)));
  const auto eye = view.cameraPosition();
  const auto focal = view.cameraFocalPoint();
  const double horizontal = std::hypot(eye[0] - focal[0], eye[1] - focal[1]);
  EXPECT_GE(eye[2] - focal[2], horizontal * 0.999) << "looks down at 45 degrees or more";
  // The eye is on the base origin's side of the cloud: closer to the origin than the focus is.
  EXPECT_LT(std::hypot(eye[0], eye[1]), std::hypot(focal[0], focal[1]) + horizontal);
  const QImage image = renderNow(view);
  EXPECT_TRUE(matchesGolden(image, "cloud_view_mosd_robot_side",
                            GoldenOptions{.channelTolerance = 24, .allowedFraction = 0.01}));
}

TEST_F(CloudViewMosd, AutoFrameFocusesTheSelectionAndProposal) {
  // The side-panel view with auto-frame: the selected can, its ghost and the place target fill
  // the view; without a selection, or after the operator moved the camera, it does not follow.
  const MosdPreview& p = *preview_;
  CloudView view;
  view.setAutoFrame(true);
  view.setCloud(p.cloud);
  ASSERT_TRUE(showExposed(view, QSize(300, 250)));
  const double wholeDistance = distance(view.cameraPosition(), view.cameraFocalPoint());
  view.setHighlight(p.scene.objectMask(kObject));
  const auto proposal = topGraspProposal(p, kObject);
  view.showProposal(proposal);
  view.setPlaceTarget(tablePointNear(p, kObject, {-0.05, 0.15}));
  const double focusDistance = distance(view.cameraPosition(), view.cameraFocalPoint());
  EXPECT_LT(focusDistance, 0.7 * wholeDistance);
  // The focus is near the can (within 15 cm of the grasp point, horizontally).
  const auto focal = view.cameraFocalPoint();
  EXPECT_LT(std::hypot(focal[0] - proposal.pose.position[0], focal[1] - proposal.pose.position[1]),
            0.15);
  const QImage image = renderNow(view);
  EXPECT_TRUE(matchesGolden(image, "cloud_view_mosd_auto_frame",
                            GoldenOptions{.channelTolerance = 24, .allowedFraction = 0.01}));
  // Cleared selection: the whole cloud again.
  view.setHighlight(cv::Mat1b());
  view.clearProposal();
  view.clearPlaceTarget();
  EXPECT_NEAR(distance(view.cameraPosition(), view.cameraFocalPoint()), wholeDistance,
              1e-6 * wholeDistance);
  // Once the operator moves the camera, a new selection leaves it where it is.
  view.orbit(30, 0);
  const auto eye = view.cameraPosition();
  view.setHighlight(p.scene.objectMask(kObject));
  EXPECT_LT(distance(view.cameraPosition(), eye), 1e-9);
}

TEST_F(CloudViewMosd, InfeasibleProposalAndClearedTargetDrawNothing) {
  const MosdPreview& p = *preview_;
  CloudView view;
  view.setViewpoint(p.cameraInBase());
  view.setCloud(p.cloud);
  ASSERT_TRUE(showExposed(view, QSize(400, 300)));
  const QImage plain = renderNow(view);

  auto proposal = topGraspProposal(p, kObject);
  view.showProposal(proposal);
  view.setPlaceTarget(tablePointNear(p, kObject, {-0.05, 0.15}));
  const QImage marked = renderNow(view);
  EXPECT_GT(diffImages(marked, plain, 24).differingPixels, 400u);

  proposal.feasible = false;
  view.showProposal(proposal);
  view.clearPlaceTarget();
  const QImage cleared = renderNow(view);
  EXPECT_EQ(diffImages(cleared, plain, 2).differingPixels, 0u);
}

TEST_F(CloudViewMosd, MouseOrbitsZoomsPansAndDoubleClickResets) {
  const MosdPreview& p = *preview_;
  CloudView view;
  view.setViewpoint(p.cameraInBase());
  view.setCloud(p.cloud);
  ASSERT_TRUE(showExposed(view, QSize(400, 300)));
  renderNow(view);
  const auto eye0 = view.cameraPosition();
  const auto focal0 = view.cameraFocalPoint();
  const double d0 = distance(eye0, focal0);

  // Left drag: orbit about the focal point (distance kept, eye moved).
  QTest::mousePress(&view, Qt::LeftButton, {}, QPoint(200, 150));
  QTest::mouseMove(&view, QPoint(260, 150));
  QTest::mouseMove(&view, QPoint(300, 170));
  QTest::mouseRelease(&view, Qt::LeftButton, {}, QPoint(300, 170));
  EXPECT_GT(distance(view.cameraPosition(), eye0), 0.1 * d0);
  EXPECT_LT(distance(view.cameraFocalPoint(), focal0), 1e-9);
  EXPECT_NEAR(distance(view.cameraPosition(), view.cameraFocalPoint()), d0, 1e-6 * d0);

  // Wheel: two notches forward zoom in by 1.1² (closer).
  QWheelEvent wheel(QPointF(200, 150), view.mapToGlobal(QPointF(200, 150)), QPoint(),
                    QPoint(0, 240), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(&view, &wheel);
  EXPECT_NEAR(distance(view.cameraPosition(), view.cameraFocalPoint()), d0 / 1.21, 1e-6 * d0);

  // Right drag: pan (focal point moves, distance kept).
  const auto focal1 = view.cameraFocalPoint();
  QTest::mousePress(&view, Qt::RightButton, {}, QPoint(200, 150));
  QTest::mouseMove(&view, QPoint(150, 120));
  QTest::mouseRelease(&view, Qt::RightButton, {}, QPoint(150, 120));
  EXPECT_GT(distance(view.cameraFocalPoint(), focal1), 0.01);

  // Double click: back to the default view.
  QTest::mouseDClick(&view, Qt::LeftButton, {}, QPoint(200, 150));
  EXPECT_LT(distance(view.cameraPosition(), eye0), 1e-6);
  EXPECT_LT(distance(view.cameraFocalPoint(), focal0), 1e-6);
  // The image after all that is a real frame again.
  renderNow(view);
  EXPECT_GT(view.framesRendered(), 1u);
}

TEST_F(CloudViewMosd, TouchOneFingerOrbitsTwoFingersPinchAndPan) {
  const MosdPreview& p = *preview_;
  CloudView view;
  view.setCloud(p.cloud);
  ASSERT_TRUE(showExposed(view, QSize(400, 300)));
  renderNow(view);
  QPointingDevice* screen = QTest::createTouchDevice(QInputDevice::DeviceType::TouchScreen);
  const auto eye0 = view.cameraPosition();
  const auto focal0 = view.cameraFocalPoint();
  const double d0 = distance(eye0, focal0);

  QTest::touchEvent(&view, screen).press(0, QPoint(200, 150));
  QTest::touchEvent(&view, screen).move(0, QPoint(250, 150));
  QTest::touchEvent(&view, screen).move(0, QPoint(300, 160));
  QTest::touchEvent(&view, screen).release(0, QPoint(300, 160));
  EXPECT_GT(distance(view.cameraPosition(), eye0), 0.1 * d0) << "one finger orbits";
  EXPECT_LT(distance(view.cameraFocalPoint(), focal0), 1e-9);

  // Two fingers spreading from 100 to 200 px apart: twice as close.
  QTest::touchEvent(&view, screen).press(0, QPoint(150, 150)).press(1, QPoint(250, 150));
  QTest::touchEvent(&view, screen).move(0, QPoint(125, 150)).move(1, QPoint(275, 150));
  QTest::touchEvent(&view, screen).move(0, QPoint(100, 150)).move(1, QPoint(300, 150));
  EXPECT_NEAR(distance(view.cameraPosition(), view.cameraFocalPoint()), d0 / 2, 1e-3 * d0);
  // Both fingers moving up together: pan, distance kept.
  const auto focal1 = view.cameraFocalPoint();
  QTest::touchEvent(&view, screen).move(0, QPoint(100, 100)).move(1, QPoint(300, 100));
  QTest::touchEvent(&view, screen).release(0, QPoint(100, 100)).release(1, QPoint(300, 100));
  EXPECT_GT(distance(view.cameraFocalPoint(), focal1), 0.005);
  EXPECT_NEAR(distance(view.cameraPosition(), view.cameraFocalPoint()), d0 / 2, 1e-3 * d0);
}

// The setters only post to the render thread: the GUI thread has the new frame only after it
// returns to its event loop; a view destroyed with renders queued and in flight goes cleanly.
TEST_F(CloudViewMosd, RendersOffTheGuiThreadAndDiesCleanly) {
  const MosdPreview& p = *preview_;
  CloudView view;
  view.setCloud(p.cloud);
  ASSERT_TRUE(showExposed(view, QSize(300, 250)));
  renderNow(view);
  ASSERT_TRUE(view.frameCurrent());
  const auto frames = view.framesRendered();
  view.orbit(20, 0);
  EXPECT_FALSE(view.frameCurrent()) << "a setter must not wait for the render";
  EXPECT_EQ(view.framesRendered(), frames);
  renderNow(view);
  EXPECT_GT(view.framesRendered(), frames);
  for (int i = 0; i < 3; ++i) {
    auto other = std::make_unique<CloudView>();
    other->setCloud(p.cloud);
    other->setHighlight(p.scene.objectMask(kObject));
    ASSERT_TRUE(showExposed(*other, QSize(200, 150)));
    other->orbit(10, 5);
    other.reset();  // frames queued or being rendered
  }
  // The shared render thread still serves the first view.
  view.zoom(1.2);
  renderNow(view);
}

/// Nice value of every thread of ours whose name starts with `prefix`.
std::vector<int> threadNices(const std::string& prefix) {
  std::vector<int> out;
  for (const common::ThreadInfo& t : common::processThreads()) {
    if (t.name.rfind(prefix, 0) == 0) out.push_back(t.nice);
  }
  return out;
}

// The render thread runs at a lower CPU priority than the GUI thread (on a shared machine the
// GUI must get a core first), and so do llvmpipe's rasteriser threads started from it.
TEST_F(CloudViewMosd, RenderThreadIsNicerThanTheGuiThread) {
  CloudView view;
  view.setCloud(preview_->cloud);
  ASSERT_TRUE(showExposed(view, QSize(300, 250)));
  renderNow(view);
  const int gui = common::currentThreadNice();
  // comm keeps 15 characters; threads started from the render thread inherit its name (and its
  // nice value) unless they rename themselves.
  const auto render = threadNices("pats-cloud-rend");
  ASSERT_GE(render.size(), 1u);
  for (const int n : render) EXPECT_EQ(n, std::min(gui + CloudView::kRenderThreadNice, 19));
  std::printf("%zu threads named like the render thread\n", render.size());
  for (const int n : threadNices("llvmpipe")) {
    std::printf("llvmpipe thread nice %d (GUI %d)\n", n, gui);
    EXPECT_EQ(n, std::min(gui + CloudView::kRenderThreadNice, 19));  // (19 is the lowest priority)
  }
}

/// A 4×3 cloud on a line, one point without depth; an 8×6 mask (twice the size).
std::shared_ptr<session::PreviewCloud> smallCloud() {
  auto cloud = std::make_shared<session::PreviewCloud>();
  cloud->frameId = "base";
  cloud->width = 4;
  cloud->height = 3;
  for (int i = 0; i < 12; ++i) {
    cloud->xyz.insert(cloud->xyz.end(), {0.4f + 0.01f * static_cast<float>(i % 4),
                                         0.01f * static_cast<float>(i / 4), 0.0f});
  }
  cloud->xyz[3 * 5] = std::numeric_limits<float>::quiet_NaN();  // point (1, 1)
  return cloud;
}

TEST(CloudView, HighlightFollowsThePreviewPixelMapping) {
  CloudView view;
  view.setCloud(smallCloud());
  EXPECT_EQ(view.visiblePoints(), 11u);
  cv::Mat1b mask(6, 8, std::uint8_t{0});
  // Point (row r, col c) looks at mask pixel (x = 2c, y = 2r). Pixel (2, 2) is point (1, 1),
  // the NaN one; pixel (6, 4) is point (2, 3); pixel (3, 0) is no point's (odd column).
  mask(2, 2) = 255;
  mask(4, 6) = 255;
  mask(0, 3) = 255;
  view.setHighlight(mask);
  EXPECT_EQ(view.highlightedPoints(), 1u);
  mask(0, 2) = 255;  // point (0, 1)
  mask(0, 0) = 255;  // point (0, 0)
  view.setHighlight(mask);
  EXPECT_EQ(view.highlightedPoints(), 3u);
  // The mask is copied: changing it afterwards changes nothing.
  mask.setTo(255);
  EXPECT_EQ(view.highlightedPoints(), 3u);
  // A new cloud keeps the highlight mask.
  view.setCloud(smallCloud());
  EXPECT_EQ(view.highlightedPoints(), 3u);
  view.setHighlight(cv::Mat1b());
  EXPECT_EQ(view.highlightedPoints(), 0u);
}

// The selection is drawn with larger points than the cloud (a small object stays visible in
// the side panel): one highlighted point of the 4 × 3 cloud covers more pixels than an amber
// point of the cloud's size could.
TEST(CloudView, SelectedPointsAreDrawnLarger) {
  CloudView view;
  view.setCloud(smallCloud());
  ASSERT_TRUE(showExposed(view, QSize(320, 240)));
  cv::Mat1b mask(6, 8, std::uint8_t{0});
  mask(0, 0) = 255;  // point (0, 0)
  view.setHighlight(mask);
  ASSERT_EQ(view.highlightedPoints(), 1u);
  const QImage image = renderNow(view);
  int amber = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const QRgb c = image.pixel(x, y);
      if (qRed(c) > 150 && qGreen(c) > 90 && qBlue(c) < 60 && qRed(c) > qGreen(c) + 40) ++amber;
    }
  EXPECT_GT(amber, 4 * 4) << "larger than a cloud point (4 px)";
  EXPECT_LE(amber, 8 * 8);
}

// Zoomed in on the sparse preview the points grow so the surface stays solid: at the whole
// view they are 4 px; four times closer they are larger and hardly any background shows
// through between neighbouring points.
TEST_F(CloudViewMosd, PointsGrowWhenZoomedInSoSurfacesStaySolid) {
  const MosdPreview& p = *preview_;
  CloudView view;
  view.setViewpoint(p.cameraInBase());
  view.setCloud(p.cloud);
  ASSERT_TRUE(showExposed(view, QSize(300, 250)));
  renderNow(view);
  EXPECT_FLOAT_EQ(view.pointSize(), 4.0f);
  view.zoom(4);
  const QImage image = renderNow(view);
  EXPECT_GT(view.pointSize(), 4.0f);
  // Gaps between points: background-dark pixels with cloud 3 px to both sides (left and right,
  // or above and below); the shadows behind the objects (no depth there) are wider than that.
  const auto dark = [&image](int x, int y) {
    const QRgb c = image.pixel(x, y);
    return qRed(c) < 70 && qGreen(c) < 70 && qBlue(c) < 80;
  };
  int gaps = 0, cloud = 0;
  for (int y = 3; y < image.height() - 3; ++y)
    for (int x = 3; x < image.width() - 3; ++x) {
      if (!dark(x, y)) {
        ++cloud;
      } else if ((!dark(x - 3, y) && !dark(x + 3, y)) || (!dark(x, y - 3) && !dark(x, y + 3))) {
        ++gaps;
      }
    }
  EXPECT_GT(cloud, image.width() * image.height() / 3);
  // Measured: 2.8 % with the adapted size, 6.6 % with 4 px points (holes in the depth data,
  // e.g. the scan lines missing in the table's far part, count too).
  EXPECT_LT(gaps, cloud / 20) << gaps << " gap pixels, " << cloud << " cloud pixels";
}

// With auto-frame the view follows the selection; after the operator orbits, reset goes back to
// the framed view (not to the whole cloud).
TEST_F(CloudViewMosd, ResetViewReturnsToTheAutoFramedSelection) {
  const MosdPreview& p = *preview_;
  CloudView view;
  view.setAutoFrame(true);
  view.setCloud(p.cloud);
  view.setHighlight(p.scene.objectMask(kObject));
  ASSERT_TRUE(showExposed(view, QSize(300, 250)));
  const auto eye = view.cameraPosition();
  const auto focal = view.cameraFocalPoint();
  view.orbit(40, 10);
  view.zoom(0.5);
  ASSERT_GT(distance(view.cameraPosition(), eye), 0.05);
  view.resetView();
  EXPECT_LT(distance(view.cameraPosition(), eye), 1e-6);
  EXPECT_LT(distance(view.cameraFocalPoint(), focal), 1e-6);
}

TEST(CloudView, NullOrInconsistentCloudClearsTheView) {
  CloudView view;
  view.setCloud(smallCloud());
  ASSERT_TRUE(showExposed(view, QSize(320, 240)));
  EXPECT_EQ(view.visiblePoints(), 11u);
  auto bad = smallCloud();
  bad->rgb = {1, 2, 3};  // neither empty nor 3 per point
  view.setCloud(bad);
  EXPECT_EQ(view.visiblePoints(), 0u);
  renderNow(view);
  view.setCloud(smallCloud());
  EXPECT_EQ(view.visiblePoints(), 11u);
  view.setCloud(nullptr);
  EXPECT_EQ(view.visiblePoints(), 0u);
  const QImage empty = renderNow(view);
  // Only the background gradient (and the base axes) is left.
  EXPECT_LT(nonBackgroundFraction(empty, empty.pixel(2, empty.height() - 3), 40), 0.05);
  // Garbage proposals and targets are ignored, not drawn, no crash.
  session::Proposal nanPose;
  nanPose.feasible = true;
  nanPose.pose.position = {std::nan(""), 0, 0};
  view.showProposal(nanPose);
  session::Proposal zeroQuat;
  zeroQuat.feasible = true;
  zeroQuat.pose.orientation = {0, 0, 0, 0};
  view.showProposal(zeroQuat);
  view.setPlaceTarget(std::array<double, 3>{0, std::numeric_limits<double>::infinity(), 0});
  renderNow(view);
}

}  // namespace
}  // namespace pats::ui::test
