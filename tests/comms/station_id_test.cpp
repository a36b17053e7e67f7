// Station ids as every comms message carries them: drawn from the kernel, never 0, different on
// every draw, printed as 16 lower-case hex digits.
#include "pats/common/station_id.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <set>
#include <string>

namespace pats::common {
namespace {

TEST(StationIdTest, NewIdsAreNeverNoStationAndDifferBetweenCalls) {
  constexpr int kDraws = 1000;
  std::set<StationId> seen;
  int highBitSet = 0;
  for (int i = 0; i < kDraws; ++i) {
    const StationId id = newStationId();
    EXPECT_NE(id, kNoStation);
    seen.insert(id);
    highBitSet += (id >> 63) != 0 ? 1 : 0;
  }
  // 1000 draws of 64 random bits collide with probability ~3e-14.
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(kDraws));
  // All 64 bits are drawn, not only the low 32 (a truncated draw would never set bit 63; a
  // fair one sets it in 500 ± 16 of 1000 draws, so 400 … 600 fails with probability < 1e-9).
  EXPECT_GT(highBitSet, 400);
  EXPECT_LT(highBitSet, 600);
}

TEST(StationIdTest, FormatsAsSixteenLowerCaseHexDigits) {
  EXPECT_EQ(formatStationId(0x3f2a09c1d4e5b677ULL), "3f2a09c1d4e5b677");
  EXPECT_EQ(formatStationId(1), "0000000000000001");
  EXPECT_EQ(formatStationId(0xABCDEF0123456789ULL), "abcdef0123456789");
  EXPECT_EQ(formatStationId(~StationId{0}), "ffffffffffffffff");
  for (int i = 0; i < 100; ++i) {
    const StationId id = newStationId();
    const std::string text = formatStationId(id);
    ASSERT_EQ(text.size(), 16u) << text;
    for (const char c : text) {
      EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(c)) || (c >= 'a' && c <= 'f')) << text;
    }
    EXPECT_EQ(std::stoull(text, nullptr, 16), id) << text;
  }
}

}  // namespace
}  // namespace pats::common
