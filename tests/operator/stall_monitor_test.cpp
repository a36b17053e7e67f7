// pats-operator's stall monitor under a real event loop (ProfilingApplication as in the app): a
// dispatch that keeps the GUI thread busy is found as a long gap with its CPU time and its
// receiver / event type; a gap the caller skips is not counted; events dispatched on another
// thread at the same time are not mistaken for the GUI thread's; a gap's time waiting for a core
// and its blocked time are told apart.
#include <gtest/gtest.h>

#include <pthread.h>
#include <sched.h>

#include <QEventLoop>
#include <QTimer>
#include <QThread>
#include <atomic>
#include <chrono>
#include <ctime>
#include <thread>

#include "stall_monitor.hpp"

namespace pats::operator_app {
namespace {

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

/// Burns `ms` of this thread's CPU time.
void burn(double ms) {
  const double until = threadCpuMs() + ms;
  volatile double x = 0;
  while (threadCpuMs() < until) x = x + 1;
}

/// Runs the event loop for `ms` (as the app does: exec, not processEvents polling).
void spin(int ms) {
  QEventLoop loop;
  QTimer::singleShot(ms, &loop, &QEventLoop::quit);
  loop.exec();
}

/// Burns CPU on QEvent::User; `skip` asks the monitor to forget the gap afterwards.
class Blocker : public QObject {
 public:
  Blocker(StallMonitor* monitor, double ms) : monitor_(monitor), ms_(ms) {}
  bool event(QEvent* e) override {
    if (e->type() != QEvent::User) return QObject::event(e);
    burn(ms_);
    if (monitor_ != nullptr) monitor_->skipCurrentGap();
    return true;
  }

