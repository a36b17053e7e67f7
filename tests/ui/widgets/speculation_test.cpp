/// \file
/// \brief OperatorController's speculative segmentation of live frames, on a real 640×480 scene:
/// a tap on a frame whose tree is ready selects at once without segmenting; a tap on a newer frame
/// never uses the older frame's tree (it waits for the job in flight, or segments the tapped
/// frame); nothing is segmented outside the states where a tap starts a selection.

#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QElapsedTimer>
#include <functional>

#include <opencv2/core.hpp>

#include "pats/session/testing/fake_robot_link.hpp"
#include "pats/ui/operator_controller.hpp"
#include "pats/vision/segmenter.hpp"
#include "scene_fixture.hpp"

namespace pats::ui::testing {
namespace {

using session::WorkflowState;
constexpr session::TimeNs kMs = 1'000'000;

/// Runs the event loop until `done` or 60 s; returns done().
bool waitFor(const std::function<bool()>& done) {
  QElapsedTimer timer;
  timer.start();
  while (!done() && timer.elapsed() < 60'000)
    QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
  return done();
}

bool samePixels(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  cv::Mat diff;
  cv::compare(a.reshape(1), b.reshape(1), diff, cv::CMP_NE);
  return cv::countNonZero(diff) == 0;
}

bool sameLeaves(const vision::PartitionTree& a, const vision::PartitionTree& b) {
  if (a.leafLabels().size() != b.leafLabels().size()) return false;
  cv::Mat diff;
  cv::compare(a.leafLabels(), b.leafLabels(), diff, cv::CMP_NE);
  return cv::countNonZero(diff) == 0;
}

class Speculation : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = realScene();
    if (scene_ == nullptr) GTEST_SKIP() << "shared data absent: " PATS_SHARED_DATA_DIR;
    ASSERT_FALSE(scene_->labelled.objects.empty());
    image_ = scene_->labelled.image;
    stamp_ = scene_->snapshot->stamp;
    clock_.set(stamp_ + 40 * kMs);
    controller_ = std::make_unique<OperatorController>(link_, clock_);
    tapPx_ = scene_->objectCentre(scene_->labelled.objects[0]);
  }
  /// Feeds frame A and waits until its speculative tree is ready.
  void feedAndSettle() {
    controller_->setLiveFrame({stamp_, "camera", image_});
    ASSERT_TRUE(controller_->speculating());
    ASSERT_TRUE(waitFor([&] { return controller_->liveFrameSegmented(); }));
    ASSERT_FALSE(controller_->speculating());
    ASSERT_EQ(controller_->segmentationsStarted(), 1u);
  }
  const session::Snapshot& frozen() const {
    return controller_->workflow().selection()->snapshot();
  }

