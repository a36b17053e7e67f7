#pragma once
/// \file
/// \brief Every operator action as a QAction with an icon, a keyboard shortcut and a tooltip,
/// enabled and checked according to the controller's state (the undo / redo tooltips say what
/// they will revert). Buttons and the help overlay are built from these. GUI thread only.

#include <QObject>
#include <vector>

class QAction;
class QWidget;

namespace pats::ui {

class OperatorController;

class OperatorActions : public QObject {
  Q_OBJECT

 public:
  /// Actions live on `window` (their shortcuts work anywhere in it); both are borrowed.
  OperatorActions(OperatorController& controller, QWidget& window);

  QAction* select = nullptr;
  QAction* add = nullptr;
  QAction* subtract = nullptr;
  QAction* graspPoint = nullptr;
  QAction* up = nullptr;
  QAction* down = nullptr;
  QAction* remove = nullptr;
  QAction* undo = nullptr;
  QAction* redo = nullptr;
  QAction* reset = nullptr;
  QAction* confirm = nullptr;
  QAction* back = nullptr;
  QAction* republish = nullptr;
  QAction* stop = nullptr;
  /// Releases the robot's latch after a STOP or a lost station (Ctrl+R); enabled only while
  /// the workflow offers it (Workflow::resumeOffered), never implied by Confirm.
  QAction* resume = nullptr;
  QAction* help = nullptr;
  QAction* fitView = nullptr;
  QAction* zoomIn = nullptr;
  QAction* zoomOut = nullptr;
  QAction* resetCloudView = nullptr;
  /// Taps the scene view at its keyboard cursor (MainWindow connects it).
  QAction* tapCursor = nullptr;

  /// All of them, in the order the help overlay lists them.
  std::vector<QAction*> all() const;
  /// Re-reads the controller (enabled, checked, tooltips); connected to its changed().
  void refresh();

 private:
  QAction* make(const char* icon, const QString& text, const QString& tip,
                const QList<QKeySequence>& keys);
  OperatorController& controller_;
  QWidget& window_;
};


}  // namespace pats::ui