 private:
  StallMonitor* monitor_;
  double ms_;
};

/// Counts events on the thread it lives on.
class Counter : public QObject {
 public:
  bool event(QEvent* e) override {
    if (e->type() != QEvent::User) return QObject::event(e);
    ++count;
    return true;
  }
  std::atomic<int> count{0};
};

TEST(StallMonitor, FindsTheDispatchThatBlockedTheLoop) {
  StallMonitor monitor;
  spin(50);
  monitor.reset();
  // Another thread dispatching all the while (notify() runs there too).
  QThread other;
  Counter counter;
  counter.moveToThread(&other);
  other.start();
  for (int i = 0; i < 2000; ++i) QCoreApplication::postEvent(&counter, new QEvent(QEvent::User));

  spin(30);  // the monitor has ticked since the reset
  Blocker blocker(nullptr, 60);
  QCoreApplication::postEvent(&blocker, new QEvent(QEvent::User));
  spin(100);
  other.quit();
  other.wait();
  EXPECT_EQ(counter.count.load(), 2000);

  ASSERT_GE(monitor.longCount(), 1u);
  EXPECT_GE(monitor.maxStallMs(), 50.0);
  EXPECT_GE(monitor.maxBusyMs(), 55.0);
  EXPECT_GT(monitor.gapsMs().size(), 5u);
  EXPECT_EQ(monitor.gapsMs().size(), monitor.gapsCpuMs().size());
  EXPECT_FLOAT_EQ(static_cast<float>(percentile(monitor.gapsMs(), 100)),
                  static_cast<float>(monitor.maxStallMs()));
  const StallMonitor::Stall* longest = nullptr;
  for (const auto& s : monitor.longStalls())
    if (longest == nullptr || s.wallMs > longest->wallMs) longest = &s;
  ASSERT_NE(longest, nullptr);
  EXPECT_EQ(longest->top.text(), "QObject / User");
  EXPECT_GE(longest->topCpuMs, 55.0);
  EXPECT_LE(longest->topCpuMs, longest->topWallMs + 1.0) << "CPU time of the GUI thread only";
}

// The longest gap is kept with what ran in it even when it is under the report level (the demo
// prints it: which dispatch made the maximum).
TEST(StallMonitor, KeepsTheLongestGapBelowTheReportLevelToo) {
  StallMonitor monitor;
  spin(50);
  monitor.reset();
  EXPECT_EQ(monitor.longest().wallMs, 0.0);
  spin(30);
  Blocker blocker(nullptr, 12);
  QCoreApplication::postEvent(&blocker, new QEvent(QEvent::User));
  spin(60);
  const StallMonitor::Stall& longest = monitor.longest();
  EXPECT_GE(monitor.maxStallMs(), 6.0);
  EXPECT_FLOAT_EQ(static_cast<float>(longest.wallMs), static_cast<float>(monitor.maxStallMs()));
  EXPECT_GT(longest.monotonicS, 0.0);
  // Unless the host held the loop longer elsewhere, the longest gap is the blocker's.
  if (longest.top.text() == "QObject / User") {
    EXPECT_GE(longest.busyMs, 11.0);
    EXPECT_GE(longest.topCpuMs, 11.0);
  } else {
    EXPECT_GE(longest.wallMs, 6.0) << longest.top.text();  // longer than the blocker's ≈ 7 ms
  }
  monitor.reset();
  EXPECT_EQ(monitor.longest().wallMs, 0.0);
}

TEST(StallMonitor, ASkippedGapIsNotAStall) {
  StallMonitor monitor;
  spin(50);
  monitor.reset();
  spin(30);
  Blocker blocker(&monitor, 60);
  QCoreApplication::postEvent(&blocker, new QEvent(QEvent::User));
  spin(100);
  EXPECT_GT(monitor.gapsMs().size(), 3u) << "the monitor ticked";
  EXPECT_LT(monitor.maxBusyMs(), 50.0) << "the 60 ms of CPU were skipped";
  // Judged by CPU time, not wall time: on a loaded machine an unrelated gap can be long too
  // (waiting for a core), but none holds the blocker's 60 ms of CPU.
  for (const auto& s : monitor.longStalls()) EXPECT_LT(s.busyMs, 50.0) << s.top.text();
}

/// The longest recorded stall.
StallMonitor::Stall longestStall(const StallMonitor& monitor) {
  StallMonitor::Stall longest;
  for (const auto& s : monitor.longStalls())
    if (s.wallMs > longest.wallMs) longest = s;
  return longest;
}

// A dispatch that sleeps: the gap is long, with little CPU and little waiting for a core.
TEST(StallMonitor, ABlockedGapIsNeitherCpuNorWaitingForACore) {
  StallMonitor monitor;
  spin(50);
  monitor.reset();
  spin(30);
  QTimer::singleShot(0, [] { std::this_thread::sleep_for(std::chrono::milliseconds(60)); });
  spin(100);
  if (monitor.gapsWaitMs().empty()) GTEST_SKIP() << "this kernel gives no schedstat";
  EXPECT_EQ(monitor.gapsWaitMs().size(), monitor.gapsMs().size());
  const StallMonitor::Stall s = longestStall(monitor);
  ASSERT_GE(s.wallMs, 50.0);
  EXPECT_LT(s.busyMs, 10.0);
  EXPECT_GE(s.waitMs, 0.0);
  EXPECT_LT(s.busyMs + s.waitMs, 0.5 * s.wallMs) << "most of the gap the thread slept";
}

// The GUI thread and a spinning thread share one core: in a 60 ms dispatch that runs by the
// wall clock the GUI thread gets about half the core and waits for it the rest.
TEST(StallMonitor, AGapSpentWaitingForACoreIsMeasured) {
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(sched_getcpu(), &one);
  cpu_set_t before;
  ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof before, &before), 0);
  ASSERT_EQ(pthread_setaffinity_np(pthread_self(), sizeof one, &one), 0);
  std::atomic<bool> stop{false};
  std::thread rival([&] {
    pthread_setaffinity_np(pthread_self(), sizeof one, &one);
    volatile double x = 0;
    while (!stop) x = x + 1;
  });
  StallMonitor monitor;
  spin(50);
  monitor.reset();
  spin(30);
  QTimer::singleShot(0, [] {
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(60);
    volatile double x = 0;
    while (std::chrono::steady_clock::now() < until) x = x + 1;
  });
  spin(100);
  stop = true;
  rival.join();
  pthread_setaffinity_np(pthread_self(), sizeof before, &before);
  if (monitor.gapsWaitMs().empty()) GTEST_SKIP() << "this kernel gives no schedstat";
  const StallMonitor::Stall s = longestStall(monitor);
  ASSERT_GE(s.wallMs, 50.0);
  EXPECT_GE(s.waitMs, 15.0) << "the rival had the core for part of the gap (CPU " << s.busyMs << " ms)";
  EXPECT_LE(s.busyMs + s.waitMs, s.wallMs + StallMonitor::kTickMs + 2.0);
}

TEST(StallMonitor, Percentiles) {
  std::vector<float> v;
  for (int i = 100; i >= 1; --i) v.push_back(static_cast<float>(i));
  EXPECT_EQ(percentile(v, 50), 50.0);
  EXPECT_EQ(percentile(v, 99), 99.0);
  EXPECT_EQ(percentile(v, 100), 100.0);
  EXPECT_EQ(percentile(v, 0), 1.0);
  EXPECT_EQ(percentile({}, 50), 0.0);
}

}  // namespace
}  // namespace pats::operator_app

int main(int argc, char** argv) {
  pats::operator_app::ProfilingApplication app(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
