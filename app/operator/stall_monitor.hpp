#pragma once
/// \file
/// \brief GUI event-loop stall measurement for pats-operator: a 5 ms precise timer whose gaps
/// (minus the period) are how long the event loop did not get round to it, with the GUI thread's
/// CPU time in each gap and its time runnable but waiting for a core (Linux schedstat), every
/// gap kept for percentiles, and — when the QApplication is a ProfilingApplication — which event
/// dispatch was running in a long gap. The rest of a gap's wall time the thread was blocked (a
/// lock, the X server, the event loop's own wait). GUI thread only.

#include <QApplication>
#include <QElapsedTimer>
#include <QObject>
#include <QTimer>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pats::operator_app {

/// One event dispatch as seen by QApplication::notify: the receiver's class (for a QTimer, its
/// parent's, which says whose timer it is) and the event type. Static strings, no allocation.
struct DispatchLabel {
  const char* receiverClass = nullptr;
  const char* ownerClass = nullptr;  ///< the receiver's parent's class, or nullptr
  int eventType = 0;
  std::string text() const;
};

class StallMonitor : public QObject {
  Q_OBJECT
 public:
  explicit StallMonitor(QObject* parent = nullptr);
  ~StallMonitor() override;
  /// Starts a new measurement (forgets every gap so far).
  void reset();
  /// Forgets the gap in progress: work the caller does on purpose (a demo screenshot) is not a
  /// stall of the product.
  void skipCurrentGap();

  /// The timer's period, ms, and the gap beyond it reported as a stall.
  static constexpr int kTickMs = 5;
  static constexpr double kReportMs = 16;
  static constexpr std::size_t kMaxReports = 400;

  /// One gap between ticks: wall ms beyond the period, GUI-thread CPU ms in the gap, and the
  /// longest event dispatch (top level of notify) in it and the longest nested one (a widget's
  /// paint inside the window's update request, say).
  struct Stall {
    double atMs = 0, wallMs = 0, busyMs = 0;
    /// CLOCK_MONOTONIC at the gap's end, s (to find it in a kernel trace, trace_clock mono).
    double monotonicS = 0;
    /// ms runnable but not running (waiting for a core); negative when the kernel does not say.
    double waitMs = -1;
    DispatchLabel top;
    double topWallMs = 0, topCpuMs = 0;
    DispatchLabel inner;
    double innerWallMs = 0;
    /// The dispatches directly inside the top-level ones (e.g. each widget's Paint of a window
    /// update), summed by receiver class and event type: the largest kParts of them.
    struct Part {
      DispatchLabel label;
      double wallMs = 0, cpuMs = 0;
      int count = 0;
    };
    static constexpr std::size_t kParts = 6;
    std::array<Part, kParts> parts{};
  };
  /// Gaps longer than kReportMs (the first kMaxReports of them).
  const std::vector<Stall>& longStalls() const { return long_; }
  /// The longest gap since reset, however short, with what ran in it (wallMs 0 before the
  /// first tick).
  const Stall& longest() const { return longest_; }
  /// Every gap's stall (wall ms beyond the period) and CPU ms since reset, in order.
  const std::vector<float>& gapsMs() const { return gaps_; }
  const std::vector<float>& gapsCpuMs() const { return gapsCpu_; }
  /// Every gap's time waiting for a core, ms (empty when the kernel gives no schedstat).
  const std::vector<float>& gapsWaitMs() const { return gapsWait_; }
  double maxStallMs() const { return maxStallMs_; }
  /// The largest GUI-thread CPU time in any one gap.
  double maxBusyMs() const { return maxBusyMs_; }
  /// Gaps over kReportMs (all of them, not only the reported ones).
  std::size_t longCount() const { return longCount_; }
  double meanTickMs() const { return ticks_ > 0 ? totalMs_ / static_cast<double>(ticks_) : 0; }

  /// Called by ProfilingApplication around every dispatch (any thread; only the monitor's own
  /// thread's dispatches are recorded).
  static void enter(QObject* receiver, QEvent* event);
  static void leave();

 private:
  void onTick();
  void startGap();
  QTimer timer_;
  QElapsedTimer clock_;
  qint64 lastNs_ = -1;
  std::int64_t lastCpuNs_ = -1;
  std::int64_t lastWaitNs_ = -1;
  int schedstatFd_ = -1;  ///< /proc/thread-self/schedstat of the GUI thread, or -1
  qint64 resetNs_ = 0;
  double maxStallMs_ = 0, maxBusyMs_ = 0, totalMs_ = 0;
  long ticks_ = 0;
  std::size_t longCount_ = 0;
  std::vector<Stall> long_;
  Stall longest_;
  std::vector<float> gaps_, gapsCpu_, gapsWait_;
  /// Dispatches of the gap in progress.
  struct Frame {
    DispatchLabel label;
    qint64 startNs = 0;
    std::int64_t startCpuNs = 0;
  };
  void addPart(const DispatchLabel& label, double wallMs, double cpuMs);
  std::vector<Frame> stack_;
  Stall current_;
};

/// A QApplication whose notify() tells the active StallMonitor (if any) what it dispatches.
class ProfilingApplication : public QApplication {
 public:
  using QApplication::QApplication;
  bool notify(QObject* receiver, QEvent* event) override;
};

/// p-th percentile (0…100) of `v` (nearest rank); 0 when empty.
double percentile(std::vector<float> v, double p);

}  // namespace pats::operator_app
