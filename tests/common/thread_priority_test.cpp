#include "pats/common/thread_priority.hpp"

#include <pthread.h>

#include <condition_variable>
#include <mutex>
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

// Another thread, found by its name in the process's thread list, lowered from outside.
TEST(ThreadPriority, FindsAThreadByNameAndLowersItFromOutside) {
  const int base = currentThreadNice();
  std::mutex m;
  std::condition_variable cv;
  bool named = false, done = false;
  int seen = -100;
  std::thread worker([&] {
    pthread_setname_np(pthread_self(), "pats-prio-test");
    std::unique_lock lock(m);
    named = true;
    cv.notify_all();
    cv.wait(lock, [&] { return done; });
    seen = currentThreadNice();
  });
  {
    std::unique_lock lock(m);
    cv.wait(lock, [&] { return named; });
  }
  pid_t tid = 0;
  int listed = -100;
  for (const ThreadInfo& t : processThreads()) {
    if (t.name == "pats-prio-test") {
      tid = t.tid;
      listed = t.nice;
    }
  }
  ASSERT_NE(tid, 0) << "the named thread is in the list";
  EXPECT_NE(tid, ::gettid());
  EXPECT_EQ(listed, base);
  lowerThreadTo(tid, base + 4);
  lowerThreadTo(tid, base + 2);  // already nicer: kept
  EXPECT_EQ(threadNice(tid), std::min(base + 4, kLowestNice));
  {
    std::lock_guard lock(m);
    done = true;
  }
  cv.notify_all();
  worker.join();
  EXPECT_EQ(seen, std::min(base + 4, kLowestNice));
  EXPECT_EQ(currentThreadNice(), base) << "the caller's own thread is untouched";
  bool self = false;
  for (const ThreadInfo& t : processThreads()) self = self || t.tid == ::gettid();
  EXPECT_TRUE(self);
  EXPECT_FALSE(threadNice(-5).has_value()) << "no such thread";
}

}  // namespace
}  // namespace pats::common
