#include "pats/ui/queued_wakeup.hpp"

#include <QMetaObject>
#include <QObject>
#include <atomic>
#include <mutex>
#include <utility>

namespace pats::ui {

struct QueuedWakeup::Shared {
  std::mutex mutex;
  QObject* target = nullptr;  ///< nullptr once disarmed; guarded by mutex
  std::function<void()> onGuiThread;
  std::atomic<bool> pending{false};
};

QueuedWakeup::QueuedWakeup(QObject* target, std::function<void()> onGuiThread)
    : shared_(std::make_shared<Shared>()) {
  shared_->target = target;
  shared_->onGuiThread = std::move(onGuiThread);
}

QueuedWakeup::~QueuedWakeup() { disarm(); }

void QueuedWakeup::disarm() {
  std::lock_guard<std::mutex> lock(shared_->mutex);
  shared_->target = nullptr;
}

std::function<void()> QueuedWakeup::callback() const {
  std::weak_ptr<Shared> weak = shared_;
  return [weak] {
    const auto shared = weak.lock();
    if (!shared || shared->pending.exchange(true)) return;
    // Posting under the lock: disarm() cannot complete (and the target die) meanwhile.
    std::lock_guard<std::mutex> lock(shared->mutex);
    if (shared->target == nullptr) return;
    QMetaObject::invokeMethod(
        shared->target,
        [weak] {
          const auto s = weak.lock();
          if (!s) return;
          s->pending = false;
          s->onGuiThread();
        },
        Qt::QueuedConnection);
  };
}

}  // namespace pats::ui
