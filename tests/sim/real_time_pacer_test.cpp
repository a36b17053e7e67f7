// The pace's wall → simulation time map, which pats-sim uses for trajectory stamps.
#include "pats/sim/real_time_pacer.hpp"

#include <gtest/gtest.h>

namespace pats::sim {
namespace {

using namespace std::chrono_literals;

TEST(RealTimePacer, MapsWallInstantsToTheSimulationTimeItSchedules) {
  const auto before = std::chrono::steady_clock::now();
  const RealTimePacer pacer(2.0, 10.0);
  const auto after = std::chrono::steady_clock::now();
  // 1 s of wall time after construction is 2 s of simulated time after 10 s.
  const auto at = pacer.simTimeAt(after + 1s);
  ASSERT_TRUE(at.has_value());
  EXPECT_LE(*at, 12.0 + 2.0 * std::chrono::duration<double>(after - before).count());
  EXPECT_GE(*at, 12.0);
  EXPECT_NEAR(*pacer.simTimeAt(after + 3s) - *at, 4.0, 1e-9);
  // Unpaced: no schedule to map to.
  EXPECT_FALSE(RealTimePacer(0.0).simTimeAt(after).has_value());
  EXPECT_EQ(RealTimePacer(-1.0).speed(), 0.0);
}

}  // namespace
}  // namespace pats::sim
