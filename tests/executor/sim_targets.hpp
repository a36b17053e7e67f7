#pragma once
// Taps on the simulator's objects chosen from its ground truth, as an operator would make them.
// Inside a cabinet a top grasp cannot work (the shelf above leaves no room for the wrist), so the
// operator taps an object's front face: the grasp geometry then makes a side grasp.

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "pats/sim/rgbd_frame.hpp"

namespace pats::executor::testing {

struct Tap {
  int u = 0;
  int v = 0;
};

// A pixel of `mask` (255 = object) on the object's side facing the camera, at the height of
// `centre` (base frame) within ± `band`, at least `inset` pixels inside the mask, no more than
// `frontDepthBand` farther from the camera than the nearest such pixel, in the middle of them (by
// image column). nullopt when the object shows no such face.
inline std::optional<Tap> frontFacePixel(const sim::RgbdFrame& frame, const std::vector<std::uint8_t>& mask,
                                         const Eigen::Vector3d& centre, double band = 0.012, int inset = 5,
                                         double frontDepthBand = 0.02) {
  const int w = frame.color.width;
  const int h = frame.color.height;
  const auto inside = [&](int u, int v) {
    return u >= 0 && v >= 0 && u < w && v < h && mask[static_cast<std::size_t>(v * w + u)] != 0;
  };
  struct Candidate {
    Tap tap;
    float depth;
  };
  std::vector<Candidate> candidates;
  float nearest = 1e9F;
  for (int v = inset; v < h - inset; ++v) {
    for (int u = inset; u < w - inset; ++u) {
      if (!inside(u, v) || !inside(u - inset, v) || !inside(u + inset, v) || !inside(u, v - inset) ||
          !inside(u, v + inset)) {
        continue;
      }
      const auto& p = frame.cloud[static_cast<std::size_t>(v * w + u)];
      if (!std::isfinite(p.z)) continue;
      const Eigen::Vector3d q = frame.info.base_from_camera * Eigen::Vector3d(p.x, p.y, p.z);
      if (std::abs(q.z() - centre.z()) > band) continue;
      candidates.push_back({{u, v}, p.z});
      nearest = std::min(nearest, p.z);
    }
  }
  // The outer wall facing the camera is the nearest surface at that height; through the open top
  // of a hollow object the camera also sees the inner back wall there, which is no place to tap.
  std::vector<Tap> front;
  double mean_u = 0.0;
  for (const auto& c : candidates) {
    if (c.depth > nearest + static_cast<float>(frontDepthBand)) continue;
    front.push_back(c.tap);
    mean_u += c.tap.u;
  }
  if (front.empty()) return std::nullopt;
  mean_u /= static_cast<double>(front.size());
  Tap best = front.front();
  for (const auto& c : front) {
    if (std::abs(c.u - mean_u) < std::abs(best.u - mean_u)) best = c;
  }
  return best;
}

}  // namespace pats::executor::testing
