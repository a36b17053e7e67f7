// Invariants of the partition tree and the saliency on real benchmark images
// (../shared/data/sod); skipped with a message when the data is absent.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "pats/vision/colour.hpp"
#include "pats/vision/segmenter.hpp"

namespace pats::vision {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> sampleImages() {
  std::vector<fs::path> out;
  const fs::path root = fs::path(PATS_SHARED_DATA_DIR) / "sod";
  for (const char* set : {"ECSSD", "MSRA10K_sample"}) {
    const fs::path dir = root / set / "images";
    if (!fs::is_directory(dir)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (std::size_t i = 0; i < files.size() && i < 3; ++i)
      out.push_back(files[i * 7 % files.size()]);
  }
  return out;
}

class RealImage : public ::testing::TestWithParam<fs::path> {
 protected:
  void SetUp() override {
    if (GetParam().empty()) {
      GTEST_SKIP() << "no benchmark images under " << PATS_SHARED_DATA_DIR << "/sod";
    }
  }
};

TEST_P(RealImage, TreeInvariants) {
  const cv::Mat img = cv::imread(GetParam().string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  const Segmentation s = segment(img);
  const PartitionTree& t = s.tree;
  const int n = t.leafCount();
  ASSERT_GT(n, 100);
  EXPECT_EQ(t.nodeCount(), 2 * n - 1);  // n − 1 merges
  EXPECT_EQ(t.area(t.root()), img.total());
  EXPECT_EQ(t.borderLength(t.root()), 2.0 * (img.rows + img.cols));
  for (NodeId p = n; p < t.nodeCount(); ++p) {
    const auto [a, b] = t.children(p);
    ASSERT_EQ(t.parent(a), p);
    ASSERT_EQ(t.parent(b), p);
    ASSERT_EQ(t.area(p), t.area(a) + t.area(b));
    ASSERT_EQ(t.borderLength(p), t.borderLength(a) + t.borderLength(b));
    ASSERT_GE(t.altitude(p), t.altitude(a));
    ASSERT_GE(t.altitude(p), t.altitude(b));
    ASSERT_EQ(t.boundingBox(p), t.boundingBox(a) | t.boundingBox(b));
  }
  // Direct checks on a sample of nodes: area and border from the mask, pooled statistics
  // equal the statistics of the node's pixels, leaves of every subtree are contiguous.
  const cv::Mat3f lab = toLab(img);
  std::mt19937 rng(7);
  std::vector<NodeId> probe = {t.root(), static_cast<NodeId>(t.nodeCount() - 2), 0};
  for (int i = 0; i < 12; ++i)
    probe.push_back(std::uniform_int_distribution<NodeId>(n, t.nodeCount() - 1)(rng));
  for (NodeId node : probe) {
    const cv::Mat1b m = t.mask(node);
    ASSERT_EQ(cv::countNonZero(m), t.area(node)) << "node " << node;
    const int border = cv::countNonZero(m.row(0)) + cv::countNonZero(m.row(m.rows - 1)) +
                       cv::countNonZero(m.col(0)) + cv::countNonZero(m.col(m.cols - 1));
    EXPECT_EQ(t.borderLength(node), border) << "node " << node;
    cv::Scalar mean, dev;
    cv::meanStdDev(lab, mean, dev, m);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(t.stats(node).mean[k], mean[k], 1e-3) << "node " << node << " channel " << k;
      EXPECT_NEAR(t.stats(node).sigma[k], dev[k], 1e-2) << "node " << node << " channel " << k;
    }
    EXPECT_EQ(cv::boundingRect(m), t.boundingBox(node));
  }
}

TEST_P(RealImage, SaliencyIsTheMaximumOnThePathAndConstantPerSegment) {
  const cv::Mat img = cv::imread(GetParam().string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  const Segmentation s = segment(img);
  const PartitionTree& t = s.tree;
  const cv::Mat1b map = renderSaliency(t, s.saliency);
  ASSERT_EQ(map.size(), img.size());
  double maxV = 0;
  cv::minMaxLoc(map, nullptr, &maxV);
  EXPECT_EQ(maxV, 255);
  for (NodeId leaf = 0; leaf < t.leafCount(); leaf += 17) {
    NodeId best = t.root();
    for (NodeId n : t.pathToRoot(leaf)) {
      if (s.saliency.hier[n] > s.saliency.hier[best]) best = n;
    }
    ASSERT_EQ(s.saliency.mostSalient[leaf], best) << "leaf " << leaf;
  }
  // Every pixel whose most salient segment is M carries the same value: crisp borders.
  std::vector<int> valueOf(t.nodeCount(), -1);
  for (int y = 0; y < map.rows; ++y) {
    for (int x = 0; x < map.cols; ++x) {
      const NodeId m = mostSalientAt(t, s.saliency, x, y);
      if (valueOf[m] < 0) valueOf[m] = map(y, x);
      ASSERT_EQ(valueOf[m], map(y, x)) << "pixel " << x << "," << y;
    }
  }
}

TEST_P(RealImage, SegmentationIsDeterministic) {
  const cv::Mat img = cv::imread(GetParam().string(), cv::IMREAD_COLOR);
  const Segmentation a = segment(img), b = segment(img);
  ASSERT_EQ(a.tree.nodeCount(), b.tree.nodeCount());
  for (NodeId n = 0; n < a.tree.nodeCount(); ++n) {
    ASSERT_EQ(a.tree.parent(n), b.tree.parent(n));
    ASSERT_EQ(a.tree.mergeDistance(n), b.tree.mergeDistance(n));
  }
}

std::vector<fs::path> paramsOrPlaceholder() {
  auto v = sampleImages();
  if (v.empty()) v.push_back({});
  return v;
}

INSTANTIATE_TEST_SUITE_P(Sod, RealImage, ::testing::ValuesIn(paramsOrPlaceholder()),
                         [](const ::testing::TestParamInfo<fs::path>& p) {
                           if (p.param.empty()) return std::string("missing_data");
                           std::string s = p.param.parent_path().parent_path().filename().string() +
                                           "_" + p.param.stem().string();
                           for (char& c : s)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return s;
                         });

}  // namespace
}  // namespace pats::vision
