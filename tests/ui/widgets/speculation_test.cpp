/// \file
/// \brief OperatorController's speculative segmentation of live frames, on a real 640×480 scene:
/// a tap on a frame whose tree is ready selects at once without segmenting; a tap on a newer frame
/// never uses the older frame's tree (it waits for the job in flight, or segments the tapped
/// frame); nothing is segmented outside the states where a tap starts a selection.

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "pats/common/thread_priority.hpp"
#include "pats/session/testing/fake_robot_link.hpp"
#include "pats/ui/operator_controller.hpp"
#include "pats/ui/test/widget_capture.hpp"
#include "pats/vision/segmenter.hpp"
#include "scene_fixture.hpp"

namespace pats::ui::testing {
namespace {

using session::WorkflowState;
constexpr session::TimeNs kMs = 1'000'000;

/// Runs the event loop until `done` or 60 s (a segmentation on a loaded machine); returns done().
bool waitFor(const std::function<bool()>& done) {
  constexpr int kSegmentationTimeoutMs = 60'000;
  return test::waitUntil(done, kSegmentationTimeoutMs);
}

/// Nice values of this process's Qt pool threads ("Thread (pooled)").
std::vector<int> pooledThreadNices() {
  std::vector<int> out;
  for (const common::ThreadInfo& t : common::processThreads()) {
    if (t.name == "Thread (pooled)") out.push_back(t.nice);
  }
  return out;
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

/// `image` plus Gaussian noise of `sigma` grey levels per channel (seeded: repeatable).
cv::Mat noisy(const cv::Mat& image, double sigma, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat noise(image.size(), CV_16SC3);
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(sigma));
  cv::Mat wide;
  image.convertTo(wide, CV_16SC3);
  cv::Mat out;
  cv::Mat(wide + noise).convertTo(out, CV_8UC3);  // saturating
  return out;
}

/// The smallest object of the scene with at least `minPixels` pixels.
int smallestObject(const RealScene& s, int minPixels) {
  int best = -1, bestArea = 0;
  for (int k : s.labelled.objects) {
    const int area = cv::countNonZero(s.labelled.objectMask(k));
    if (area >= minPixels && (best < 0 || area < bestArea)) {
      best = k;
      bestArea = area;
    }
  }
  return best;
}

/// `image` with the pixels under `mask` moved `dx` pixels to the right; where the object was,
/// the mean colour of a ring around it.
cv::Mat moveObject(const cv::Mat& image, const cv::Mat1b& mask, int dx) {
  cv::Mat1b grown, ring;
  cv::dilate(mask, grown, cv::Mat(), {-1, -1}, 4);
  cv::subtract(grown, mask, ring);
  cv::Mat out = image.clone();
  out.setTo(cv::mean(image, ring), mask);
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, 0);
  cv::Mat moved, movedMask;
  cv::warpAffine(image, moved, shift, image.size(), cv::INTER_NEAREST);
  cv::warpAffine(mask, movedMask, shift, image.size(), cv::INTER_NEAREST);
  moved.copyTo(out, movedMask);
  return out;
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
  // Both workers (speculative, on-tap) ran below the GUI thread's priority.
  const int want = std::min(common::currentThreadNice() + OperatorController::kWorkerThreadNice, common::kLowestNice);
  const auto nices = pooledThreadNices();
  EXPECT_GE(std::count(nices.begin(), nices.end(), want), 2) << "pool threads: " << nices.size();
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

// The comparison itself on the real scene: two frames with independent sensor noise (σ = 4 and
// 7 grey levels) are the same scene; the same noise plus an object moved 12 px, a 10 × 10 px
// patch moved 5 px, a brighter exposure or a flipped view are not.
TEST_F(Speculation, SameSceneToleratesNoiseNotAMovedObject) {
  const SceneTolerance tolerance;
  const cv::Mat a = noisy(image_, 4, 1), b = noisy(image_, 4, 2);
  const SceneDifference noise = compareScenes(a, b, tolerance.changeLevel);
  EXPECT_GT(noise.meanAbsDiff, 2.0) << "the noise is really there";
  EXPECT_TRUE(sameScene(a, b, tolerance)) << noise.meanAbsDiff << " " << noise.changedFraction;
  EXPECT_TRUE(sameScene(image_, a, tolerance));

  const int k = smallestObject(*scene_, 150);
  ASSERT_GE(k, 0);
  const cv::Mat1b mask = scene_->labelled.objectMask(k);
  const cv::Mat moved = noisy(moveObject(image_, mask, 12), 4, 3);
  const SceneDifference d = compareScenes(a, moved, tolerance.changeLevel);
  EXPECT_FALSE(sameScene(a, moved, tolerance))
      << "object " << k << " (" << cv::countNonZero(mask) << " px) moved: mean " << d.meanAbsDiff
      << ", changed " << d.changedFraction;

  // A small object: a 10 × 10 px patch (100 px, 0.03 % of the image) moved 5 px.
  cv::Mat withPatch = image_.clone(), patchMoved = image_.clone();
  const cv::Rect patch(300, 200, 10, 10);
  withPatch(patch).setTo(cv::Scalar(40, 200, 230));
  patchMoved(patch + cv::Point(5, 0)).setTo(cv::Scalar(40, 200, 230));
  EXPECT_TRUE(sameScene(noisy(withPatch, 4, 4), noisy(withPatch, 4, 5), tolerance));
  EXPECT_FALSE(sameScene(noisy(withPatch, 4, 4), noisy(patchMoved, 4, 5), tolerance));
  // Noise up to σ = 7 passes.
  EXPECT_TRUE(sameScene(noisy(image_, 7, 6), noisy(image_, 7, 7), tolerance));

  cv::Mat brighter;
  image_.convertTo(brighter, CV_8UC3, 1.0, 20);
  EXPECT_FALSE(sameScene(image_, brighter, tolerance));
  cv::Mat flipped;
  cv::flip(image_, flipped, 1);
  EXPECT_FALSE(sameScene(image_, flipped, tolerance));
  // Exact matching is the tolerance with no slack: noise is then another scene.
  const SceneTolerance exact{.maxMeanAbsDiff = 0, .changeLevel = 0, .maxChangedFraction = 0};
  EXPECT_FALSE(sameScene(a, b, exact));
  EXPECT_TRUE(sameScene(a, a.clone(), exact));
  // Other sizes or types: never the same; the comparison refuses them.
  EXPECT_FALSE(sameScene(image_, image_(cv::Rect(0, 0, 320, 240)).clone(), tolerance));
  EXPECT_THROW(compareScenes(image_, image_(cv::Rect(0, 0, 320, 240)).clone(), 48),
               std::invalid_argument);
  cv::Mat grey;
  cv::cvtColor(image_, grey, cv::COLOR_BGR2GRAY);
  EXPECT_THROW(compareScenes(grey, grey, 48), std::invalid_argument);
}

// A live camera is noisy: a tap on a frame that differs from the speculated one only by noise
// selects at once on the tapped frame's pixels, with the speculated tree.
TEST_F(Speculation, TapOnANoisyFrameOfTheSameSceneReusesTheTree) {
  const cv::Mat a = noisy(image_, 4, 1), b = noisy(image_, 4, 2);
  controller_->setLiveFrame({stamp_, "camera", a});
  ASSERT_TRUE(waitFor([&] { return controller_->liveFrameSegmented(); }));
  ASSERT_EQ(controller_->segmentationsStarted(), 1u);
  controller_->setLiveFrame({stamp_ + 100 * kMs, "camera", b});
  EXPECT_FALSE(controller_->speculating()) << "the same scene is not segmented again";
  EXPECT_TRUE(controller_->liveFrameSegmented());
  ASSERT_TRUE(controller_->tap(tapPx_));
  EXPECT_EQ(controller_->state(), WorkflowState::kSelecting);
  EXPECT_EQ(controller_->segmentationsStarted(), 1u);
  EXPECT_EQ(frozen().stamp, stamp_ + 100 * kMs);
  EXPECT_EQ(frozen().image.data, b.data);
  EXPECT_TRUE(sameLeaves(frozen().tree, vision::segment(a, {}).tree));
}

// An object that moved is another scene, even with the same noise level: the new frame is
// segmented and the tap uses its own tree.
TEST_F(Speculation, TapAfterAnObjectMovedUsesTheNewFramesTree) {
  const cv::Mat a = noisy(image_, 4, 1);
  controller_->setLiveFrame({stamp_, "camera", a});
  ASSERT_TRUE(waitFor([&] { return controller_->liveFrameSegmented(); }));
  const int k = smallestObject(*scene_, 150);
  ASSERT_GE(k, 0);
  const cv::Mat moved = noisy(moveObject(image_, scene_->labelled.objectMask(k), 12), 4, 2);
  controller_->setLiveFrame({stamp_ + 100 * kMs, "camera", moved});
  EXPECT_FALSE(controller_->liveFrameSegmented());
  EXPECT_TRUE(controller_->speculating());
  ASSERT_TRUE(controller_->tap(tapPx_));
  ASSERT_TRUE(waitFor([&] { return controller_->state() == WorkflowState::kSelecting; }));
  EXPECT_EQ(controller_->segmentationsStarted(), 2u);
  EXPECT_EQ(frozen().image.data, moved.data);
  EXPECT_TRUE(sameLeaves(frozen().tree, vision::segment(moved, {}).tree));
}

}  // namespace
}  // namespace pats::ui::testing
