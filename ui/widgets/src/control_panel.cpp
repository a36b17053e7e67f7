#include "pats/ui/control_panel.hpp"

#include <QAction>
#include <QGridLayout>
#include <QLabel>
#include <QToolButton>
#include <QVBoxLayout>
#include <cmath>

#include "enter_activation.hpp"
#include "pats/ui/operator_actions.hpp"
#include "pats/ui/operator_controller.hpp"

namespace pats::ui {

using session::WorkflowState;

namespace {

QLabel* sectionTitle(const QString& text) {
  auto* l = new QLabel(text);
  l->setObjectName("sectionTitle");
  return l;
}

constexpr int kInfoHeight = 74;  ///< two lines of plan, two of reason, under the robot buttons
constexpr int kTwoLines = 34;

QString seconds(double s) { return ControlPanel::tr("%1 s").arg(s, 0, 'f', s < 10 ? 2 : 1); }

}  // namespace

QToolButton* ControlPanel::button(QAction* action, const char* objectName) {
  auto* b = new QToolButton;
  b->setDefaultAction(action);
  b->setToolButtonStyle(Qt::ToolButtonTextUnderIcon);
  b->setIconSize(QSize(26, 26));
  // A tab stop with the focus ring; Enter clicks it. Its description is the action's tooltip,
  // which says what undo / redo would revert.
  detail::EnterActivation::install(*b);
  b->setAccessibleName(action->text());
  b->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
  if (objectName != nullptr) b->setObjectName(objectName);
  buttons_.push_back(b);
  return b;
}

ControlPanel::ControlPanel(OperatorController& controller, OperatorActions& actions,
                           QWidget* parent)
    : QFrame(parent), controller_(controller), actions_(actions) {
  setObjectName("panel");
  setAccessibleName(tr("Controls"));
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(12, 12, 12, 12);
  // Tight enough that the panel leaves the window its pinned 800 px height under the two-row
  // status strip.
  layout->setSpacing(6);

  // STOP and, beside it, Resume: the way out of the latch a STOP leaves, as deliberate and as
  // easy to find.
  auto* stopRow = new QHBoxLayout;
  stopRow->setSpacing(6);
  auto* stop = button(actions.stop, "stopButton");
  stop->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  stop->setIconSize(QSize(40, 40));
  auto* resume = button(actions.resume, "resumeButton");
  stopRow->addWidget(stop, 2);
  stopRow->addWidget(resume, 1);
  layout->addLayout(stopRow);

  auto grid = [&](const QString& title, std::initializer_list<QAction*> list) {
    layout->addWidget(sectionTitle(title));
    auto* g = new QGridLayout;
    g->setSpacing(6);
    int i = 0;
    for (QAction* a : list) {
      g->addWidget(button(a), i / 4, i % 4);
      ++i;
    }
    layout->addLayout(g);
  };
  grid(tr("TAP DOES"), {actions.select, actions.add, actions.subtract, actions.graspPoint});
  grid(tr("SELECTION"), {actions.up, actions.down, actions.remove, actions.reset, actions.undo,
                     actions.redo});

  layout->addWidget(sectionTitle(tr("ROBOT")));
  auto* robot = new QGridLayout;
  robot->setSpacing(6);
  robot->addWidget(button(actions.confirm, "confirmButton"), 0, 0, 1, 4);
  robot->addWidget(button(actions.republish), 1, 0, 1, 2);
  robot->addWidget(button(actions.back), 1, 2);
  robot->addWidget(button(actions.help), 1, 3);
  buttonFor(actions.confirm)->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  plan_ = new QLabel;
  plan_->setObjectName("planInfo");
  plan_->setWordWrap(true);
  plan_->setAccessibleDescription(tr("Planning time and the proposal"));
  reason_ = new QLabel;
  reason_->setObjectName("reason");
  reason_->setWordWrap(true);
  reason_->setAccessibleDescription(tr("Why the robot refused or failed"));
  message_ = new QLabel;
  message_->setObjectName("hint");
  message_->setWordWrap(true);
  message_->setAccessibleDescription(tr("The last warning"));
  // Under Confirm, as operators ask: planning time and the failure reason. A fixed area, so
  // the panel (and the window) keeps its size whatever the text.
  auto* info = new QWidget;
  info->setObjectName("robotInfo");
  info->setFixedHeight(kInfoHeight);
  auto* infoLayout = new QVBoxLayout(info);
  infoLayout->setContentsMargins(2, 0, 2, 0);
  infoLayout->setSpacing(2);
  infoLayout->addWidget(plan_);
  infoLayout->addWidget(reason_);
  infoLayout->addWidget(message_);
  infoLayout->addStretch(1);
  for (QLabel* l : {plan_, reason_, message_}) {
    l->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
    l->setFixedHeight(kTwoLines);
    l->setAlignment(Qt::AlignLeft | Qt::AlignTop);
  }
  layout->addLayout(robot);
  layout->addWidget(info);
  layout->addStretch(1);

  connect(&controller_, &OperatorController::changed, this, &ControlPanel::refresh);
  refresh();
}

QToolButton* ControlPanel::buttonFor(const QAction* action) const {
  for (auto* b : buttons_)
    if (b->defaultAction() == action) return b;
  return nullptr;
}

QString ControlPanel::planText() const { return plan_->text(); }
QString ControlPanel::reasonText() const { return reason_->text(); }

void ControlPanel::refresh() {
  const auto& wf = controller_.workflow();
  const WorkflowState s = wf.state();
  QString plan, reason;
  if (const auto waiting = controller_.awaitingSeconds()) {
    plan = tr("Planning… %1").arg(seconds(*waiting));
  } else if (wf.proposal() && (s == WorkflowState::kGraspProposalShown ||
                               s == WorkflowState::kGraspRejected ||
                               s == WorkflowState::kPlaceProposalShown ||
                               s == WorkflowState::kPlaceRejected)) {
    const auto& p = *wf.proposal();
    plan = tr("Planned in %1").arg(seconds(p.planningTime));
    if (p.feasible && p.kind == session::RequestKind::kGrasp)
      plan += tr(" · %1 grasp · opening %2 mm")
                  .arg(p.graspType == session::GraspType::kSide ? tr("side") : tr("top"))
                  .arg(static_cast<int>(std::lround(p.gripperWidth * 1000)));
    if (p.feasible && p.approachLength > 0)
      plan += tr(" · approach %1 cm").arg(p.approachLength * 100, 0, 'f', 0);
  }
  if (s == WorkflowState::kGraspRejected || s == WorkflowState::kPlaceRejected ||
      s == WorkflowState::kFailed || s == WorkflowState::kStopped)
    reason = QString::fromStdString(wf.reason());
  plan_->setText(plan);
  plan_->setVisible(!plan.isEmpty());
  reason_->setText(reason);
  reason_->setVisible(!reason.isEmpty());
  const QString message =
      controller_.lastMessageIsWarning() && controller_.lastMessage() != reason
          ? controller_.lastMessage()
          : QString();
  message_->setText(message);
  message_->setVisible(!message.isEmpty());
}

}  // namespace pats::ui
