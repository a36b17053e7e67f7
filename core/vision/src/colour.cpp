#include "pats/vision/colour.hpp"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace pats::vision {

cv::Mat3f toLab(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    throw std::invalid_argument("toLab: expected a non-empty 8-bit BGR image (CV_8UC3)");
  }
  // OpenCV's float path keeps the full precision of L, a, b (its 8-bit path quantises them).
  cv::Mat3f scaled;
  bgr.convertTo(scaled, CV_32F, 1.0 / 255.0);
  cv::Mat3f lab;
  cv::cvtColor(scaled, lab, cv::COLOR_BGR2Lab);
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
      o[i] = quantum > 0 ? std::floor(g * inverse) : g;
    }
  }
  return out;
}

}  // namespace pats::vision
