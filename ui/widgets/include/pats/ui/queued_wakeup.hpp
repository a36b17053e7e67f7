#pragma once
/// \file
/// \brief Hands "something arrived" from transport threads to the GUI thread: a callback any
/// thread may call, which posts one queued invocation of `onGuiThread` to `target`'s thread and
/// coalesces further calls until that invocation has run.

#include <functional>
#include <memory>

class QObject;

namespace pats::ui {

class QueuedWakeup {
 public:
  /// `target` (borrowed) lives on the GUI thread and must outlive this object; `onGuiThread`
  /// runs on target's thread.
  QueuedWakeup(QObject* target, std::function<void()> onGuiThread);
  /// Disarms: callbacks still held by transports do nothing afterwards.
  ~QueuedWakeup();
  QueuedWakeup(const QueuedWakeup&) = delete;
  QueuedWakeup& operator=(const QueuedWakeup&) = delete;

  /// The thread-safe callback to give to a transport (RobotLink::setWakeup and the like).
  /// It may outlive this object safely.
  std::function<void()> callback() const;
  /// Stops posting (idempotent, thread-safe, waits for a callback that is posting right now).
  void disarm();

 private:
  struct Shared;
  std::shared_ptr<Shared> shared_;
};

}  // namespace pats::ui
