#include "pats/ui/operator_actions.hpp"

#include <QAction>
#include <QActionGroup>
#include <QWidget>

#include "pats/ui/operator_controller.hpp"
#include "pats/ui/station_status.hpp"
#include "pats/ui/theme.hpp"

namespace pats::ui {

using session::WorkflowState;

namespace {

bool graspRequestStates(WorkflowState s) {
  return s == WorkflowState::kGraspPointChosen || s == WorkflowState::kAwaitingGraspProposal ||
         s == WorkflowState::kGraspProposalShown || s == WorkflowState::kGraspRejected;
}

bool placeRequestStates(WorkflowState s) {
  return s == WorkflowState::kPlacePointChosen || s == WorkflowState::kAwaitingPlaceProposal ||
         s == WorkflowState::kPlaceProposalShown || s == WorkflowState::kPlaceRejected;
}

}  // namespace

QAction* OperatorActions::make(const char* icon, const QString& text, const QString& tip,
                               const QList<QKeySequence>& keys) {
  auto* a = new QAction(themeIcon(icon), text, &window_);
  a->setShortcuts(keys);
  a->setShortcutContext(Qt::WindowShortcut);
  a->setProperty("baseToolTip", tip);
  window_.addAction(a);
  return a;
}

OperatorActions::OperatorActions(OperatorController& controller, QWidget& window)
    : QObject(&window), controller_(controller), window_(window) {
  select = make("select", tr("Select"), tr("Tap selects the most salient segment"), {Qt::Key_S});
  add = make("add", tr("Add"), tr("Tap adds a part to the selection"), {Qt::Key_A});
  subtract = make("subtract", tr("Subtract"), tr("Tap removes a part from the selection"), {Qt::Key_X});
  graspPoint = make("grasp", tr("Grasp"), tr("Tap the grasp point: the robot proposes a grasp"), {Qt::Key_G});
  for (QAction* a : {select, add, subtract, graspPoint}) a->setCheckable(true);
  auto* tools = new QActionGroup(this);
  tools->setExclusive(true);
  for (QAction* a : {select, add, subtract, graspPoint}) tools->addAction(a);
  up = make("up", tr("Up"), tr("Coarser: the segment's parent in the tree"),
            {Qt::Key_PageUp, Qt::Key_Up});
  down = make("down", tr("Down"), tr("Finer: the child that holds the tap"),
              {Qt::Key_PageDown, Qt::Key_Down});
  remove = make("delete", tr("Delete"), tr("Remove the active segment"),
                {Qt::Key_Delete, Qt::Key_Backspace});
  undo = make("undo", tr("Undo"), tr("Undo the last edit"), {QKeySequence::Undo});
  redo = make("redo", tr("Redo"), tr("Redo the undone edit"), {QKeySequence(Qt::CTRL | Qt::Key_Y),
                                       QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z)});
  reset = make("reset", tr("Reset"), tr("Clear the selection (undoable)"), {Qt::Key_R});
  confirm = make("confirm", tr("Confirm"), tr("Execute the proposal shown"),
                 {Qt::Key_Return, Qt::Key_Enter});
  back = make("back", tr("Back"), tr("One step back (cancels a pending request)"), {Qt::Key_Escape});
  republish = make("republish", tr("Republish"), tr("Send the selection / target again"),
                   {Qt::Key_P});
  stop = make("stop", tr("STOP"), tr("Stop the robot at once"), {Qt::Key_Space, Qt::Key_Pause});
  resume = make("resume", tr("Resume"), tr("Release the stopped robot"),
                {QKeySequence(Qt::CTRL | Qt::Key_R)});
  help = make("help", tr("Help"), tr("Keyboard shortcuts"), {Qt::Key_F1, Qt::Key_H, Qt::Key_Question});
  fitView = make("fit", tr("Fit"), tr("Show the whole image"), {Qt::Key_0, Qt::Key_F});
  zoomIn = make("fit", tr("Zoom in"), tr("Zoom into the image"), {Qt::Key_Plus, Qt::Key_Equal});
  zoomOut = make("fit", tr("Zoom out"), tr("Zoom out of the image"), {Qt::Key_Minus});
  resetCloudView = make("fit", tr("3D view"), tr("Reset the 3D view"), {Qt::Key_V});
  tapCursor = make("select", tr("Tap at cursor"),
                   tr("Tap the image at the keyboard cursor"), {Qt::Key_T});
  stop->setShortcutContext(Qt::ApplicationShortcut);

