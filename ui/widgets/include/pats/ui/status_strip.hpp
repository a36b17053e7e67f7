#pragma once
/// \file
/// \brief The status strip: executor state and message, link health per topic (rate and
/// last-seen age; stale topics greyed out; "reconnecting" while the executor is silent), the
/// command round trip, a simulated-robot badge, and any crashed child process with a Restart
/// button. GUI thread only.

#include <QFrame>
#include <vector>
#include <QString>

class QHBoxLayout;
class QLabel;
class QToolButton;

namespace pats::ui {

class OperatorController;
class ElidedLabel;

class StatusStrip : public QFrame {
  Q_OBJECT

 public:
  explicit StatusStrip(OperatorController& controller, QWidget* parent = nullptr);

  /// The executor's part of the strip as shown (for tests).
  QString executorText() const;
  /// The executor's message as drawn: ending in "…" where the strip has no room for all of it
  /// (the whole message is then its tooltip).
  QString messageShown() const;
  QString messageToolTip() const;

 signals:
  /// The operator asked to restart the child process `name`.
  void restartRequested(const QString& name);

 private:
  void refresh();

  OperatorController& controller_;
  QLabel* executor_ = nullptr;
  ElidedLabel* message_ = nullptr;
  QHBoxLayout* topics_ = nullptr;
  std::vector<QLabel*> chips_;
  QLabel* roundTrip_ = nullptr;
  QLabel* simBadge_ = nullptr;
  QLabel* problem_ = nullptr;
  QToolButton* restart_ = nullptr;
  QString restartName_;
};

}  // namespace pats::ui
