#include "pats/session/selection.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "hand_built_tree.hpp"

namespace pats::session {
namespace {

using testing::rectMask;
using testing::sameMask;
using testing::smallSnapshot;

const cv::Size kSize(8, 4);
// Pixel regions of the small tree's nodes.
const cv::Rect kLeaf0(0, 0, 2, 2), kLeaf1(2, 0, 2, 2), kLeaf2(4, 0, 4, 2), kLeaf3(0, 2, 2, 2),
    kLeaf4(2, 2, 2, 2), kLeaf5(4, 2, 4, 2);
const cv::Rect kNode6(0, 0, 4, 2), kNode8(0, 0, 4, 4), kNode9(4, 0, 4, 4), kRoot(0, 0, 8, 4);

TEST(Selection, StartsEmpty) {
  Selection s(smallSnapshot());
  EXPECT_TRUE(s.empty());
  EXPECT_EQ(s.area(), 0);
  EXPECT_TRUE(s.boundingBox().empty());
  EXPECT_TRUE(s.nodes().empty());
  EXPECT_TRUE(s.outline().empty());
  EXPECT_EQ(s.activeNode(), vision::kNoNode);
  EXPECT_TRUE(sameMask(s.mask(), cv::Mat1b::zeros(kSize)));
  EXPECT_FALSE(s.canUndo());
  EXPECT_FALSE(s.canRedo());
}

TEST(Selection, RejectsNullOrMismatchedSnapshot) {
  EXPECT_THROW(Selection(nullptr), std::invalid_argument);
  auto bad = std::make_shared<Snapshot>(*smallSnapshot());
  bad->saliency.mostSalient.pop_back();
  EXPECT_THROW(Selection(std::shared_ptr<const Snapshot>(bad)), std::invalid_argument);
}

TEST(Selection, TapSelectsTheMostSalientSegment) {
  Selection s(smallSnapshot());
  const EditResult r = s.select(0, 0);
  ASSERT_TRUE(r) << r.message;
  EXPECT_EQ(r.message, "select segment at (0, 0)");
  EXPECT_EQ(s.activeNode(), 6);
  EXPECT_EQ(s.nodes(), std::vector<vision::NodeId>{6});
  EXPECT_EQ(s.area(), 8);
  EXPECT_EQ(s.boundingBox(), kNode6);
  EXPECT_TRUE(sameMask(s.mask(), rectMask(kSize, {kNode6})));
  EXPECT_TRUE(s.contains(3, 1));
  EXPECT_FALSE(s.contains(4, 1));
  EXPECT_FALSE(s.contains(-1, 0));
  // A new tap in select mode starts over.
  ASSERT_TRUE(s.tap(6, 3));
  EXPECT_EQ(s.nodes(), std::vector<vision::NodeId>{5});
  EXPECT_EQ(s.parts().size(), 1u);
}

TEST(Selection, EveryEditHasTheExactMaskAreaAndNodes) {
  Selection s(smallSnapshot());
  struct Step {
    std::function<EditResult()> edit;
    std::string description;
    cv::Mat1b mask;
    double area;
    std::vector<vision::NodeId> nodes;
    vision::NodeId active;
  };
  const std::vector<Step> steps = {
      {[&] { return s.select(1, 1); }, "select segment at (1, 1)", rectMask(kSize, {kNode6}), 8,
       {6}, 6},
      {[&] { return s.add(5, 3); }, "add part at (5, 3)", rectMask(kSize, {kNode6, kLeaf5}), 16,
       {6, 5}, 5},
      {[&] { return s.subtract(2, 0); }, "subtract part at (2, 0)",
       rectMask(kSize, {kLeaf0, kLeaf5}), 12, {0, 5}, 1},
      {[&] { return s.up(); }, "scale up", rectMask(kSize, {kLeaf5}), 8, {5}, 6},
      {[&] { return s.down(); }, "scale down", rectMask(kSize, {kLeaf0, kLeaf5}), 12, {0, 5}, 1},
      {[&] { return s.removeActive(); }, "delete subtracted part at (2, 0)",
       rectMask(kSize, {kNode6, kLeaf5}), 16, {6, 5}, 5},
      {[&] { return s.up(); }, "scale up", rectMask(kSize, {kNode6, kNode9}), 24, {6, 9}, 9},
      {[&] { return s.up(); }, "scale up", rectMask(kSize, {kRoot}), 32, {10}, 10},
      {[&] { return s.down(); }, "scale down", rectMask(kSize, {kNode6, kNode9}), 24, {6, 9}, 9},
      {[&] { return s.jumpToScale(10); }, "jump to segment of 32 px", rectMask(kSize, {kRoot}),
       32, {10}, 10},
      {[&] { return s.reset(); }, "reset selection", rectMask(kSize, {}), 0, {}, vision::kNoNode},
  };
  std::vector<cv::Mat1b> masks{s.mask()};
  for (std::size_t i = 0; i < steps.size(); ++i) {
    SCOPED_TRACE("step " + std::to_string(i) + ": " + steps[i].description);
    const EditResult r = steps[i].edit();
    ASSERT_TRUE(r) << r.message;
    EXPECT_EQ(r.message, steps[i].description);
    EXPECT_TRUE(sameMask(s.mask(), steps[i].mask));
    EXPECT_EQ(s.area(), steps[i].area);
    EXPECT_EQ(s.nodes(), steps[i].nodes);
    EXPECT_EQ(s.activeNode(), steps[i].active);
    EXPECT_EQ(s.boundingBox(), steps[i].area > 0 ? cv::boundingRect(steps[i].mask) : cv::Rect());
    masks.push_back(s.mask());
  }
  // Undo walks back through every mask with the edit's description, redo forward again.
  for (std::size_t i = steps.size(); i-- > 0;) {
    ASSERT_EQ(s.undoDescription(), steps[i].description);
    const EditResult r = s.undo();
    ASSERT_TRUE(r);
    EXPECT_EQ(r.message, steps[i].description);
    EXPECT_TRUE(sameMask(s.mask(), masks[i])) << "after undoing step " << i;
  }
  EXPECT_FALSE(s.canUndo());
  EXPECT_EQ(s.undo().error, EditError::kNothingToUndo);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    ASSERT_EQ(s.redoDescription(), steps[i].description);
    ASSERT_TRUE(s.redo());
    EXPECT_TRUE(sameMask(s.mask(), masks[i + 1])) << "after redoing step " << i;
    EXPECT_EQ(s.nodes(), steps[i].nodes);
  }
  EXPECT_EQ(s.redo().error, EditError::kNothingToRedo);
}

TEST(Selection, NewEditClearsRedo) {
  Selection s(smallSnapshot());
  ASSERT_TRUE(s.select(0, 0));
  ASSERT_TRUE(s.add(5, 3));
  ASSERT_TRUE(s.undo());
  ASSERT_TRUE(s.canRedo());
  ASSERT_TRUE(s.add(4, 0));
  EXPECT_FALSE(s.canRedo());
  EXPECT_EQ(s.history(),
            (std::vector<std::string>{"select segment at (0, 0)", "add part at (4, 0)"}));
  EXPECT_EQ(s.nodes(), (std::vector<vision::NodeId>{6, 9}));
}

TEST(Selection, RefusedEditsChangeNothing) {
  Selection s(smallSnapshot());
  EXPECT_EQ(s.subtract(0, 0).error, EditError::kNothingSelected);
  EXPECT_EQ(s.up().error, EditError::kNothingSelected);
  EXPECT_EQ(s.down().error, EditError::kNothingSelected);
  EXPECT_EQ(s.removeActive().error, EditError::kNothingSelected);
  EXPECT_EQ(s.reset().error, EditError::kNothingSelected);
  EXPECT_EQ(s.select(8, 0).error, EditError::kOutsideImage);
  EXPECT_EQ(s.add(0, -1).error, EditError::kOutsideImage);
  EXPECT_EQ(s.select(-5, 2).message, "tap at (-5, 2) is outside the 8x4 image");
  EXPECT_EQ(s.revision(), 0u);
  EXPECT_FALSE(s.canUndo());

  ASSERT_TRUE(s.select(2, 0));  // leaf 1 is its own most salient segment
  const std::uint64_t rev = s.revision();
  EXPECT_EQ(s.down().error, EditError::kAtLeaf);
  ASSERT_TRUE(s.jumpToScale(10));
  EXPECT_EQ(s.up().error, EditError::kAtRoot);
  EXPECT_EQ(s.jumpToScale(9).error, EditError::kNotOnLadder);  // does not hold (2, 0)
  EXPECT_EQ(s.jumpToScale(99).error, EditError::kNotOnLadder);
  EXPECT_EQ(s.jumpToScale(-1).error, EditError::kNotOnLadder);
  EXPECT_EQ(s.revision(), rev + 1);
  EXPECT_EQ(s.history().size(), 2u);
}

TEST(Selection, ScaleLadderRunsFromTheTapLeafToTheRoot) {
  Selection s(smallSnapshot());
  EXPECT_TRUE(s.scaleLadder().empty());
  ASSERT_TRUE(s.select(0, 3));
  EXPECT_EQ(s.activeNode(), 8);
  EXPECT_EQ(s.scaleLadder(), (std::vector<vision::NodeId>{3, 7, 8, 10}));
  ASSERT_TRUE(s.jumpToScale(3));
  EXPECT_TRUE(sameMask(s.mask(), rectMask(kSize, {kLeaf3})));
  ASSERT_TRUE(s.jumpToScale(7));
  EXPECT_TRUE(sameMask(s.mask(), rectMask(kSize, {kLeaf3, kLeaf4})));
}

TEST(Selection, ModeDecidesWhatATapDoes) {
  Selection s(smallSnapshot());
  s.setMode(SelectionMode::kSubtract);
  EXPECT_EQ(s.tap(0, 0).error, EditError::kNothingSelected);
  s.setMode(SelectionMode::kAdd);
  ASSERT_TRUE(s.tap(0, 0));  // add on empty = the segment itself
  EXPECT_EQ(s.nodes(), std::vector<vision::NodeId>{6});
  ASSERT_TRUE(s.tap(0, 3));
  EXPECT_EQ(s.nodes(), std::vector<vision::NodeId>{8});
  s.setMode(SelectionMode::kSubtract);
  const EditResult r = s.tap(3, 0);
  ASSERT_TRUE(r);
  EXPECT_EQ(r.message, "subtract part at (3, 0)");
  EXPECT_TRUE(sameMask(s.mask(), rectMask(kSize, {kLeaf0, kLeaf3, kLeaf4})));
  EXPECT_EQ(s.nodes(), (std::vector<vision::NodeId>{0, 7}));
  EXPECT_EQ(s.area(), 12);
}

TEST(Selection, PreviewNeverMutates) {
  Selection s(smallSnapshot());
  ASSERT_TRUE(s.select(0, 0));
  ASSERT_TRUE(s.add(5, 3));
  ASSERT_TRUE(s.undo());  // keep a redo entry around: preview must not drop it
  const cv::Mat1b before = s.mask();
  const std::uint64_t rev = s.revision();
  const auto parts = s.parts();

  s.setMode(SelectionMode::kAdd);
  const Preview add = s.preview(4, 3);
  ASSERT_TRUE(add.ok());
  EXPECT_EQ(add.node, 5);
  EXPECT_EQ(add.area, 16);
  EXPECT_EQ(add.boundingBox, cv::Rect(0, 0, 8, 4));
  EXPECT_EQ(add.description, "add part at (4, 3)");
  EXPECT_TRUE(sameMask(s.previewMask(4, 3), rectMask(kSize, {kNode6, kLeaf5})));

  const Preview sub = s.preview(SelectionMode::kSubtract, 2, 1);
  ASSERT_TRUE(sub.ok());
  EXPECT_EQ(sub.node, 1);
  EXPECT_EQ(sub.area, 4);
  const Preview sel = s.preview(SelectionMode::kSelect, 7, 0);
  EXPECT_EQ(sel.node, 9);
  EXPECT_EQ(sel.area, 16);
  EXPECT_EQ(s.preview(SelectionMode::kSelect, 9, 9).error, EditError::kOutsideImage);
  EXPECT_TRUE(s.previewMask(9, 9).empty());

  EXPECT_EQ(s.revision(), rev);
  EXPECT_EQ(s.parts(), parts);
  EXPECT_TRUE(sameMask(s.mask(), before));
  EXPECT_TRUE(s.canRedo());
  EXPECT_EQ(s.redoDescription(), "add part at (5, 3)");
  EXPECT_EQ(s.history().size(), 1u);
}

TEST(Selection, OutlineTracesTheSelection) {
  Selection s(smallSnapshot());
  ASSERT_TRUE(s.select(0, 0));
  std::vector<std::vector<cv::Point>> outline = s.outline();
  ASSERT_EQ(outline.size(), 1u);
  EXPECT_EQ(cv::boundingRect(outline[0]), kNode6);
  // Two separate regions (leaf 0 and leaf 5 do not touch, not even diagonally) give two.
  ASSERT_TRUE(s.subtract(2, 0));
  ASSERT_TRUE(s.add(7, 3));
  outline = s.outline();
  ASSERT_EQ(outline.size(), 2u);
  cv::Rect all = cv::boundingRect(outline[0]) | cv::boundingRect(outline[1]);
  EXPECT_EQ(all, kRoot);
}

TEST(Selection, OutlineIncludesHoles) {
  // 6×6: leaf 1 is the centre 2×2 block, leaf 0 the frame around it.
  cv::Mat1i labels(6, 6, 0);
  labels(cv::Rect(2, 2, 2, 2)).setTo(1);
  const std::vector<vision::Merge> merges = {{0, 1, 1.0}};
  vision::PartitionTree tree(labels, vision::PartitionTree::leafInfoFromLabels(labels, 2), merges);
  auto snap = makeSnapshot(1, cv::Mat(), std::move(tree), vision::Saliency{});
  auto withSaliency = std::make_shared<Snapshot>(*snap);
  withSaliency->saliency = testing::saliencyFromValues(withSaliency->tree, {2, 1, 0});
  Selection s(withSaliency);
  ASSERT_TRUE(s.select(0, 0));
  EXPECT_EQ(s.area(), 32);
  EXPECT_EQ(s.outline().size(), 2u);  // the outer border and the hole
}

/// Invariants on random trees: the mask equals the parts painted in order, the area counts its
/// pixels, the box bounds it, the nodes tile it and none of them can be merged with its sibling.
TEST(Selection, RandomEditsKeepTheInvariants) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    auto snap = testing::randomSnapshot(seed);
    const vision::PartitionTree& tree = snap->tree;
    Selection s(snap);
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> op(0, 6), u(0, tree.width() - 1), v(0, tree.height() - 1);
    for (int k = 0; k < 60; ++k) {
      switch (op(rng)) {
        case 0: s.select(u(rng), v(rng)); break;
        case 1: s.add(u(rng), v(rng)); break;
        case 2: s.subtract(u(rng), v(rng)); break;
        case 3: s.up(); break;
        case 4: s.down(); break;
        case 5: s.undo(); break;
        case 6: s.removeActive(); break;
      }
      cv::Mat1b expected(tree.height(), tree.width(), uchar{0});
      for (const Part& p : s.parts()) tree.paint(p.node, expected, p.subtract ? 0 : 255);
      const cv::Mat1b mask = s.mask();
      ASSERT_TRUE(sameMask(mask, expected)) << "after operation " << k;
      ASSERT_EQ(s.area(), cv::countNonZero(mask));
      ASSERT_EQ(s.boundingBox(), s.area() > 0 ? cv::boundingRect(mask) : cv::Rect());
      cv::Mat1b tiled(mask.size(), uchar{0});
      for (vision::NodeId n : s.nodes()) {
        cv::Mat1b m = tree.mask(n);
        ASSERT_EQ(cv::countNonZero(m & tiled), 0) << "nodes overlap";
        tiled |= m;
        const vision::NodeId parent = tree.parent(n);
        if (parent != vision::kNoNode) {
          ASSERT_LT(cv::countNonZero(tree.mask(parent) & mask), tree.area(parent))
              << "node " << n << " is not maximal";
        }
      }
      ASSERT_TRUE(sameMask(tiled, mask));
      for (int y = 0; y < tree.height(); y += 3)
        for (int x = 0; x < tree.width(); x += 3)
          ASSERT_EQ(s.contains(x, y), mask(y, x) != 0);
    }
  }
}

}  // namespace
}  // namespace pats::session
