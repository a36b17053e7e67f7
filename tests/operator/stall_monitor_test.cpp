// pats-operator's stall monitor under a real event loop (ProfilingApplication as in the app): a
// dispatch that keeps the GUI thread busy is found as a long gap with its CPU time and its
// receiver / event type; a gap the caller skips is not counted; events dispatched on another
// thread at the same time are not mistaken for the GUI thread's.
#include <gtest/gtest.h>

#include <QEventLoop>
#include <QTimer>
#include <QThread>
#include <atomic>
#include <ctime>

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
