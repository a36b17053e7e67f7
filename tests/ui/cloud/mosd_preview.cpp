#include "mosd_preview.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace pats::ui::test {
namespace {

constexpr double kBaseForward = 0.20;  // m, as pats grasp's offline placement
constexpr double kBaseLateral = 0.35;  // m

cv::Vec3d cameraPoint(const common::OrganizedCloud& pcd, std::size_t index) {
  const common::CloudPoint& p = pcd.points[index];
  return {p.x, p.y, p.z};
}

bool finite(const cv::Vec3d& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

}  // namespace

cv::Vec3d MosdPreview::pointInBase(int u, int v) const {
  const auto p = cameraPoint(pcd, static_cast<std::size_t>(v) * pcd.width + u);
  if (!finite(p)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan, nan};
  }
  return rotation * p + cameraOrigin;
}

MosdPreview loadMosdPreview(const std::string& file, int step) {
  if (step < 1) throw std::invalid_argument("loadMosdPreview: step must be >= 1");
  MosdPreview out;
  out.pcd = common::readPcd(std::string(PATS_SHARED_DATA_DIR) + "/rgbd/pcl_mosd/" + file);
  out.scene = session::labelledSceneFromCloud(out.pcd, file);
  const int width = out.pcd.width, height = out.pcd.height;

  // Table plane: centroid and smallest principal axis of the table-labelled points.
  std::vector<cv::Vec3d> table;
  for (int v = 0; v < height; v += 2)
    for (int u = 0; u < width; u += 2) {
      const int label = out.scene.labels(v, u);
      if (label < 1 || label >= session::kMosdFirstObject * session::kMosdLabelsPerObject) continue;
      const auto p = cameraPoint(out.pcd, static_cast<std::size_t>(v) * width + u);
      if (finite(p)) table.push_back(p);
    }
  if (table.size() < 100) throw std::runtime_error(file + ": fewer than 100 table points");
  cv::Vec3d centroid(0, 0, 0);
  for (const auto& p : table) centroid += p;
  centroid *= 1.0 / static_cast<double>(table.size());
  cv::Matx33d cov = cv::Matx33d::zeros();
  for (const auto& p : table) {
    const cv::Vec3d d = p - centroid;
    cov += d * d.t();
  }
  cv::Mat values, vectors;
  cv::eigen(cv::Mat(cov), values, vectors);  // descending eigenvalues
  cv::Vec3d up(vectors.at<double>(2, 0), vectors.at<double>(2, 1), vectors.at<double>(2, 2));
  if (up.dot(-centroid) < 0) up = -up;  // towards the camera (the frame's origin)
  up = cv::normalize(up);
  cv::Vec3d ahead = cv::Vec3d(0, 0, 1) - up[2] * up;
  ahead = cv::normalize(ahead);
  const cv::Vec3d left = up.cross(ahead);
  // Camera-frame point on the table below the camera, and the base origin from it.
  const cv::Vec3d foot = up * up.dot(centroid);
  const cv::Vec3d baseOrigin = foot + kBaseForward * ahead + kBaseLateral * left;
  for (int c = 0; c < 3; ++c) {
    out.rotation(0, c) = ahead[c];
    out.rotation(1, c) = left[c];
    out.rotation(2, c) = up[c];
  }
  out.cameraOrigin = -(out.rotation * baseOrigin);

  auto cloud = std::make_shared<session::PreviewCloud>();
  cloud->frameId = "base";
  cloud->width = (width + step - 1) / step;
  cloud->height = (height + step - 1) / step;
  cloud->xyz.reserve(3 * cloud->size());
  cloud->rgb.reserve(3 * cloud->size());
  for (int v = 0; v < height; v += step)
    for (int u = 0; u < width; u += step) {
      const cv::Vec3d p = out.pointInBase(u, v);
      for (int c = 0; c < 3; ++c) cloud->xyz.push_back(static_cast<float>(p[c]));
      const cv::Vec3b bgr = out.scene.image(v, u);
      cloud->rgb.insert(cloud->rgb.end(), {bgr[2], bgr[1], bgr[0]});
    }
  out.cloud = std::move(cloud);
  return out;
}

namespace {

std::vector<cv::Vec3d> objectPoints(const MosdPreview& preview, int k) {
  std::vector<cv::Vec3d> points;
  const auto& labels = preview.scene.labels;
  for (int v = 0; v < labels.rows; ++v)
    for (int u = 0; u < labels.cols; ++u) {
      if (labels(v, u) / session::kMosdLabelsPerObject != k) continue;
      const cv::Vec3d p = preview.pointInBase(u, v);
      if (finite(p)) points.push_back(p);
    }
  if (points.size() < 20) throw std::runtime_error("object " + std::to_string(k) + " has no points");
  return points;
}

cv::Vec3d centroidOf(const std::vector<cv::Vec3d>& points) {
  cv::Vec3d c(0, 0, 0);
  for (const auto& p : points) c += p;
  return c * (1.0 / static_cast<double>(points.size()));
}

}  // namespace

