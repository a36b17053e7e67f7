#pragma once
/// \file
/// \brief The status strip, two rows of a fixed height: link health (a crashed child process
/// with a Restart button, the simulated-robot badge, rate and last-seen age per topic with stale
/// topics greyed out, the command round trip) above the task row (the state chip, one word or
/// phrase from StationStatus, and the executor's message word-wrapped over two lines, shown
/// whole, never elided). The strip never resizes the window. GUI thread only.

#include <QFrame>
#include <QString>
#include <vector>

#include "pats/ui/station_status.hpp"

class QHBoxLayout;
class QLabel;
class QToolButton;

namespace pats::ui {

class OperatorController;

class StatusStrip : public QFrame {
  Q_OBJECT

 public:
  explicit StatusStrip(OperatorController& controller, QWidget* parent = nullptr);

  /// The state chip's text for `status` ("AWAITING CONFIRMATION", "APPROACHING", "LINK LOST ·
  /// reconnecting…"): one thing, no word twice.
  static QString stateText(const StationStatus& status);

  /// The state chip as shown (for tests).
  QString executorText() const;
  /// The label with the executor's message (for tests: its text is the whole message).
  const QLabel& messageLabel() const { return *message_; }

 signals:
  /// The operator asked to restart the child process `name`.
  void restartRequested(const QString& name);

 private:
  void refresh();

  OperatorController& controller_;
  QLabel* executor_ = nullptr;
  QLabel* message_ = nullptr;
  QHBoxLayout* topics_ = nullptr;
  std::vector<QLabel*> chips_;
  QLabel* roundTrip_ = nullptr;
  QLabel* simBadge_ = nullptr;
  QLabel* problem_ = nullptr;
  QToolButton* restart_ = nullptr;
  QString restartName_;
};

}  // namespace pats::ui
