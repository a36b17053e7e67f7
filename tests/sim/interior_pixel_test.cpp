#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "pats/sim/scene_truth.hpp"
#include "pats/sim/sim_error.hpp"

namespace pats::sim {
namespace {

// Distance of (u, v) to the nearest outside pixel or the image border, by brute force.
double bruteDistance(const std::vector<std::uint8_t>& mask, int w, int h, int u, int v) {
  double best = std::numeric_limits<double>::infinity();
  for (int y = -1; y <= h; ++y) {
    for (int x = -1; x <= w; ++x) {
      const bool outside =
          x < 0 || y < 0 || x >= w || y >= h || mask[static_cast<std::size_t>(y * w + x)] == 0;
      if (outside) best = std::min(best, std::hypot(x - u, y - v));
    }
  }
  return best;
}

TEST(FarthestInteriorPixel, IsTheCentreOfARectangle) {
  const int w = 20;
  const int h = 15;
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(w * h), 0);
  for (int v = 3; v <= 11; ++v) {
    for (int u = 5; u <= 13; ++u) mask[static_cast<std::size_t>(v * w + u)] = 255;
  }
  const auto interior = farthestInteriorPixel(mask, w, h);
  ASSERT_TRUE(interior.has_value());
  EXPECT_EQ(interior->u, 9);
  EXPECT_EQ(interior->v, 7);
  EXPECT_DOUBLE_EQ(interior->distance_px, 5.0);
}

TEST(FarthestInteriorPixel, CountsTheImageBorderAsBorder) {
  const int w = 12;
  const int h = 6;
  const std::vector<std::uint8_t> mask(static_cast<std::size_t>(w * h), 1);  // all inside
  const auto interior = farthestInteriorPixel(mask, w, h);
  ASSERT_TRUE(interior.has_value());
  EXPECT_DOUBLE_EQ(interior->distance_px, 3.0);  // rows 2 and 3 are 3 px from the border
  EXPECT_EQ(interior->v, 2);                     // the first in raster order
  EXPECT_EQ(interior->u, 2);
}

TEST(FarthestInteriorPixel, MatchesBruteForceOnRandomBlobs) {
  std::mt19937 rng(7);
  const int w = 31;
  const int h = 23;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(w * h), 0);
    std::uniform_int_distribution<int> cx(0, w - 1);
    std::uniform_int_distribution<int> cy(0, h - 1);
    std::uniform_int_distribution<int> radius(1, 9);
    for (int disc = 0; disc < 4; ++disc) {
      const int x0 = cx(rng);
      const int y0 = cy(rng);
      const int r = radius(rng);
      for (int v = 0; v < h; ++v) {
        for (int u = 0; u < w; ++u) {
          if ((u - x0) * (u - x0) + (v - y0) * (v - y0) <= r * r)
            mask[static_cast<std::size_t>(v * w + u)] = 255;
        }
      }
    }
    double best = -1.0;
    int best_u = -1;
    int best_v = -1;
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        if (mask[static_cast<std::size_t>(v * w + u)] == 0) continue;
        const double d = bruteDistance(mask, w, h, u, v);
        if (d > best + 1e-12) {
          best = d;
          best_u = u;
          best_v = v;
        }
      }
    }
    const auto interior = farthestInteriorPixel(mask, w, h);
    ASSERT_TRUE(interior.has_value());
    EXPECT_NEAR(interior->distance_px, best, 1e-9) << "trial " << trial;
    EXPECT_EQ(interior->u, best_u) << "trial " << trial;
    EXPECT_EQ(interior->v, best_v) << "trial " << trial;
  }
}

TEST(FarthestInteriorPixel, EmptyRegionHasNoneAndBadSizesThrow) {
  EXPECT_FALSE(farthestInteriorPixel(std::vector<std::uint8_t>(6, 0), 3, 2).has_value());
  EXPECT_THROW(farthestInteriorPixel(std::vector<std::uint8_t>(5, 1), 3, 2), SimError);
  EXPECT_THROW(farthestInteriorPixel({}, 0, 0), SimError);
}

}  // namespace
}  // namespace pats::sim
