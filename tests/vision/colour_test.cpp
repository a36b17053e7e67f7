#include <gtest/gtest.h>

#include <numeric>

#include "pats/vision/colour.hpp"

namespace pats::vision {
namespace {

TEST(FaridKernels, PrefilterIsSymmetricAndSumsToOne) {
  const auto& p = FaridKernels::prefilter;
  EXPECT_FLOAT_EQ(p[0], p[4]);
  EXPECT_FLOAT_EQ(p[1], p[3]);
  EXPECT_NEAR(std::accumulate(p.begin(), p.end(), 0.0), 1.0, 1e-5);
  // Unimodal: a smoothing kernel peaks at its centre.
  EXPECT_GT(p[2], p[1]);
  EXPECT_GT(p[1], p[0]);
}

TEST(FaridKernels, DerivativeIsAntisymmetricWithZeroDc) {
  const auto& d = FaridKernels::derivative;
  EXPECT_FLOAT_EQ(d[0], -d[4]);
  EXPECT_FLOAT_EQ(d[1], -d[3]);
  EXPECT_FLOAT_EQ(d[2], 0.0f);
  EXPECT_NEAR(std::accumulate(d.begin(), d.end(), 0.0), 0.0, 1e-7);
}

/// Response of the derivative to a unit ramp (Σ k·d_k over taps −2…2, correlation).
double rampGain() {
  double g = 0;
  for (int k = 0; k < 5; ++k) g += (k - 2) * FaridKernels::derivative[k];
  return g;
}

TEST(Gradient, ConstantImageHasNoGradient) {
  cv::Mat3f lab(20, 30, cv::Vec3f(50, 10, -20));
  const cv::Mat1f g = gradientMagnitude(lab);
  double maxV = 0;
  cv::minMaxLoc(g, nullptr, &maxV);
  EXPECT_LT(maxV, 1e-4);
}

TEST(Gradient, LuminanceRampGivesItsSlopeTimesKernelGain) {
  constexpr float kSlope = 2.0f;
  cv::Mat3f lab(20, 30);
  for (int y = 0; y < lab.rows; ++y)
    for (int x = 0; x < lab.cols; ++x) lab(y, x) = cv::Vec3f(kSlope * x, 0, 0);
  const cv::Mat1f g = gradientMagnitude(lab);
  // Interior pixels (two taps from the border): |∇| = |Lx| = slope · gain.
  EXPECT_NEAR(g(10, 15), kSlope * std::abs(rampGain()), 1e-4);
  EXPECT_NEAR(g(3, 2), kSlope * std::abs(rampGain()), 1e-4);
}

TEST(Gradient, ChromaCountsSqrtTwoAndAxesAreSymmetric) {
  constexpr float kSlope = 1.5f;
  cv::Mat3f rampA(20, 20), rampBy(20, 20);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) {
      rampA(y, x) = cv::Vec3f(0, kSlope * x, 0);
      rampBy(y, x) = cv::Vec3f(0, 0, kSlope * y);
    }
  const float expected = std::sqrt(2.0f) * kSlope * static_cast<float>(std::abs(rampGain()));
  EXPECT_NEAR(gradientMagnitude(rampA)(10, 10), expected, 1e-4);
  EXPECT_NEAR(gradientMagnitude(rampBy)(10, 10), expected, 1e-4);
}

TEST(Gradient, QuantumFloorsValues) {
  cv::Mat3f lab(20, 30);
  for (int y = 0; y < lab.rows; ++y)
    for (int x = 0; x < lab.cols; ++x) lab(y, x) = cv::Vec3f(2.0f * x, 0, 0);
  const float exact = gradientMagnitude(lab)(10, 10);
  EXPECT_FLOAT_EQ(gradientMagnitude(lab, 0.5f)(10, 10), std::floor(exact / 0.5f));
  EXPECT_THROW(gradientMagnitude(lab, -1.0f), std::invalid_argument);
}

TEST(Lab, KnownColours) {
  cv::Mat bgr(1, 3, CV_8UC3);
  bgr.at<cv::Vec3b>(0, 0) = {255, 255, 255};
  bgr.at<cv::Vec3b>(0, 1) = {0, 0, 0};
  bgr.at<cv::Vec3b>(0, 2) = {0, 0, 255};  // sRGB red
  const cv::Mat3f lab = toLab(bgr);
  EXPECT_NEAR(lab(0, 0)[0], 100.0, 0.1);
  EXPECT_NEAR(lab(0, 0)[1], 0.0, 0.1);
  EXPECT_NEAR(lab(0, 0)[2], 0.0, 0.1);
  EXPECT_NEAR(lab(0, 1)[0], 0.0, 0.1);
  // CIE-Lab of sRGB red under D65: (53.24, 80.09, 67.20).
  EXPECT_NEAR(lab(0, 2)[0], 53.24, 0.5);
  EXPECT_NEAR(lab(0, 2)[1], 80.09, 0.5);
  EXPECT_NEAR(lab(0, 2)[2], 67.20, 0.5);
}

TEST(Lab, RejectsWrongInput) {
  EXPECT_THROW(toLab(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(toLab(cv::Mat1f(4, 4, 0.0f)), std::invalid_argument);
}

}  // namespace
}  // namespace pats::vision
