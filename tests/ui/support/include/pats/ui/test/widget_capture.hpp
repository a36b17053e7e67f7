#pragma once
/// \file
/// \brief Showing and capturing widgets in UI tests. GUI thread only; needs a QApplication
/// (the UI test main creates one).

#include <functional>

#include <QImage>
#include <QSize>

class QWidget;

namespace pats::ui::test {

/// Resizes `widget` to `size` (logical pixels), shows it as a top-level window and waits until
/// it is exposed and its pending events (layouts, paints) are processed. False when the window
/// was not exposed within `timeoutMs`.
bool showExposed(QWidget& widget, QSize size, int timeoutMs = 5000);

/// Processes pending events for `ms` milliseconds (timers, queued signals, repaints).
void settle(int ms = 50);

/// How long a test waits for a condition before it fails: generous, since a loaded machine can
/// be slow by seconds, and a passing test returns as soon as the condition holds.
inline constexpr int kWaitTimeoutMs = 30'000;

/// Processes events until `done()` holds or `timeoutMs` passed; returns done(). Tests wait for
/// a condition this way, never for a fixed time.
bool waitUntil(const std::function<bool()>& done, int timeoutMs = kWaitTimeoutMs);

/// The widget as drawn on screen, QOpenGLWidget children included, as ARGB32 with alpha forced
/// to opaque (the golden format). Processes pending events first.
QImage capture(QWidget& widget);

}  // namespace pats::ui::test
