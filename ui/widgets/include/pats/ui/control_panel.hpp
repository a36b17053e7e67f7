#pragma once
/// \file
/// \brief The control panel: the big STOP (always visible, always enabled), the tools (select,
/// add, subtract, grasp point), scale up / down, delete, undo / redo, reset, and the robot
/// actions (confirm, republish, back) with the planning time and the failure reason right under
/// Confirm. Large touch targets; every button is an OperatorActions action. GUI thread only.

#include <QFrame>
#include <vector>

class QLabel;
class QToolButton;

namespace pats::ui {

class OperatorActions;
class OperatorController;

class ControlPanel : public QFrame {
  Q_OBJECT

 public:
  /// Both are borrowed and must outlive the panel.
  ControlPanel(OperatorController& controller, OperatorActions& actions,
               QWidget* parent = nullptr);

  /// The button of an action (for tests and the scripted demo); nullptr if it has none here.
  QToolButton* buttonFor(const QAction* action) const;
  /// Every button, from STOP down (the tab order).
  const std::vector<QToolButton*>& buttons() const { return buttons_; }
  /// Text under Confirm: planning time, or what is awaited.
  QString planText() const;
  /// The rejection / failure reason under Confirm (empty when none).
  QString reasonText() const;

 private:
  void refresh();
  QToolButton* button(QAction* action, const char* objectName = nullptr);

  OperatorController& controller_;
  OperatorActions& actions_;
  QLabel* plan_ = nullptr;
  QLabel* reason_ = nullptr;
  QLabel* message_ = nullptr;
  std::vector<QToolButton*> buttons_;
};

}  // namespace pats::ui
