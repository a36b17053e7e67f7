#include "pats/sim/scene_truth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pats/sim/sim_error.hpp"
#include "pats/sim/simulator.hpp"

namespace pats::sim {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr std::uint8_t kMaskOn = 255;  // as SegmentationImage::mask()

// Felzenszwalb & Huttenlocher's 1D squared Euclidean distance transform of `f` (0 at outside
// samples, +inf inside) into `d`, with scratch buffers `v` (parabola sites) and `z` (bounds).
void distanceTransform1d(const std::vector<double>& f, std::vector<double>& d, std::vector<int>& v,
                         std::vector<double>& z) {
  const int n = static_cast<int>(f.size());
  v.assign(static_cast<std::size_t>(n), 0);
  z.assign(static_cast<std::size_t>(n) + 1, 0.0);
  d.assign(static_cast<std::size_t>(n), kInfinity);
  // Sites are the finite samples only (inside samples contribute nothing).
  int k = -1;
  for (int q = 0; q < n; ++q) {
    const double fq = f[static_cast<std::size_t>(q)];
    if (!std::isfinite(fq)) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInfinity;
      z[1] = kInfinity;
      continue;
    }
    double s = 0.0;
    while (true) {  // terminates: z[0] = -inf
      const int p = v[static_cast<std::size_t>(k)];
      const double fp = f[static_cast<std::size_t>(p)];
      s = ((fq + q * q) - (fp + p * p)) / (2.0 * (q - p));
      if (s > z[static_cast<std::size_t>(k)]) break;
      --k;
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = s;
    z[static_cast<std::size_t>(k) + 1] = kInfinity;
  }
  if (k < 0) return;
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<std::size_t>(j) + 1] < q) ++j;
    const int p = v[static_cast<std::size_t>(j)];
    d[static_cast<std::size_t>(q)] = (q - p) * (q - p) + f[static_cast<std::size_t>(p)];
  }
}

// Spots on the table-top grid that pass the clearance and visibility tests.
std::vector<FreeSpot> candidateSpots(Simulator& simulator, const RgbdFrame& frame,
                                     const SegmentationImage& labels,
                                     const std::vector<ObjectTruth>& objects,
                                     const FreeSpotOptions& options) {
  const SurfaceBox table = simulator.surfaceBox(kPlaceTableGeom);
  const double reach_x = table.half_extents.x() - options.edge_margin_m;
  const double reach_y = table.half_extents.y() - options.edge_margin_m;
  std::vector<FreeSpot> spots;
  if (reach_x < 0.0 || reach_y < 0.0) return spots;
  const Eigen::Isometry3d camera_from_base = frame.info.base_from_camera.inverse();
  const auto steps_x = static_cast<int>(std::floor(2.0 * reach_x / options.grid_step_m));
  const auto steps_y = static_cast<int>(std::floor(2.0 * reach_y / options.grid_step_m));
  for (int i = 0; i <= steps_x; ++i) {
    for (int j = 0; j <= steps_y; ++j) {
      const Eigen::Vector3d local(-reach_x + i * options.grid_step_m,
                                  -reach_y + j * options.grid_step_m, table.half_extents.z());
      FreeSpot spot;
      spot.point_base = table.base_from_box * local;
      spot.clearance_m = kInfinity;
      for (const auto& object : objects) {
        const double gap =
            (spot.point_base.head<2>() - object.base_from_object.translation().head<2>()).norm() -
            object.half_extents.head<2>().norm();
        spot.clearance_m = std::min(spot.clearance_m, gap);
      }
      if (spot.clearance_m < options.min_clearance_m) continue;
      const Eigen::Vector3d in_camera = camera_from_base * spot.point_base;
      if (in_camera.z() <= frame.info.near_m) continue;
      const Eigen::Vector2d pixel = project(frame.info.intrinsics, in_camera);
      spot.u = static_cast<int>(std::lround(pixel.x()));
      spot.v = static_cast<int>(std::lround(pixel.y()));
      if (spot.u < 0 || spot.v < 0 || spot.u >= frame.color.width || spot.v >= frame.color.height)
        continue;
      const auto index =
          static_cast<std::size_t>(spot.v) * static_cast<std::size_t>(frame.color.width) +
          static_cast<std::size_t>(spot.u);
      const float depth = frame.depth_m[index];
      if (!std::isfinite(depth) || std::abs(depth - in_camera.z()) > options.visibility_tolerance_m)
        continue;
      if (labels.labels[index] != SegmentationImage::kNoObject) continue;
      spots.push_back(spot);
    }
  }
  // Best first: most clearance, then nearest the table centre; then keep them apart.
  const Eigen::Vector2d centre = table.base_from_box.translation().head<2>();
  std::stable_sort(spots.begin(), spots.end(), [&](const FreeSpot& a, const FreeSpot& b) {
    if (a.clearance_m != b.clearance_m) return a.clearance_m > b.clearance_m;
    return (a.point_base.head<2>() - centre).norm() < (b.point_base.head<2>() - centre).norm();
  });
  std::vector<FreeSpot> kept;
  for (const auto& spot : spots) {
    if (static_cast<int>(kept.size()) >= options.max_spots) break;
    const bool apart = std::all_of(kept.begin(), kept.end(), [&](const FreeSpot& other) {
      return (other.point_base - spot.point_base).norm() >= options.min_separation_m;
    });
    if (apart) kept.push_back(spot);
  }
  return kept;
}

