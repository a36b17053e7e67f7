#include "stall_monitor.hpp"

#include <QEvent>
#include <QMetaEnum>
#include <QThread>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <ctime>
#include <cstdlib>

#include <fcntl.h>
#include <unistd.h>

namespace pats::operator_app {

namespace {

std::atomic<StallMonitor*> g_active{nullptr};

std::int64_t threadCpuNs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

/// The thread's total time runnable but waiting for a core, ns (field 2 of its schedstat:
/// run_delay); -1 when unreadable. pread at 0 makes the kernel regenerate the line.
std::int64_t runQueueWaitNs(int fd) {
  if (fd < 0) return -1;
  char buf[96];
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return -1;
  buf[n] = '\0';
  char* end = nullptr;
  std::strtoll(buf, &end, 10);  // field 1: time on a CPU
  if (end == buf) return -1;
  char* end2 = nullptr;
  const long long wait = std::strtoll(end, &end2, 10);
  return end2 == end ? -1 : wait;
}

}  // namespace

std::string DispatchLabel::text() const {
  if (receiverClass == nullptr) return "(no dispatch: waiting in the event loop)";
  std::string s = receiverClass;
  if (ownerClass != nullptr) s += std::string(" of ") + ownerClass;
  const char* type = QMetaEnum::fromType<QEvent::Type>().valueToKey(eventType);
  s += " / ";
  s += type != nullptr ? type : std::to_string(eventType);
  return s;
}

StallMonitor::StallMonitor(QObject* parent) : QObject(parent) {
  timer_.setTimerType(Qt::PreciseTimer);
  timer_.setInterval(kTickMs);
  connect(&timer_, &QTimer::timeout, this, &StallMonitor::onTick);
  schedstatFd_ = ::open("/proc/thread-self/schedstat", O_RDONLY | O_CLOEXEC);
  if (runQueueWaitNs(schedstatFd_) < 0 && schedstatFd_ >= 0) {
    ::close(schedstatFd_);
    schedstatFd_ = -1;
  }
  clock_.start();
  timer_.start();
  g_active = this;
}

StallMonitor::~StallMonitor() {
  StallMonitor* self = this;
  g_active.compare_exchange_strong(self, nullptr);
  if (schedstatFd_ >= 0) ::close(schedstatFd_);
}

void StallMonitor::reset() {
  skipCurrentGap();
  maxBusyMs_ = maxStallMs_ = totalMs_ = 0;
  ticks_ = 0;
  longCount_ = 0;
  long_.clear();
  longest_ = Stall{};
  gaps_.clear();
  gapsCpu_.clear();
  gapsWait_.clear();
  resetNs_ = clock_.nsecsElapsed();
}

void StallMonitor::skipCurrentGap() {
  lastNs_ = -1;
  lastCpuNs_ = -1;
  lastWaitNs_ = -1;
}

void StallMonitor::startGap() {
  current_ = Stall{};
  // Dispatches still running (the tick's own, or an outer one the tick is nested in) restart
  // their clocks: their time so far belongs to the gap just closed.
  const qint64 now = clock_.nsecsElapsed();
  const std::int64_t cpu = threadCpuNs();
  for (Frame& f : stack_) {
    f.startNs = now;
    f.startCpuNs = cpu;
  }
}

void StallMonitor::onTick() {
  const qint64 now = clock_.nsecsElapsed();
  const std::int64_t cpu = threadCpuNs();
  const std::int64_t wait = runQueueWaitNs(schedstatFd_);
  if (lastNs_ >= 0 && lastCpuNs_ >= 0) {
    const double gapMs = static_cast<double>(now - lastNs_) * 1e-6;
    const double stall = std::max(0.0, gapMs - kTickMs);
    const double busy = static_cast<double>(cpu - lastCpuNs_) * 1e-6;
    const double waited = wait >= 0 && lastWaitNs_ >= 0 ? static_cast<double>(wait - lastWaitNs_) * 1e-6 : -1.0;
    maxStallMs_ = std::max(maxStallMs_, stall);
    maxBusyMs_ = std::max(maxBusyMs_, busy);
    gaps_.push_back(static_cast<float>(stall));
    gapsCpu_.push_back(static_cast<float>(busy));
    if (waited >= 0) gapsWait_.push_back(static_cast<float>(waited));
    const bool reported = stall > kReportMs && long_.size() < kMaxReports;
    if (stall > kReportMs) ++longCount_;
    if (reported || stall > longest_.wallMs) {
      Stall s = current_;
      s.atMs = static_cast<double>(now - resetNs_) * 1e-6;
      timespec mono{};
      clock_gettime(CLOCK_MONOTONIC, &mono);
      s.monotonicS = static_cast<double>(mono.tv_sec) + static_cast<double>(mono.tv_nsec) * 1e-9;
      s.wallMs = stall;
      s.busyMs = busy;
      s.waitMs = waited;
      if (reported) long_.push_back(s);
      if (stall > longest_.wallMs) longest_ = s;
    }
    totalMs_ += gapMs;
    ++ticks_;
  }
  lastNs_ = now;
  lastCpuNs_ = cpu;
  lastWaitNs_ = wait;
  startGap();
}

void StallMonitor::enter(QObject* receiver, QEvent* event) {
  StallMonitor* m = g_active;
  // notify() runs on every thread with an event loop (the 3D view's render thread, pools):
  // only the GUI thread's dispatches are the monitor's.
  if (m == nullptr || QThread::currentThread() != m->thread()) return;
  Frame f;
  const QMetaObject* meta = receiver != nullptr ? receiver->metaObject() : nullptr;
  f.label.receiverClass = meta != nullptr ? meta->className() : "?";
  if (receiver != nullptr && receiver->parent() != nullptr)
    f.label.ownerClass = receiver->parent()->metaObject()->className();
  f.label.eventType = static_cast<int>(event->type());
  f.startNs = m->clock_.nsecsElapsed();
  f.startCpuNs = threadCpuNs();
  m->stack_.push_back(f);
}

void StallMonitor::leave() {
  StallMonitor* m = g_active;
  if (m == nullptr || QThread::currentThread() != m->thread() || m->stack_.empty()) return;
  const Frame f = m->stack_.back();
  m->stack_.pop_back();
  const double wall = static_cast<double>(m->clock_.nsecsElapsed() - f.startNs) * 1e-6;
  if (m->stack_.size() == 1) {
    m->addPart(f.label, wall, static_cast<double>(threadCpuNs() - f.startCpuNs) * 1e-6);
  }
  if (m->stack_.empty()) {
    if (wall > m->current_.topWallMs) {
      m->current_.top = f.label;
      m->current_.topWallMs = wall;
      m->current_.topCpuMs = static_cast<double>(threadCpuNs() - f.startCpuNs) * 1e-6;
    }
  } else if (wall > m->current_.innerWallMs) {
    m->current_.inner = f.label;
    m->current_.innerWallMs = wall;
  }
}

void StallMonitor::addPart(const DispatchLabel& label, double wallMs, double cpuMs) {
  auto& parts = current_.parts;
  Stall::Part* slot = nullptr;
  for (Stall::Part& p : parts) {
    if (p.count > 0 && p.label.receiverClass == label.receiverClass &&
        p.label.ownerClass == label.ownerClass && p.label.eventType == label.eventType) {
      slot = &p;
      break;
    }
  }
  if (slot == nullptr) {
    // A free slot, else the smallest one if this part is larger (static strings: no allocation).
    slot = &*std::min_element(parts.begin(), parts.end(),
                              [](const Stall::Part& a, const Stall::Part& b) { return a.wallMs < b.wallMs; });
    if (slot->count > 0 && slot->wallMs >= wallMs) return;
    *slot = Stall::Part{label, 0, 0, 0};
  }
  slot->wallMs += wallMs;
  slot->cpuMs += cpuMs;
  ++slot->count;
}

bool ProfilingApplication::notify(QObject* receiver, QEvent* event) {
  StallMonitor::enter(receiver, event);
  struct Leave {
    ~Leave() { StallMonitor::leave(); }
  } leave;
  return QApplication::notify(receiver, event);
}

double percentile(std::vector<float> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double rank = std::ceil(p / 100.0 * static_cast<double>(v.size()));
  const auto i = static_cast<std::size_t>(std::clamp(rank, 1.0, static_cast<double>(v.size())));
  return v[i - 1];
}

}  // namespace pats::operator_app
