#include "pats/common/thread_priority.hpp"

#include <thread>

#include <gtest/gtest.h>

namespace pats::common {
namespace {

// Each on a thread of its own: a thread cannot get its priority back once lowered.
TEST(ThreadPriority, LowersOnlyTheCallingThreadAndNeverRaises) {
  const int base = currentThreadNice();
  int lowered = -100, again = -100, started = -100;
  std::thread([&] {
    lowered = lowerCurrentThreadTo(base + 3);
    again = lowerCurrentThreadTo(base + 1);  // already nicer: kept
    std::thread([&] { started = currentThreadNice(); }).join();
  }).join();
  EXPECT_EQ(lowered, std::min(base + 3, kLowestNice));
  EXPECT_EQ(again, lowered);
  EXPECT_EQ(started, lowered) << "threads inherit the nice value of the thread that starts them";
  EXPECT_EQ(currentThreadNice(), base) << "the caller's own thread is untouched";
}

TEST(ThreadPriority, CapsAtTheLowestPriority) {
  int nice = -100;
  std::thread([&] { nice = lowerCurrentThreadTo(kLowestNice + 20); }).join();
  EXPECT_EQ(nice, kLowestNice);
}

}  // namespace
}  // namespace pats::common
