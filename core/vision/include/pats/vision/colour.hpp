#pragma once
/// \file
/// \brief Colour conversion and the gradient the watershed floods (ALGORITHMS.md §1.1–1.2).

#include <array>

#include <opencv2/core.hpp>

namespace pats::vision {

/// Converts an 8-bit BGR image (CV_8UC3, as cv::imread returns it) to CIE-Lab, CV_32FC3,
/// L in [0,100], a and b about [−127,127] (D65 white, sRGB primaries and gamma).
/// Throws std::invalid_argument for an empty or non-CV_8UC3 image.
cv::Mat3f toLab(const cv::Mat& bgr);

/// Farid–Simoncelli 5-tap kernels (H. Farid, E. P. Simoncelli, "Differentiation of discrete
/// multidimensional signals", IEEE TIP 2004): `derivative` along one axis, `prefilter` along the
/// other.
struct FaridKernels {
  static constexpr std::array<float, 5> derivative{-0.109604f, -0.276691f, 0.0f, 0.276691f,
                                                   0.109604f};
  static constexpr std::array<float, 5> prefilter{0.037659f, 0.249153f, 0.426375f, 0.249153f,
                                                  0.037659f};
};

/// Gradient magnitude with luminance and chroma as independent parts:
/// |∇| = sqrt(Lx² + Ly²) + sqrt(2·(ax² + ay² + bx² + by²)). Input CV_32FC3 Lab, output CV_32F of
/// the same size; image borders are mirrored (reflect-101). With `quantum` > 0 every value is
/// floored to a multiple of it (in units of quantum), so nearly flat areas become plateaus.
cv::Mat1f gradientMagnitude(const cv::Mat3f& lab, float quantum = 0.0f);

}  // namespace pats::vision
