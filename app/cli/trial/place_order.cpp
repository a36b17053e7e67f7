#include "place_order.hpp"

#include <algorithm>
#include <cmath>

namespace pats::cli::trial {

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
