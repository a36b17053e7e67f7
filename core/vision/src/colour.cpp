#include "pats/vision/colour.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace pats::vision {

namespace {

/// sRGB (D65) → CIE-Lab for 8-bit input, with the same constants as OpenCV's float path:
/// a 256-entry table linearises the gamma, and f(t) = t^(1/3) (linear below 0.008856) comes
/// from a fine table with linear interpolation (error < 1e-3 in L, a, b).
class LabTables {
 public:
  static constexpr int kCbrtSteps = 4096;     ///< table resolution over t in [0, kCbrtRange]
  static constexpr float kCbrtRange = 1.25f;  ///< X/Xn, Y/Yn, Z/Zn stay below 1.1 for sRGB

  LabTables() {
    for (int i = 0; i < 256; ++i) {
      const double c = i / 255.0;
      linear_[i] =
          static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
    }
    for (int i = 0; i <= kCbrtSteps + 1; ++i) {
      const double t = static_cast<double>(i) * kCbrtRange / kCbrtSteps;
      f_[i] = static_cast<float>(t > kEpsilon ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0);
    }
  }
  float linear(uchar c) const { return linear_[c]; }
  float f(float t) const {
    const float x = std::clamp(t, 0.0f, kCbrtRange) * (kCbrtSteps / kCbrtRange);
    const int i = static_cast<int>(x);
    const float frac = x - static_cast<float>(i);
    return f_[i] + frac * (f_[i + 1] - f_[i]);
  }

 private:
  static constexpr double kEpsilon = 0.008856;
  std::array<float, 256> linear_{};
  std::array<float, kCbrtSteps + 2> f_{};
};

const LabTables& labTables() {
  static const LabTables tables;
  return tables;
}

}  // namespace

cv::Mat3f toLab(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    throw std::invalid_argument("toLab: expected a non-empty 8-bit BGR image (CV_8UC3)");
  }
  const LabTables& t = labTables();
  // sRGB → XYZ (D65), rows pre-divided by the white point Xn = 0.950456, Zn = 1.088754.
  constexpr float kX[3] = {0.412453f / 0.950456f, 0.357580f / 0.950456f, 0.180423f / 0.950456f};
  constexpr float kY[3] = {0.212671f, 0.715160f, 0.072169f};
  constexpr float kZ[3] = {0.019334f / 1.088754f, 0.119193f / 1.088754f, 0.950227f / 1.088754f};
  constexpr float kYThreshold = 0.008856f;
  cv::Mat3f lab(bgr.size());
  for (int y = 0; y < bgr.rows; ++y) {
    const uchar* in = bgr.ptr<uchar>(y);
    float* out = lab.ptr<float>(y);
    for (int x = 0; x < bgr.cols; ++x, in += 3, out += 3) {
      const float b = t.linear(in[0]), g = t.linear(in[1]), r = t.linear(in[2]);
      const float X = kX[0] * r + kX[1] * g + kX[2] * b;
      const float Y = kY[0] * r + kY[1] * g + kY[2] * b;
      const float Z = kZ[0] * r + kZ[1] * g + kZ[2] * b;
      const float fx = t.f(X), fy = t.f(Y), fz = t.f(Z);
      out[0] = Y > kYThreshold ? 116.0f * fy - 16.0f : 903.3f * Y;
      out[1] = 500.0f * (fx - fy);
      out[2] = 200.0f * (fy - fz);
    }
  }
  return lab;
}

cv::Mat1f gradientMagnitude(const cv::Mat3f& lab, float quantum) {
  if (lab.empty()) throw std::invalid_argument("gradientMagnitude: empty image");
  const cv::Mat d(1, 5, CV_32F, const_cast<float*>(FaridKernels::derivative.data()));
  const cv::Mat p(1, 5, CV_32F, const_cast<float*>(FaridKernels::prefilter.data()));
  cv::Mat3f gx, gy;
  // sepFilter2D(src, dst, depth, kernelX, kernelY): derivative along x, prefilter along y, and
  // the transpose for y. Correlation flips the sign, which the squares remove.
  cv::sepFilter2D(lab, gx, CV_32F, d, p, cv::Point(-1, -1), 0, cv::BORDER_REFLECT_101);
  cv::sepFilter2D(lab, gy, CV_32F, p, d, cv::Point(-1, -1), 0, cv::BORDER_REFLECT_101);
  if (quantum < 0) throw std::invalid_argument("gradientMagnitude: negative quantum");
  const float inverse = quantum > 0 ? 1.0f / quantum : 0.0f;
  cv::Mat1f out(lab.size());
  for (int y = 0; y < lab.rows; ++y) {
    const float* x = gx.ptr<float>(y);
    const float* v = gy.ptr<float>(y);
    float* o = out.ptr<float>(y);
    for (int i = 0; i < lab.cols; ++i) {
      const float* ax = x + 3 * i;
      const float* ay = v + 3 * i;
      const float lum = ax[0] * ax[0] + ay[0] * ay[0];
      const float chroma = ax[1] * ax[1] + ay[1] * ay[1] + ax[2] * ax[2] + ay[2] * ay[2];
      const float g = std::sqrt(lum) + std::sqrt(2.0f * chroma);
      // Truncation is floor for g >= 0 and, unlike std::floor, vectorises without SSE4.1.
      o[i] = quantum > 0 ? static_cast<float>(static_cast<int>(g * inverse)) : g;
    }
  }
  return out;
}

}  // namespace pats::vision
