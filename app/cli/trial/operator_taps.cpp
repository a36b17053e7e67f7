#include "operator_taps.hpp"

#include <algorithm>
#include <cmath>

namespace pats::cli::trial {

std::vector<cv::Point> frontFacePoints(const TruthObject& object) {
  if (!object.front_face) return {};
  const cv::Point f = *object.front_face;
  int top = f.y;
  int bottom = f.y;
  while (top > 0 && object.mask(top - 1, f.x) != 0) --top;
  while (bottom + 1 < object.mask.rows && object.mask(bottom + 1, f.x) != 0) ++bottom;
  return {f, cv::Point(f.x, f.y + (bottom - f.y) / 2), cv::Point(f.x, f.y - (f.y - top) / 2)};
}

std::vector<TruthSpot> placeOrder(std::vector<TruthSpot> spots) {
  const auto reach = [](const TruthSpot& s) { return std::hypot(s.point[0], s.point[1]); };
  std::stable_sort(spots.begin(), spots.end(), [&](const TruthSpot& a, const TruthSpot& b) {
    const bool a_in = reach(a) <= kComfortablePlaceReach;
    const bool b_in = reach(b) <= kComfortablePlaceReach;
    if (a_in != b_in) return a_in;
    return a_in ? reach(a) > reach(b) : reach(a) < reach(b);
  });
  return spots;
}

}  // namespace pats::cli::trial