session::Proposal topGraspProposal(const MosdPreview& preview, int k) {
  const auto points = objectPoints(preview, k);
  const cv::Vec3d c = centroidOf(points);
  std::vector<double> zs;
  for (const auto& p : points) zs.push_back(p[2]);
  std::sort(zs.begin(), zs.end());
  const double top = zs[zs.size() * 95 / 100];
  const double bottom = zs[zs.size() * 5 / 100];
  // Opening along the major horizontal axis of the visible points: the camera sees the front
  // half of a round object, whose extent across the line of sight is its diameter.
  double sxx = 0, sxy = 0, syy = 0;
  for (const auto& p : points) {
    sxx += (p[0] - c[0]) * (p[0] - c[0]);
    sxy += (p[0] - c[0]) * (p[1] - c[1]);
    syy += (p[1] - c[1]) * (p[1] - c[1]);
  }
  const double major = 0.5 * std::atan2(2 * sxy, sxx - syy);
  const cv::Vec3d opening(std::cos(major), std::sin(major), 0);
  double lo = 1e9, hi = -1e9;
  for (const auto& p : points) {
    const double s = (p - c).dot(opening);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  session::Proposal proposal;
  proposal.requestId = 1;
  proposal.feasible = true;
  proposal.graspType = session::GraspType::kTop;
  proposal.gripperWidth = std::min(0.08, hi - lo + 0.02);
  const double depth = std::min(0.03, (top - bottom) / 2);
  proposal.pose.position = {c[0], c[1], top - depth};
  // Hand frame: z = approach (down), y = opening, x = y × z.
  const cv::Vec3d z(0, 0, -1);
  const cv::Vec3d y = opening;
  const cv::Vec3d x = y.cross(z);
  const cv::Matx33d r(x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]);
  const double trace = r(0, 0) + r(1, 1) + r(2, 2);
  double qw, qx, qy, qz;
  if (trace > 0) {
    const double s = 0.5 / std::sqrt(trace + 1.0);
    qw = 0.25 / s;
    qx = (r(2, 1) - r(1, 2)) * s;
    qy = (r(0, 2) - r(2, 0)) * s;
    qz = (r(1, 0) - r(0, 1)) * s;
  } else if (r(0, 0) > r(1, 1) && r(0, 0) > r(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + r(0, 0) - r(1, 1) - r(2, 2));
    qw = (r(2, 1) - r(1, 2)) / s;
    qx = 0.25 * s;
    qy = (r(0, 1) + r(1, 0)) / s;
    qz = (r(0, 2) + r(2, 0)) / s;
  } else if (r(1, 1) > r(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + r(1, 1) - r(0, 0) - r(2, 2));
    qw = (r(0, 2) - r(2, 0)) / s;
    qx = (r(0, 1) + r(1, 0)) / s;
    qy = 0.25 * s;
    qz = (r(1, 2) + r(2, 1)) / s;
  } else {
    const double s = 2.0 * std::sqrt(1.0 + r(2, 2) - r(0, 0) - r(1, 1));
    qw = (r(1, 0) - r(0, 1)) / s;
    qx = (r(0, 2) + r(2, 0)) / s;
    qy = (r(1, 2) + r(2, 1)) / s;
    qz = 0.25 * s;
  }
  proposal.pose.orientation = {qx, qy, qz, qw};
  proposal.approach = {0, 0, -1};
  proposal.approachLength = 0.10;
  return proposal;
}

std::array<double, 3> tablePointNear(const MosdPreview& preview, int k,
                                     std::array<double, 2> offset) {
  const cv::Vec3d c = centroidOf(objectPoints(preview, k));
  const double tx = c[0] + offset[0], ty = c[1] + offset[1];
  const auto& labels = preview.scene.labels;
  double best = std::numeric_limits<double>::max();
  cv::Vec3d found(0, 0, 0);
  for (int v = 0; v < labels.rows; ++v)
    for (int u = 0; u < labels.cols; ++u) {
      const int label = labels(v, u);
      if (label < 1 || label >= session::kMosdFirstObject * session::kMosdLabelsPerObject) continue;
      const cv::Vec3d p = preview.pointInBase(u, v);
      if (!finite(p)) continue;
      const double d = std::hypot(p[0] - tx, p[1] - ty);
      if (d < best) {
        best = d;
        found = p;
      }
    }
  if (best == std::numeric_limits<double>::max()) throw std::runtime_error("no table points");
  return {found[0], found[1], found[2]};
}

}  // namespace pats::ui::test
