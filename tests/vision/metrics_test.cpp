#include <gtest/gtest.h>

#include <cmath>

#include "pats/vision/metrics.hpp"

namespace pats::vision {
namespace {

TEST(Metrics, FBetaAndMccFromHandComputedConfusion) {
  const Confusion c{40, 10, 45, 5};
  // Fβ = 1.3·40 / (1.3·40 + 10 + 0.3·5) = 52 / 63.5
  EXPECT_NEAR(fBeta(c), 52.0 / 63.5, 1e-12);
  // MCC = (40·45 − 10·5) / √(50·45·55·50)
  EXPECT_NEAR(mcc(c), (1800.0 - 50.0) / std::sqrt(50.0 * 45 * 55 * 50), 1e-12);
  EXPECT_EQ(fBeta({0, 3, 4, 5}), 0.0);
  EXPECT_EQ(mcc({0, 0, 10, 0}), 0.0);
  EXPECT_NEAR(mcc({5, 0, 5, 0}), 1.0, 1e-12);
}

TEST(Metrics, EvaluateMapFindsTheBestThreshold) {
  // 10 pixels: gt foreground on the first four. The map ranks three of them highest, one
  // background pixel next, then the fourth foreground pixel.
  cv::Mat1b gt(1, 10, uchar(0)), map(1, 10, uchar(0));
  for (int i = 0; i < 4; ++i) gt(0, i) = 255;
  map(0, 0) = 250;
  map(0, 1) = 240;
  map(0, 2) = 230;
  map(0, 4) = 200;
  map(0, 3) = 100;
  const ImageScores s = evaluateMap(map, gt);
  // t in (200, 230]: tp 3, fp 0, fn 1, tn 6 → Fβ = 3.9 / 4.2 (best), MCC = 18 / √(3·4·6·7)
  // t in (100, 200]: tp 3, fp 1, fn 1, tn 5 → Fβ = 3.9 / 5.2, MCC = 14 / 24
  // t in (0, 100]:   tp 4, fp 1, fn 0, tn 5 → Fβ = 5.2 / 6.2, MCC = 20 / √(5·4·6·5) (best)
  EXPECT_NEAR(s.bestFBeta, 3.9 / 4.2, 1e-12);
  EXPECT_NEAR(s.bestMcc, 20.0 / std::sqrt(5.0 * 4 * 6 * 5), 1e-12);
  EXPECT_NEAR(s.precision[230], 1.0, 1e-12);
  EXPECT_NEAR(s.recall[230], 0.75, 1e-12);
  EXPECT_NEAR(s.recall[0], 1.0, 1e-12);
  EXPECT_NEAR(s.precision[255], 1.0, 1e-12);  // nothing predicted
  const double mae = ((255 - 250) + (255 - 240) + (255 - 230) + (255 - 100) + 200) / 255.0 / 10;
  EXPECT_NEAR(s.mae, mae, 1e-12);
}

TEST(Metrics, BenchmarkMaxFOnHandBuiltImages) {
  EXPECT_EQ(fBeta(0.0, 0.0), 0.0);
  EXPECT_NEAR(fBeta(0.5, 1.0), 1.3 * 0.5 / (0.3 * 0.5 + 1.0), 1e-12);
  BenchmarkScores none;
  EXPECT_EQ(none.maxFBeta(), 0.0);
  EXPECT_EQ(none.meanMae(), 0.0);

  // Image a: 1×4, foreground pixels 0 and 1, map 200, 100, 100, 0.
  // Image b: 1×4, foreground pixel 0, map 50, 0, 0, 0.
  cv::Mat1b ga(1, 4, uchar(0)), ma(1, 4, uchar(0)), gb(1, 4, uchar(0)), mb(1, 4, uchar(0));
  ga(0, 0) = ga(0, 1) = gb(0, 0) = 255;
  ma(0, 0) = 200;
  ma(0, 1) = ma(0, 2) = 100;
  mb(0, 0) = 50;
  BenchmarkScores b;
  b.add(evaluateMap(ma, ga));
  b.add(evaluateMap(mb, gb));
  EXPECT_EQ(b.count(), 2u);
  // Per threshold t (predicted = map >= t):
  //   t in (100, 200]: a P 1 R 1/2; b nothing predicted → P counts 0, R 0 → mean P 1/2, R 1/4
  //   t in (50, 100]:  a P 2/3 R 1; b P 0, R 0                        → mean P 1/3, R 1/2
  //   t in (0, 50]:    a P 2/3 R 1; b P 1 R 1                          → mean P 5/6, R 1
  //   t = 0:           a P 1/2 R 1; b P 1/4 R 1                        → mean P 3/8, R 1
  const auto p = b.meanPrecision(), r = b.meanRecall();
  EXPECT_NEAR(p[150], 0.5, 1e-12);
  EXPECT_NEAR(r[150], 0.25, 1e-12);
  EXPECT_NEAR(p[255], 0.0, 1e-12);
  EXPECT_NEAR(p[80], 1.0 / 3, 1e-12);
  EXPECT_NEAR(p[30], 5.0 / 6, 1e-12);
  EXPECT_NEAR(p[0], 3.0 / 8, 1e-12);
  const double best = 1.3 * (5.0 / 6) / (0.3 * 5.0 / 6 + 1);  // t in (0, 50]
  EXPECT_NEAR(b.maxFBeta(), best, 1e-12);
  EXPECT_LE(b.maxFBeta(), b.meanFBeta());  // one threshold cannot beat each image's best
  // Best per image: a at t in (100, 200] (1.3 / 1.6), b at t in (0, 50] (1).
  EXPECT_NEAR(b.meanFBeta(), (1.3 / 1.6 + 1.0) / 2, 1e-12);
  // MAE: a |200−255| + |100−255| + 100 over 4; b (255 − 50) over 4.
  EXPECT_NEAR(b.meanMae(), ((55.0 + 155 + 100) / 4 + 205.0 / 4) / 255 / 2, 1e-12);
}

TEST(Metrics, RejectsMismatchAndEmptyGroundTruth) {
  EXPECT_THROW(evaluateMap(cv::Mat1b(2, 2, uchar(0)), cv::Mat1b(3, 2, uchar(255))),
               std::invalid_argument);
  EXPECT_THROW(evaluateMap(cv::Mat1b(2, 2, uchar(0)), cv::Mat1b(2, 2, uchar(0))),
               std::invalid_argument);
  EXPECT_THROW(evaluateMap(cv::Mat1b(), cv::Mat1b()), std::invalid_argument);
}

}  // namespace
}  // namespace pats::vision
