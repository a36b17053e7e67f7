#include <gtest/gtest.h>

#include <numeric>

#include <opencv2/imgproc.hpp>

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

/// CIE-Lab of an 8-bit sRGB colour in double precision, straight from the CIE definitions.
cv::Vec3d exactLab(cv::Vec3b bgr) {
  auto lin = [](double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); };
  auto f = [](double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116; };
  const double r = lin(bgr[2] / 255.0), g = lin(bgr[1] / 255.0), b = lin(bgr[0] / 255.0);
  const double x = (0.412453 * r + 0.357580 * g + 0.180423 * b) / 0.950456;
  const double y = 0.212671 * r + 0.715160 * g + 0.072169 * b;
  const double z = (0.019334 * r + 0.119193 * g + 0.950227 * b) / 1.088754;
  return {y > 0.008856 ? 116 * f(y) - 16 : 903.3 * y, 500 * (f(x) - f(y)), 200 * (f(y) - f(z))};
}

TEST(Lab, MatchesTheDefinitionAndOpenCv) {
  cv::Mat bgr(64, 64, CV_8UC3);
  cv::randu(bgr, cv::Scalar::all(0), cv::Scalar::all(256));
  for (int i = 0; i < 64; ++i) bgr.at<cv::Vec3b>(0, i) = cv::Vec3b(i, i, i);  // dark greys
  const cv::Mat3f lab = toLab(bgr);
  cv::Mat3f scaled, opencv;
  bgr.convertTo(scaled, CV_32F, 1.0 / 255);
  cv::cvtColor(scaled, opencv, cv::COLOR_BGR2Lab);
  double worst = 0, worstOpenCv = 0;
  for (int y = 0; y < bgr.rows; ++y) {
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3d e = exactLab(bgr.at<cv::Vec3b>(y, x));
      for (int k = 0; k < 3; ++k) {
        worst = std::max(worst, std::abs(lab(y, x)[k] - e[k]));
        worstOpenCv = std::max(worstOpenCv, std::abs(opencv(y, x)[k] - e[k]));
      }
    }
  }
  EXPECT_LT(worst, 0.01);
  // OpenCV's float path approximates more coarsely (≈0.34 here); we agree with it within that.
  EXPECT_LT(worstOpenCv, 0.5);
}

TEST(Lab, RejectsWrongInput) {
  EXPECT_THROW(toLab(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(toLab(cv::Mat1f(4, 4, 0.0f)), std::invalid_argument);
}

}  // namespace
}  // namespace pats::vision