void validate(const FreeSpotOptions& options) {
  const bool finite = std::isfinite(options.grid_step_m) && std::isfinite(options.edge_margin_m) &&
                      std::isfinite(options.min_clearance_m) &&
                      std::isfinite(options.visibility_tolerance_m) &&
                      std::isfinite(options.min_separation_m);
  if (!finite || options.grid_step_m <= 0.0 || options.edge_margin_m < 0.0 ||
      options.visibility_tolerance_m < 0.0 || options.min_separation_m < 0.0 ||
      options.max_spots < 0) {
    throw SimError(
        "free spot options: step must be > 0, margins, tolerance, separation and count ≥ 0");
  }
}

// The arm as measured now: its joints (not the fingers), the TCP and the finger opening.
ArmTruth armTruth(const Simulator& simulator) {
  ArmTruth arm;
  const JointState state = simulator.jointState();
  const std::vector<std::string>& names = simulator.armJointNames();
  for (std::size_t i = 0; i < state.names.size(); ++i) {
    if (std::find(names.begin(), names.end(), state.names[i]) != names.end()) {
      arm.joints.emplace_back(state.names[i], state.positions[i]);
    }
  }
  arm.tcp_base = simulator.tcpPose().translation();
  arm.gripper_opening_m = simulator.gripperState().width_m;
  return arm;
}

}  // namespace

std::optional<InteriorPixel> farthestInteriorPixel(const std::vector<std::uint8_t>& mask, int width,
                                                   int height) {
  if (width <= 0 || height <= 0 ||
      mask.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw SimError("interior pixel: mask size does not match " + std::to_string(width) + "x" +
                   std::to_string(height));
  }
  // Padded by one outside pixel on every side, so the image border counts as border.
  const int pw = width + 2;
  const int ph = height + 2;
  std::vector<double> grid(static_cast<std::size_t>(pw) * static_cast<std::size_t>(ph), 0.0);
  bool any = false;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      if (mask[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) +
               static_cast<std::size_t>(u)] == 0) {
        continue;
      }
      grid[static_cast<std::size_t>(v + 1) * static_cast<std::size_t>(pw) +
           static_cast<std::size_t>(u + 1)] = kInfinity;
      any = true;
    }
  }
  if (!any) return std::nullopt;
  std::vector<double> line;
  std::vector<double> out;
  std::vector<int> sites;
  std::vector<double> bounds;
  for (int x = 0; x < pw; ++x) {  // columns
    line.resize(static_cast<std::size_t>(ph));
    for (int y = 0; y < ph; ++y)
      line[static_cast<std::size_t>(y)] = grid[static_cast<std::size_t>(y * pw + x)];
    distanceTransform1d(line, out, sites, bounds);
    for (int y = 0; y < ph; ++y)
      grid[static_cast<std::size_t>(y * pw + x)] = out[static_cast<std::size_t>(y)];
  }
  InteriorPixel best;
  double best_d2 = -1.0;
  line.resize(static_cast<std::size_t>(pw));
  for (int y = 1; y <= height; ++y) {  // rows, in raster order
    std::copy_n(grid.begin() + static_cast<std::ptrdiff_t>(y * pw), pw, line.begin());
    distanceTransform1d(line, out, sites, bounds);
    for (int x = 1; x <= width; ++x) {
      const auto inside = mask[static_cast<std::size_t>(y - 1) * static_cast<std::size_t>(width) +
                               static_cast<std::size_t>(x - 1)] != 0;
      if (inside && out[static_cast<std::size_t>(x)] > best_d2) {
        best_d2 = out[static_cast<std::size_t>(x)];
        best = InteriorPixel{x - 1, y - 1, std::sqrt(best_d2)};
      }
    }
  }
  return best;
}

