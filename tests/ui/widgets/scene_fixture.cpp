#include "scene_fixture.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "pats/common/pcd_reader.hpp"
#include "pats/vision/segmenter.hpp"

namespace pats::ui::testing {

namespace {

constexpr int kPreviewStep = 4;

cv::Mat3f pointsOf(const common::OrganizedCloud& cloud) {
  cv::Mat3f xyz(cloud.height, cloud.width);
  for (int v = 0; v < cloud.height; ++v)
    for (int u = 0; u < cloud.width; ++u) {
      const common::CloudPoint& p = cloud.points[cloud.index(u, v)];
      xyz(v, u) = {p.x, p.y, p.z};
    }
  return xyz;
}

bool finite(const cv::Vec3f& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

std::shared_ptr<const session::PreviewCloud> decimate(const cv::Mat3f& xyz,
                                                      const cv::Mat3b& image) {
  auto c = std::make_shared<session::PreviewCloud>();
  c->frameId = "camera";
  c->width = xyz.cols / kPreviewStep;
  c->height = xyz.rows / kPreviewStep;
  c->xyz.reserve(3 * c->size());
  c->rgb.reserve(3 * c->size());
  for (int r = 0; r < c->height; ++r)
    for (int q = 0; q < c->width; ++q) {
      const cv::Vec3f p = xyz(r * kPreviewStep, q * kPreviewStep);
      const cv::Vec3b bgr = image(r * kPreviewStep, q * kPreviewStep);
      for (int k = 0; k < 3; ++k) c->xyz.push_back(p[k]);
      c->rgb.insert(c->rgb.end(), {bgr[2], bgr[1], bgr[0]});
    }
  return c;
}

/// Unit table normal pointing away from the camera (downwards onto the table).
cv::Vec3d tableDown(const RealScene& s) {
  std::vector<cv::Vec3d> pts;
  for (int v = 0; v < s.xyz.rows; v += 4)
    for (int u = 0; u < s.xyz.cols; u += 4) {
      const int label = s.labelled.labels(v, u);
      if (label >= 1 && label < session::kMosdLabelsPerObject && finite(s.xyz(v, u)))
        pts.emplace_back(s.xyz(v, u));
    }
  if (pts.size() < 10) return {0, 1, 0};
  cv::Vec3d mean(0, 0, 0);
  for (const auto& p : pts) mean += p;
  mean *= 1.0 / static_cast<double>(pts.size());
  cv::Matx33d cov = cv::Matx33d::zeros();
  for (const auto& p : pts) {
    const cv::Vec3d d = p - mean;
    cov += d * d.t();
  }
  cv::Mat evals, evecs;
  cv::eigen(cv::Mat(cov), evals, evecs);  // descending: the last row is the normal
  cv::Vec3d n(evecs.at<double>(2, 0), evecs.at<double>(2, 1), evecs.at<double>(2, 2));
  if (n.dot(mean) < 0) n = -n;
  return n / cv::norm(n);
}

std::array<double, 4> quaternionOf(const cv::Matx33d& r) {
  // Columns of r are the TCP axes in the cloud frame.
  const double tr = r(0, 0) + r(1, 1) + r(2, 2);
  double x, y, z, w;
  if (tr > 0) {
    const double s = std::sqrt(tr + 1.0) * 2;
    w = 0.25 * s;
    x = (r(2, 1) - r(1, 2)) / s;
    y = (r(0, 2) - r(2, 0)) / s;
    z = (r(1, 0) - r(0, 1)) / s;
  } else if (r(0, 0) > r(1, 1) && r(0, 0) > r(2, 2)) {
    const double s = std::sqrt(1.0 + r(0, 0) - r(1, 1) - r(2, 2)) * 2;
    w = (r(2, 1) - r(1, 2)) / s;
    x = 0.25 * s;
    y = (r(0, 1) + r(1, 0)) / s;
    z = (r(0, 2) + r(2, 0)) / s;
  } else if (r(1, 1) > r(2, 2)) {
    const double s = std::sqrt(1.0 + r(1, 1) - r(0, 0) - r(2, 2)) * 2;
    w = (r(0, 2) - r(2, 0)) / s;
    x = (r(0, 1) + r(1, 0)) / s;
    y = 0.25 * s;
    z = (r(1, 2) + r(2, 1)) / s;
  } else {
    const double s = std::sqrt(1.0 + r(2, 2) - r(0, 0) - r(1, 1)) * 2;
    w = (r(1, 0) - r(0, 1)) / s;
    x = (r(0, 2) + r(2, 0)) / s;
    y = (r(1, 2) + r(2, 1)) / s;
    z = 0.25 * s;
  }
  return {x, y, z, w};
}

}  // namespace

cv::Point RealScene::objectCentre(int k) const {
  const cv::Mat1b mask = labelled.objectMask(k);
  const cv::Moments m = cv::moments(mask, true);
  cv::Point c(static_cast<int>(m.m10 / std::max(m.m00, 1.0)),
              static_cast<int>(m.m01 / std::max(m.m00, 1.0)));
  if (mask(c) == 0) {  // a concave object: the nearest pixel on the mask
    std::vector<cv::Point> on;
    cv::findNonZero(mask, on);
    double best = 1e18;
    for (const auto& p : on) {
      const double d = cv::norm(p - c);
      if (d < best) best = d, c = p;
    }
  }
  return c;
}

std::optional<cv::Vec3f> RealScene::pointAt(cv::Point px) const {
  for (int r = 0; r <= 6; ++r)
    for (int dv = -r; dv <= r; ++dv)
      for (int du = -r; du <= r; ++du) {
        const cv::Point q(px.x + du, px.y + dv);
        if (q.x < 0 || q.y < 0 || q.x >= xyz.cols || q.y >= xyz.rows) continue;
        if (finite(xyz(q))) return xyz(q);
      }
  return std::nullopt;
}

session::Proposal RealScene::topGraspAt(session::RequestId id, cv::Point px, double width) const {
  session::Proposal p;
  p.requestId = id;
  p.kind = session::RequestKind::kGrasp;
  p.feasible = true;
  p.graspType = session::GraspType::kTop;
  p.gripperWidth = width;
  const cv::Vec3f at = pointAt(px).value_or(cv::Vec3f(0, 0, 1));
  p.pose.position = {at[0], at[1], at[2]};
  const cv::Vec3d z = tableDown(*this);
  cv::Vec3d y = cv::Vec3d(1, 0, 0) - z * z[0];  // closing axis: image-horizontal
  y /= cv::norm(y);
  const cv::Vec3d x = y.cross(z);
  const cv::Matx33d r(x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]);
  p.pose.orientation = quaternionOf(r);
  p.approach = {z[0], z[1], z[2]};
  p.approachLength = 0.10;
  p.planningTime = 0.84;
  return p;
}

const RealScene* realScene(const std::string& file) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<RealScene>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[file];
  if (slot) return slot.get();
  const std::string path = std::string(PATS_SHARED_DATA_DIR) + "/rgbd/pcl_mosd/" + file;
  if (!std::filesystem::exists(path)) return nullptr;
  auto s = std::make_unique<RealScene>();
  s->path = path;
  const common::OrganizedCloud cloud = common::readPcd(path);
  s->labelled = session::labelledSceneFromCloud(cloud, file);
  s->xyz = pointsOf(cloud);
  const auto t0 = std::chrono::steady_clock::now();
  auto seg = vision::segment(s->labelled.image);
  s->segmentMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  constexpr session::TimeNs kStamp = 1'700'000'000'000'000'000;
  s->snapshot = session::makeSnapshot(kStamp, s->labelled.image, std::move(seg.tree),
                                      std::move(seg.saliency));
  s->preview = decimate(s->xyz, s->labelled.image);
  slot = std::move(s);
  return slot.get();
}

}  // namespace pats::ui::testing