  const RealScene* scene_ = nullptr;
  cv::Mat image_;
  session::TimeNs stamp_ = 0;
  session::testing::FakeRobotLink link_;
  session::testing::ManualClock clock_;
  std::unique_ptr<OperatorController> controller_;
  cv::Point tapPx_;
};

TEST_F(Speculation, TapOnASegmentedFrameSelectsAtOnceWithoutSegmenting) {
  feedAndSettle();
  // A newer frame with the same pixels (a still scene) is not segmented again...
  const cv::Mat copy = image_.clone();
  controller_->setLiveFrame({stamp_ + 100 * kMs, "camera", copy});
  EXPECT_FALSE(controller_->speculating());
  EXPECT_TRUE(controller_->liveFrameSegmented());
  // ...and a tap on it selects in the call itself, freezing that frame (its stamp and buffer).
  ASSERT_TRUE(controller_->tap(tapPx_));
  EXPECT_EQ(controller_->state(), WorkflowState::kSelecting);
  EXPECT_FALSE(controller_->segmenting());
  EXPECT_EQ(controller_->segmentationsStarted(), 1u);
  EXPECT_EQ(frozen().stamp, stamp_ + 100 * kMs);
  EXPECT_EQ(frozen().image.data, copy.data);
  EXPECT_TRUE(sameLeaves(frozen().tree, scene_->snapshot->tree));
}

TEST_F(Speculation, TapOnANewerFrameWaitsForItsOwnTree) {
  feedAndSettle();
  cv::Mat flipped;
  cv::flip(image_, flipped, 1);  // a different scene: A's tree is wrong for it
  controller_->setLiveFrame({stamp_ + 100 * kMs, "camera", flipped});
  ASSERT_TRUE(controller_->speculating());
  EXPECT_FALSE(controller_->liveFrameSegmented());
  ASSERT_TRUE(controller_->tap(tapPx_));
  EXPECT_EQ(controller_->state(), WorkflowState::kLive);  // not A's tree: waits
  EXPECT_TRUE(controller_->segmenting());
  ASSERT_TRUE(waitFor([&] { return controller_->state() == WorkflowState::kSelecting; }));
  EXPECT_EQ(controller_->segmentationsStarted(), 2u);  // the job in flight was used, no third
  EXPECT_EQ(frozen().stamp, stamp_ + 100 * kMs);
  EXPECT_TRUE(samePixels(frozen().image, flipped));
  EXPECT_TRUE(sameLeaves(frozen().tree, vision::segment(flipped, {}).tree));
  EXPECT_FALSE(sameLeaves(frozen().tree, scene_->snapshot->tree));
}

TEST_F(Speculation, TapOnAFrameNewerThanTheJobInFlightSegmentsThatFrame) {
  feedAndSettle();
  cv::Mat flipped, upsideDown;
  cv::flip(image_, flipped, 1);
  cv::flip(image_, upsideDown, 0);
  controller_->setLiveFrame({stamp_ + 100 * kMs, "camera", flipped});
  ASSERT_TRUE(controller_->speculating());
  controller_->setLiveFrame({stamp_ + 200 * kMs, "camera", upsideDown});  // coalesced: no job yet
  EXPECT_EQ(controller_->segmentationsStarted(), 2u);
  const cv::Point px(tapPx_.x, image_.rows - 1 - tapPx_.y);
  ASSERT_TRUE(controller_->tap(px));
  EXPECT_EQ(controller_->state(), WorkflowState::kLive);
  EXPECT_EQ(controller_->segmentationsStarted(), 3u);  // the tapped frame, on the tap's worker
  ASSERT_TRUE(waitFor([&] { return controller_->state() == WorkflowState::kSelecting; }));
  EXPECT_EQ(frozen().stamp, stamp_ + 200 * kMs);
  EXPECT_TRUE(samePixels(frozen().image, upsideDown));
  EXPECT_TRUE(sameLeaves(frozen().tree, vision::segment(upsideDown, {}).tree));
}

TEST_F(Speculation, NothingIsSegmentedOutsideTheSelectState) {
  feedAndSettle();
  ASSERT_TRUE(controller_->selectOn(scene_->snapshot, tapPx_));
  ASSERT_EQ(controller_->state(), WorkflowState::kSelecting);
  cv::Mat flipped;
  cv::flip(image_, flipped, 1);
  controller_->setLiveFrame({stamp_ + 100 * kMs, "camera", flipped});
  EXPECT_FALSE(controller_->speculating());
  EXPECT_EQ(controller_->segmentationsStarted(), 1u);
  // Back in live: the frame shown is segmented again.
  ASSERT_TRUE(controller_->back());
  ASSERT_EQ(controller_->state(), WorkflowState::kLive);
  EXPECT_TRUE(controller_->speculating());
  ASSERT_TRUE(waitFor([&] { return controller_->liveFrameSegmented(); }));
  EXPECT_EQ(controller_->segmentationsStarted(), 2u);
}

TEST_F(Speculation, OffSegmentsOnlyOnTap) {
  ControllerOptions options;
  options.speculate = false;
  controller_ = std::make_unique<OperatorController>(link_, clock_, options);
  controller_->setLiveFrame({stamp_, "camera", image_});
  EXPECT_FALSE(controller_->speculating());
  EXPECT_EQ(controller_->segmentationsStarted(), 0u);
  ASSERT_TRUE(controller_->tap(tapPx_));
  EXPECT_EQ(controller_->segmentationsStarted(), 1u);
  ASSERT_TRUE(waitFor([&] { return controller_->state() == WorkflowState::kSelecting; }));
  EXPECT_TRUE(sameLeaves(frozen().tree, scene_->snapshot->tree));
}

}  // namespace
}  // namespace pats::ui::testing