SceneTruth captureSceneTruth(Simulator& simulator, const FreeSpotOptions& options) {
  validate(options);
  const RgbdFrame frame = simulator.renderRgbd();
  const SegmentationImage labels = simulator.renderSegmentation();
  const std::vector<ObjectTruth> objects = simulator.objects();
  SceneTruth truth;
  truth.scene = simulator.sceneName();
  truth.stamp = frame.stamp;
  truth.width = labels.width;
  truth.height = labels.height;
  for (const auto& object : objects) {
    VisibleObject visible;
    visible.name = object.name;
    visible.position_base = object.base_from_object.translation();
    visible.upright = object.upright;
    visible.half_extents = object.half_extents;
    const auto mask = labels.mask(object.name);
    for (std::size_t i = 0; i < mask.size();) {
      if (mask[i] == 0) {
        ++i;
        continue;
      }
      const std::size_t first = i;
      while (i < mask.size() && mask[i] != 0) ++i;
      visible.mask_runs.emplace_back(first, i - first);
    }
    visible.box = PixelBox{labels.width, labels.height, -1, -1};
    for (int v = 0; v < labels.height; ++v) {
      for (int u = 0; u < labels.width; ++u) {
        if (mask[static_cast<std::size_t>(v) * static_cast<std::size_t>(labels.width) +
                 static_cast<std::size_t>(u)] == 0) {
          continue;
        }
        ++visible.visible_pixels;
        visible.box.u_min = std::min(visible.box.u_min, u);
        visible.box.v_min = std::min(visible.box.v_min, v);
        visible.box.u_max = std::max(visible.box.u_max, u);
        visible.box.v_max = std::max(visible.box.v_max, v);
      }
    }
    if (const auto interior = farthestInteriorPixel(mask, labels.width, labels.height)) {
      visible.interior = *interior;
      // The side facing the camera: visible surface at the object's centre height.
      std::vector<std::uint8_t> band(mask.size(), 0);
      const double centre_depth =
          (frame.info.base_from_camera.inverse() * visible.position_base).z();
      for (std::size_t i = 0; i < mask.size(); ++i) {
        const auto& p = frame.cloud[i];
        if (mask[i] == 0 || !std::isfinite(p.z)) continue;
        const Eigen::Vector3d in_base =
            frame.info.base_from_camera * Eigen::Vector3d(p.x, p.y, p.z);
        // The half nearer the camera than the object's centre: through a hollow object's open
        // top the camera also sees its inner back wall at the same height.
        const bool front_half = p.z < centre_depth;
        if (front_half && std::abs(in_base.z() - visible.position_base.z()) <= kFrontBandM) {
          band[i] = kMaskOn;
        }
      }
      visible.front_face = farthestInteriorPixel(band, labels.width, labels.height);
    } else {
      visible.box = PixelBox{};
    }
    truth.objects.push_back(std::move(visible));
  }
  truth.free_spots = candidateSpots(simulator, frame, labels, objects, options);
  truth.table_height = simulator.surfaceHeight(kPlaceTableGeom);
  truth.held_object = simulator.heldObject();
  truth.arm = armTruth(simulator);
  return truth;
}

}  // namespace pats::sim
