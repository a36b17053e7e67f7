#pragma once
/// \file
/// \brief The help overlay: a card over the whole window listing every action with its keyboard
/// shortcut and what it does, and the station's identity (its station id, for an integrator
/// matching the executor's audit log). Tap anywhere or press a key to close. GUI thread only.

#include <QString>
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
  /// The identity line at the card's foot ("Station 3f2a09c1d4e5b677 · …"); empty: none.
  void setStationInfo(const QString& text);
  const QString& stationInfo() const { return stationInfo_; }

 protected:
  bool event(QEvent* e) override;
  bool eventFilter(QObject* watched, QEvent* e) override;
  void paintEvent(QPaintEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;

 private:
  const OperatorActions& actions_;
  QString stationInfo_;
};

}  // namespace pats::ui
