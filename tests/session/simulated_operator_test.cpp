#include "pats/session/simulated_operator.hpp"

#include <gtest/gtest.h>

#include <random>

#include <opencv2/imgproc.hpp>

#include "hand_built_tree.hpp"

namespace pats::session {
namespace {

using testing::rectMask;

TEST(FarthestInteriorPoint, CentreOfARectangle) {
  const cv::Mat1b r = rectMask({10, 8}, {cv::Rect(2, 1, 5, 5)});  // columns 2–6, rows 1–5
  EXPECT_EQ(farthestInteriorPoint(r), cv::Point(4, 3));
  // A 5×3 bar: the middle row ties at distance 2 over three pixels; the first one wins.
  EXPECT_EQ(farthestInteriorPoint(rectMask({10, 6}, {cv::Rect(2, 1, 5, 3)})), cv::Point(3, 2));
}

TEST(FarthestInteriorPoint, ImageBorderCountsAsBorder) {
  // A 5×5 square in the top-left corner: without the image border the corner pixel would win.
  const cv::Mat1b r = rectMask({10, 10}, {cv::Rect(0, 0, 5, 5)});
  EXPECT_EQ(farthestInteriorPoint(r), cv::Point(2, 2));
}

TEST(FarthestInteriorPoint, TiesGoToTheFirstInRasterOrder) {
  const cv::Mat1b r = rectMask({8, 4}, {cv::Rect(0, 0, 4, 4)});
  EXPECT_EQ(farthestInteriorPoint(r), cv::Point(1, 1));
}

TEST(FarthestInteriorPoint, EmptyRegionThrows) {
  EXPECT_THROW(farthestInteriorPoint(cv::Mat1b::zeros(4, 4)), std::invalid_argument);
  EXPECT_THROW(farthestInteriorPoint(cv::Mat1b()), std::invalid_argument);
}

TEST(CorrectiveTap, PicksTheLargestErrorRegion) {
  const cv::Size size(20, 10);
  const cv::Mat1b truth = rectMask(size, {cv::Rect(0, 0, 10, 10)});
  // Missed: columns 0–2 (30 px); wrongly selected: columns 12–19 (80 px).
  const cv::Mat1b predicted = rectMask(size, {cv::Rect(3, 0, 7, 10), cv::Rect(12, 0, 8, 10)});
  CorrectiveTap tap = nextCorrectiveTap(truth, predicted);
  ASSERT_TRUE(tap.found);
  EXPECT_FALSE(tap.foreground);
  EXPECT_EQ(tap.regionArea, 80);
  EXPECT_EQ(tap.pixel, farthestInteriorPoint(rectMask(size, {cv::Rect(12, 0, 8, 10)})));
  tap = nextCorrectiveTap(truth, rectMask(size, {cv::Rect(3, 0, 7, 10)}));
  ASSERT_TRUE(tap.found);
  EXPECT_TRUE(tap.foreground);
  EXPECT_EQ(tap.pixel, cv::Point(1, 1));  // column 1 is 2 px from every border; first row wins
  EXPECT_FALSE(nextCorrectiveTap(truth, truth).found);
}

TEST(Iou, CountsPixels) {
  const cv::Size size(10, 10);
  EXPECT_DOUBLE_EQ(iou(rectMask(size, {cv::Rect(0, 0, 4, 5)}), rectMask(size, {cv::Rect(2, 0, 4, 5)})),
                   10.0 / 30.0);
  EXPECT_DOUBLE_EQ(iou(cv::Mat1b::zeros(size), cv::Mat1b::zeros(size)), 1.0);
  EXPECT_THROW(iou(cv::Mat1b::zeros(size), cv::Mat1b::zeros(5, 5)), std::invalid_argument);
}

TEST(ClickTrace, ClicksToReachAndSummary) {
  ClickTrace a;
  a.iou = {0.5, 0.86, 0.95};
  ClickTrace b;
  b.iou = {0.9};
  ClickTrace c;
  c.iou = {0.1, 0.2};
  EXPECT_EQ(a.clicksToReach(kIou85, 20), 2);
  EXPECT_EQ(a.clicksToReach(kIou90, 20), 3);
  EXPECT_EQ(c.clicksToReach(kIou85, 20), 20);
  EXPECT_EQ(a.clicksToReach(kIou90, 2), 2);  // cap applies
  const ClickSummary s = summarize({a, b, c});
  EXPECT_EQ(s.n, 3);
  EXPECT_DOUBLE_EQ(s.iou1, (0.5 + 0.9 + 0.1) / 3);
  EXPECT_DOUBLE_EQ(s.share1_85, 1.0 / 3);
  EXPECT_DOUBLE_EQ(s.noc85, (2 + 1 + 20) / 3.0);
  EXPECT_DOUBLE_EQ(s.noc90, (3 + 1 + 20) / 3.0);
  EXPECT_EQ(summarize({}).n, 0);
}

// On the hand-built tree (see hand_built_tree.hpp) the answers are known exactly.
TEST(SimulatedOperatorOnPats, OneTapWhenTheObjectIsTheSalientSegment) {
  const ClickTrace t =
      SimulatedOperator().onPats(testing::smallSnapshot(), rectMask({8, 4}, {cv::Rect(4, 0, 4, 4)}));
  ASSERT_EQ(t.iou.size(), 1u);
  EXPECT_DOUBLE_EQ(t.iou[0], 1.0);
  EXPECT_EQ(t.taps[0], cv::Point(5, 1));
  EXPECT_EQ(t.clicksToReach(kIou90, kDefaultMaxClicks), 1);
}

TEST(SimulatedOperatorOnPats, SecondTapAddsTheMissedPart) {
  // Object = node 8 (columns 0–3). First tap at (1, 1) selects node 6 (half of it).
  const ClickTrace t =
      SimulatedOperator().onPats(testing::smallSnapshot(), rectMask({8, 4}, {cv::Rect(0, 0, 4, 4)}));
  ASSERT_EQ(t.iou.size(), 2u);
  EXPECT_EQ(t.taps[0], cv::Point(1, 1));
  EXPECT_DOUBLE_EQ(t.iou[0], 0.5);
  EXPECT_EQ(t.actions[1], "add");
  EXPECT_EQ(t.taps[1], cv::Point(0, 2));
  EXPECT_DOUBLE_EQ(t.iou[1], 1.0);
  EXPECT_EQ(t.clicksToReach(kIou85, kDefaultMaxClicks), 2);
}

TEST(SimulatedOperatorOnPats, SecondTapSubtractsTheExtraPart) {
  // Object = leaves 0, 3, 4. The first tap at (1, 2) selects node 8, which also holds leaf 1.
  const ClickTrace t = SimulatedOperator().onPats(
      testing::smallSnapshot(), rectMask({8, 4}, {cv::Rect(0, 0, 2, 2), cv::Rect(0, 2, 4, 2)}));
  ASSERT_EQ(t.iou.size(), 2u);
  EXPECT_EQ(t.taps[0], cv::Point(1, 2));
  EXPECT_DOUBLE_EQ(t.iou[0], 0.75);
  EXPECT_EQ(t.actions[1], "subtract");
  EXPECT_EQ(t.taps[1], cv::Point(2, 0));
  EXPECT_DOUBLE_EQ(t.iou[1], 1.0);
}

TEST(SimulatedOperatorOnPats, NarrowsATooCoarseSegmentWithDown) {
  // leaf 0: columns 0–3; leaf 1: columns 4–5 of rows 0–1; leaf 2: the rest. Node 3 = 1 + 2 is
  // the most salient segment over leaves 1 and 2. Object = leaves 0 and 1.
  cv::Mat1i labels(4, 8, 2);
  labels(cv::Rect(0, 0, 4, 4)).setTo(0);
  labels(cv::Rect(4, 0, 2, 2)).setTo(1);
  const std::vector<vision::Merge> merges = {{1, 2, 1.0}, {0, 3, 2.0}};
  vision::PartitionTree tree(labels, vision::PartitionTree::leafInfoFromLabels(labels, 3), merges);
  vision::Saliency saliency = testing::saliencyFromValues(tree, {5, 0.1, 0.1, 2, 0});
  auto snap = makeSnapshot(1, cv::Mat(), std::move(tree), std::move(saliency));
  const ClickTrace t = SimulatedOperator().onPats(
      snap, rectMask({8, 4}, {cv::Rect(0, 0, 4, 4), cv::Rect(4, 0, 2, 2)}));
  // Tap 1 gets leaf 0 (0.8). Tapping leaf 1 in add mode picks node 3 (IoU drops to 20/32), and
  // down narrows it to leaf 1: no single click improves, the two-click plan reaches 1.0.
  ASSERT_EQ(t.iou.size(), 3u);
  EXPECT_DOUBLE_EQ(t.iou[0], 0.8);
  EXPECT_EQ(t.actions, (std::vector<std::string>{"select", "add", "down"}));
  EXPECT_EQ(t.taps[1], cv::Point(4, 0));
  EXPECT_DOUBLE_EQ(t.iou[1], 20.0 / 32.0);
  EXPECT_DOUBLE_EQ(t.iou[2], 1.0);
  EXPECT_EQ(t.clicksToReach(kIou85, kDefaultMaxClicks), 3);
  // Without plans the operator is stuck after the first tap.
  ClickOptions single;
  single.maxPlanClicks = 1;
  const ClickTrace stuck = SimulatedOperator(single).onPats(
      snap, rectMask({8, 4}, {cv::Rect(0, 0, 4, 4), cv::Rect(4, 0, 2, 2)}));
  EXPECT_EQ(stuck.iou.size(), 1u);
}

TEST(SimulatedOperatorOnPats, TreeBrowserJumpsWhenAllowed) {
  // 8×1 chain: 8 = 0+1, 9 = 8+2, …, 14 = 13+7 (root); node 13 (pixels 0–6) is the most salient.
  cv::Mat1i labels(1, 8);
  for (int x = 0; x < 8; ++x) labels(0, x) = x;
  std::vector<vision::Merge> merges = {{0, 1, 1.0}};
  for (vision::NodeId n = 8, leaf = 2; leaf < 8; ++n, ++leaf) merges.push_back({n, leaf, 1.0});
  vision::PartitionTree tree(labels, vision::PartitionTree::leafInfoFromLabels(labels, 8), merges);
  std::vector<double> hier(15, 0.1);
  hier[13] = 10;
  hier[14] = 0;
  vision::Saliency saliency = testing::saliencyFromValues(tree, std::move(hier));
  auto snap = makeSnapshot(1, cv::Mat(), std::move(tree), std::move(saliency));
  const cv::Mat1b truth = rectMask({8, 1}, {cv::Rect(0, 0, 2, 1)});
  // add / subtract / up / down: five downs from node 13 to node 8.
  const ClickTrace plain = SimulatedOperator().onPats(snap, truth);
  EXPECT_EQ(plain.actions,
            (std::vector<std::string>{"select", "down", "down", "down", "down", "down"}));
  EXPECT_DOUBLE_EQ(plain.iou[0], 2.0 / 7.0);
  EXPECT_DOUBLE_EQ(plain.iou[1], 2.0 / 6.0);
  EXPECT_DOUBLE_EQ(plain.iou.back(), 1.0);
  // With the tree browser one tap on the ladder gets there.
  ClickOptions ladder;
  ladder.useScaleLadder = true;
  const ClickTrace jump = SimulatedOperator(ladder).onPats(snap, truth);
  EXPECT_EQ(jump.actions, (std::vector<std::string>{"select", "scale"}));
  EXPECT_DOUBLE_EQ(jump.iou.back(), 1.0);
}

TEST(SimulatedOperatorOnPats, StopsWhenNoRefinementHelps) {
  // Object = the right half of leaf 2 only: no node fits, and after the first tap nothing helps.
  const ClickTrace t = SimulatedOperator().onPats(testing::smallSnapshot(),
                                                  rectMask({8, 4}, {cv::Rect(6, 0, 2, 2)}));
  EXPECT_LT(t.iou.back(), kIou85);
  EXPECT_LE(t.iou.size(), 2u);
  EXPECT_EQ(t.clicksToReach(kIou85, kDefaultMaxClicks), kDefaultMaxClicks);
}

TEST(SimulatedOperatorOnPats, RejectsBadTruth) {
  SimulatedOperator op;
  EXPECT_THROW(op.onPats(testing::smallSnapshot(), cv::Mat1b::zeros(4, 8)), std::invalid_argument);
  EXPECT_THROW(op.onPats(testing::smallSnapshot(), cv::Mat1b::ones(5, 8)), std::invalid_argument);
  EXPECT_THROW(op.onPats(nullptr, cv::Mat1b::ones(4, 8)), std::invalid_argument);
}

TEST(SimulatedOperatorOnGrabCut, SegmentsAPlainObjectInOneTap) {
  cv::Mat3b image(60, 80, cv::Vec3b(200, 60, 40));
  const cv::Rect object(25, 18, 30, 24);
  image(object).setTo(cv::Vec3b(30, 40, 210));
  cv::Mat noise(image.size(), CV_8UC3);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 12);
  image += noise;
  const cv::Mat1b truth = rectMask(image.size(), {object});
  const ClickTrace t = SimulatedOperator().onGrabCut(image, truth);
  ASSERT_FALSE(t.iou.empty());
  EXPECT_EQ(t.taps[0], farthestInteriorPoint(truth));
  EXPECT_GT(t.iou.back(), kIou90);
  EXPECT_THROW(SimulatedOperator().onGrabCut(cv::Mat1b::zeros(60, 80), truth),
               std::invalid_argument);
}

}  // namespace
}  // namespace pats::session
