#include "pats/ui/test/widget_capture.hpp"

#include <QApplication>
#include <QElapsedTimer>
#include <QTest>
#include <QWidget>

namespace pats::ui::test {

bool showExposed(QWidget& widget, QSize size, int timeoutMs) {
  widget.resize(size);
  widget.show();
  widget.raise();
  const bool exposed = QTest::qWaitForWindowExposed(&widget, timeoutMs);
  settle();
  return exposed;
}

void settle(int ms) {
  QElapsedTimer timer;
  timer.start();
  do {
    QApplication::processEvents(QEventLoop::AllEvents, 10);
    QApplication::sendPostedEvents();
  } while (timer.elapsed() < ms);
}

bool waitUntil(const std::function<bool()>& done, int timeoutMs) {
  QElapsedTimer timer;
  timer.start();
  while (!done()) {
    if (timer.elapsed() >= timeoutMs) return done();
    QApplication::processEvents(QEventLoop::AllEvents, 10);
    QApplication::sendPostedEvents();
  }
  return true;
}

QImage capture(QWidget& widget) {
  settle(0);
  QImage image = widget.grab().toImage().convertToFormat(QImage::Format_RGB32);
  return image.convertToFormat(QImage::Format_ARGB32);
}

}  // namespace pats::ui::test