  connect(select, &QAction::triggered, this, [this] { controller_.setTool(Tool::kSelect); });
  connect(add, &QAction::triggered, this, [this] { controller_.setTool(Tool::kAdd); });
  connect(subtract, &QAction::triggered, this, [this] { controller_.setTool(Tool::kSubtract); });
  connect(graspPoint, &QAction::triggered, this, [this] { controller_.chooseAnotherGraspPoint(); });
  connect(up, &QAction::triggered, this, [this] { controller_.up(); });
  connect(down, &QAction::triggered, this, [this] { controller_.down(); });
  connect(remove, &QAction::triggered, this, [this] { controller_.removeActive(); });
  connect(undo, &QAction::triggered, this, [this] { controller_.undo(); });
  connect(redo, &QAction::triggered, this, [this] { controller_.redo(); });
  connect(reset, &QAction::triggered, this, [this] { controller_.resetSelection(); });
  connect(confirm, &QAction::triggered, this, [this] { controller_.confirm(); });
  connect(back, &QAction::triggered, this, [this] { controller_.back(); });
  connect(republish, &QAction::triggered, this, [this] { controller_.republish(); });
  connect(stop, &QAction::triggered, this, [this] { controller_.stop(); });
  connect(resume, &QAction::triggered, this, [this] { controller_.resume(); });
  connect(&controller_, &OperatorController::changed, this, &OperatorActions::refresh);
  refresh();
}

std::vector<QAction*> OperatorActions::all() const {
  return {select, add,  subtract, graspPoint, up,      down,           remove,
          undo,   redo, reset,    confirm,    back,    republish,      stop,
          resume, help, fitView,  zoomIn,     zoomOut, resetCloudView, tapCursor};
}

void OperatorActions::refresh() {
  const WorkflowState s = controller_.state();
  const auto* selection = controller_.workflow().selection();
  const bool editable = controller_.showsSnapshot() && selection != nullptr;
  const bool hasSelection = editable && !selection->empty();
  for (QAction* a : {select, add, subtract}) a->setEnabled(editable);
  graspPoint->setEnabled(hasSelection);
  select->setChecked(controller_.tool() == Tool::kSelect);
  add->setChecked(controller_.tool() == Tool::kAdd);
  subtract->setChecked(controller_.tool() == Tool::kSubtract);
  graspPoint->setChecked(controller_.tool() == Tool::kGraspPoint);
  // The parts, not the mask: a subtracted part may leave the mask empty and still be refined.
  const bool hasActive = editable && selection->activeIndex().has_value();
  up->setEnabled(hasActive);
  down->setEnabled(hasActive);
  remove->setEnabled(hasActive);
  reset->setEnabled(editable && !selection->parts().empty());
  undo->setEnabled(editable && selection->canUndo());
  redo->setEnabled(editable && selection->canRedo());
  confirm->setEnabled(controller_.stationStatus().confirmOffered);
  resume->setEnabled(controller_.workflow().resumeOffered());
  republish->setEnabled(graspRequestStates(s) || placeRequestStates(s));
  back->setEnabled(controller_.segmenting() ||
                   (s != WorkflowState::kLive && s != WorkflowState::kHolding));
  stop->setEnabled(true);

  auto tip = [](QAction* a, const QString& extra = {}) {
    QString text = a->property("baseToolTip").toString();
    if (!extra.isEmpty()) text += ": " + extra;
    if (!a->shortcut().isEmpty())
      text += "  [" + a->shortcut().toString(QKeySequence::NativeText) + "]";
    a->setToolTip(text);
  };
  for (QAction* a : all()) tip(a);
  if (editable) {
    if (const auto d = selection->undoDescription()) tip(undo, QString::fromStdString(*d));
    if (const auto d = selection->redoDescription()) tip(redo, QString::fromStdString(*d));
  }
}

}  // namespace pats::ui
