#pragma once
/// \file
/// \brief The help overlay: a card over the whole window listing every action with its keyboard
/// shortcut and what it does. Tap anywhere or press a key to close. GUI thread only.

#include <QWidget>

namespace pats::ui {

class OperatorActions;

class HelpOverlay : public QWidget {
  Q_OBJECT

 public:
  /// Covers `parent` (which must exist); `actions` is borrowed.
  HelpOverlay(const OperatorActions& actions, QWidget& parent);
  /// Shows it over the whole parent, or hides it.
  void toggle();

 protected:
  bool event(QEvent* e) override;
  bool eventFilter(QObject* watched, QEvent* e) override;
  void paintEvent(QPaintEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;

 private:
  const OperatorActions& actions_;
};

}  // namespace pats::ui
