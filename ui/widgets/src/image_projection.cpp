#include "pats/ui/image_projection.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace pats::ui {

namespace {

constexpr int kMaxSamples = 2000;
constexpr int kMinSamples = 12;
/// Second-smallest singular value relative to the largest: below it the null space is not one
/// line (points on a plane or a line).
constexpr double kDegenerate = 1e-6;

struct Sample {
  cv::Vec3d x;
  cv::Vec2d px;
};

std::vector<Sample> samplesOf(const session::PreviewCloud& cloud, cv::Size image) {
  std::vector<Sample> out;
  const int total = cloud.width * cloud.height;
  const int step = std::max(1, total / kMaxSamples);
  for (int i = 0; i < total; i += step) {
    const float* p = &cloud.xyz[3 * static_cast<std::size_t>(i)];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
    const int row = i / cloud.width, col = i % cloud.width;
    // Point (row, col) was seen at pixel (col·W/w, row·H/h), whose centre is at +0.5.
    const double sx = static_cast<double>(image.width) / cloud.width;
    const double sy = static_cast<double>(image.height) / cloud.height;
    out.push_back({{p[0], p[1], p[2]}, {std::floor(col * sx) + 0.5, std::floor(row * sy) + 0.5}});
  }
  return out;
}

}  // namespace

std::optional<ImageProjection> ImageProjection::fit(const session::PreviewCloud& cloud,
                                                    cv::Size imageSize, double maxRmsPx) {
  if (!cloud.consistent() || cloud.width <= 0 || cloud.height <= 0 || imageSize.area() <= 0)
    return std::nullopt;
  const auto samples = samplesOf(cloud, imageSize);
  if (static_cast<int>(samples.size()) < kMinSamples) return std::nullopt;

  // Hartley normalisation: centroid at the origin, mean distance √3 (3D) and √2 (2D).
  cv::Vec3d c3(0, 0, 0);
  cv::Vec2d c2(0, 0);
  for (const auto& s : samples) {
    c3 += s.x;
    c2 += s.px;
  }
  c3 /= static_cast<double>(samples.size());
  c2 /= static_cast<double>(samples.size());
  double d3 = 0, d2 = 0;
  for (const auto& s : samples) {
    d3 += cv::norm(s.x - c3);
    d2 += cv::norm(s.px - c2);
  }
  d3 /= static_cast<double>(samples.size());
  d2 /= static_cast<double>(samples.size());
  if (d3 <= 0 || d2 <= 0) return std::nullopt;
  const double k3 = std::sqrt(3.0) / d3, k2 = std::sqrt(2.0) / d2;
  const cv::Matx44d t3(k3, 0, 0, -k3 * c3[0], 0, k3, 0, -k3 * c3[1], 0, 0, k3, -k3 * c3[2], 0, 0,
                       0, 1);
  const cv::Matx33d t2(k2, 0, -k2 * c2[0], 0, k2, -k2 * c2[1], 0, 0, 1);

  cv::Mat a(2 * static_cast<int>(samples.size()), 12, CV_64F, cv::Scalar(0));
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const cv::Vec3d x = (samples[i].x - c3) * k3;
    const cv::Vec2d u = (samples[i].px - c2) * k2;
    const double xh[4] = {x[0], x[1], x[2], 1.0};
    auto* r0 = a.ptr<double>(2 * static_cast<int>(i));
    auto* r1 = a.ptr<double>(2 * static_cast<int>(i) + 1);
    for (int j = 0; j < 4; ++j) {
      r0[j] = xh[j];
      r0[8 + j] = -u[0] * xh[j];
      r1[4 + j] = xh[j];
      r1[8 + j] = -u[1] * xh[j];
    }
  }
  cv::Mat w, u, vt;
  cv::SVD::compute(a, w, u, vt, cv::SVD::MODIFY_A);
  if (w.at<double>(10) < kDegenerate * w.at<double>(0)) return std::nullopt;
  cv::Matx34d pn;
  for (int j = 0; j < 12; ++j) pn(j / 4, j % 4) = vt.at<double>(11, j);
  const cv::Matx34d p = t2.inv() * pn * t3;

  ImageProjection projection(p);
  // The null vector's sign is arbitrary: points in front of the camera get w > 0.
  int inFront = 0;
  for (const auto& s : samples) {
    const cv::Vec3d h = p * cv::Vec4d(s.x[0], s.x[1], s.x[2], 1.0);
    inFront += h[2] > 0 ? 1 : -1;
  }
  if (inFront < 0) projection.matrix_ = p * -1.0;

  double sum = 0;
  for (const auto& s : samples) {
    const auto q = projection.project({s.x[0], s.x[1], s.x[2]});
    if (!q) return std::nullopt;
    const double du = q->x - s.px[0], dv = q->y - s.px[1];
    sum += du * du + dv * dv;
  }
  projection.rms_ = std::sqrt(sum / static_cast<double>(samples.size()));
  if (projection.rms_ > maxRmsPx) return std::nullopt;
  return projection;
}

std::optional<cv::Point2d> ImageProjection::project(const std::array<double, 3>& point) const {
  const cv::Vec3d h = matrix_ * cv::Vec4d(point[0], point[1], point[2], 1.0);
  if (!(h[2] > 0)) return std::nullopt;
  return cv::Point2d(h[0] / h[2], h[1] / h[2]);
}

}  // namespace pats::ui
