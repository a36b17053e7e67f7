#pragma once
/// \file
/// \brief The execution phase strip: Planning → Approaching → Grasping → Lifting → Holding for a
/// pick, Planning → Placing → Releasing → Retreating → Done for a place; the current phase with
/// its progress, the elapsed time of the execution and of the phase. GUI thread only.

#include <QWidget>

namespace pats::ui {

class OperatorController;

class PhaseStrip : public QWidget {
  Q_OBJECT

 public:
  explicit PhaseStrip(OperatorController& controller, QWidget* parent = nullptr);
  QSize sizeHint() const override { return {1000, 64}; }
  QSize minimumSizeHint() const override { return {400, 64}; }

 protected:
  void paintEvent(QPaintEvent* e) override;

 private:
  OperatorController& controller_;
};

}  // namespace pats::ui
