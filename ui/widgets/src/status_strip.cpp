#include "pats/ui/status_strip.hpp"

#include <QHBoxLayout>
#include <QLabel>
#include <QToolButton>
#include <QVBoxLayout>

#include "enter_activation.hpp"
#include "pats/ui/operator_controller.hpp"
#include "pats/ui/theme.hpp"

namespace pats::ui {

namespace {

constexpr int kProblemMaxWidth = 320;  ///< px, the crashed-child chip (its text elided)
constexpr int kHealthRowHeight = 28;   ///< px, the chips and the Restart button
constexpr int kMessageLines = 2;       ///< the executor's message wraps onto this many lines
constexpr int kRowSpacing = 4;
constexpr int kMarginX = 10, kMarginY = 6;

QString chipStyle(const char* bg, const char* fg, const char* border) {
  return QString(
             "QLabel { background: %1; color: %2; border: 1px solid %3; border-radius: 8px; "
             "padding: 4px 7px; font-size: 12px; }")
      .arg(bg, fg, border);
}

/// The chip of a topic or the round trip in its normal state (live data).
QString normalChipStyle() { return chipStyle("#232F3E", "#C9D4E0", "#33414F"); }

QString ageText(double s) {
  if (s < 0) return StatusStrip::tr("never");
  if (s < 1) return StatusStrip::tr("%1 ms").arg(static_cast<int>(s * 1000));
  if (s < 120) return StatusStrip::tr("%1 s").arg(s, 0, 'f', 1);
  return StatusStrip::tr("%1 min").arg(static_cast<int>(s / 60));
}

/// Re-polishing a widget parses its style sheet: done only when the sheet really changes (the
/// strip refreshes four times a second).
void applySheet(QLabel* label, const QString& sheet) {
  if (label->styleSheet() != sheet) label->setStyleSheet(sheet);
}
void applyText(QLabel* label, const QString& text) {
  if (label->text() != text) label->setText(text);
}

/// Gives a chip at least the width `typical` needs in its style: a chip whose text changes four
/// times a second ("… 12 ms" → "… 134 ms") keeps its place while its text is no wider, so the
/// strip is not laid out again on every refresh.
void reserveWidthFor(QLabel* chip, const QString& typical) {
  const QString text = chip->text();
  chip->setText(typical);
  chip->ensurePolished();
  const int width = chip->sizeHint().width();
  chip->setText(text);
  if (chip->minimumWidth() != width) chip->setMinimumWidth(width);
}

/// A topic chip's text at its usual widest: a three-character rate ("100", "5.0") and a
/// three-digit age.
QString typicalTopicText(const std::string& name) {
  return QString::fromStdString(name) + " 100 Hz · 999 ms";
}

QString phaseText(session::Phase phase) {
  using session::Phase;
  switch (phase) {
    case Phase::kPlanning:
      return StatusStrip::tr("PLANNING");
    case Phase::kApproaching:
      return StatusStrip::tr("APPROACHING");
    case Phase::kGrasping:
      return StatusStrip::tr("GRASPING");
    case Phase::kLifting:
      return StatusStrip::tr("LIFTING");
    case Phase::kHolding:
      return StatusStrip::tr("HOLDING");
    case Phase::kPlacing:
      return StatusStrip::tr("PLACING");
    case Phase::kReleasing:
      return StatusStrip::tr("RELEASING");
    case Phase::kRetreating:
      return StatusStrip::tr("RETREATING");
    case Phase::kDone:
      return StatusStrip::tr("DONE");
    case Phase::kStopped:
      return StatusStrip::tr("STOPPED");
    case Phase::kFailed:
      return StatusStrip::tr("FAILED");
    case Phase::kIdle:
      break;
  }
  return StatusStrip::tr("MOVING");
}

/// The state chip's colours: amber asks for the operator, red is an alarm, blue is the robot
/// at work, green is ready or done.
QString stateStyle(StationActivity a) {
  switch (a) {
    case StationActivity::kStopUnacknowledged:
      return chipStyle("#B3171D", "#FFFFFF", "#FF6B6B");
    case StationActivity::kLinkLost:
    case StationActivity::kRejected:
    case StationActivity::kFailed:
    case StationActivity::kStopped:
    case StationActivity::kLatched:
      return chipStyle("#4A1C1C", "#FFB4B4", "#E5484D");
    case StationActivity::kBusyForAnotherStation:
    case StationActivity::kConnecting:
    case StationActivity::kAwaitingConfirmation:
      return chipStyle("#4A3A12", "#F5B83D", "#F5B83D");
    case StationActivity::kPlanning:
    case StationActivity::kMoving:
    case StationActivity::kHolding:
      return chipStyle("#16314D", "#8CC8FF", "#4EA8F7");
    case StationActivity::kReady:
    case StationActivity::kDone:
      break;
  }
  return chipStyle("#1F3A2B", "#3FD07A", "#2E7D4F");
}

}  // namespace

QString StatusStrip::stateText(const StationStatus& status) {
  switch (status.activity) {
    case StationActivity::kConnecting:
      return tr("CONNECTING…");
    case StationActivity::kLinkLost:
      return tr("LINK LOST · reconnecting…");
    case StationActivity::kReady:
      return tr("READY");
    case StationActivity::kPlanning:
      return tr("PLANNING");
    case StationActivity::kAwaitingConfirmation:
      return tr("AWAITING CONFIRMATION");
    case StationActivity::kRejected:
      return tr("REJECTED");
    case StationActivity::kMoving:
      return phaseText(status.phase);
    case StationActivity::kHolding:
      return tr("HOLDING");
    case StationActivity::kDone:
      return tr("DONE");
    case StationActivity::kFailed:
      return tr("FAILED");
    case StationActivity::kStopped:
      return tr("STOPPED");
    case StationActivity::kStopUnacknowledged:
      return tr("STOP NOT ACKNOWLEDGED");
    case StationActivity::kLatched:
      return tr("LATCHED · press Resume");
    case StationActivity::kBusyForAnotherStation:
      return tr("BUSY · another station");
  }
  return {};
}

StatusStrip::StatusStrip(OperatorController& controller, QWidget* parent)
    : QFrame(parent), controller_(controller) {
  setObjectName("panel");
  setAccessibleName(tr("Status"));
  setAccessibleDescription(tr("Robot state, the executor's message and the link health"));
  // The strip never widens the window: when its chips do not fit, the strip is cut at its
  // right end; the message wraps instead.
  setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  auto* rows = new QVBoxLayout(this);
  rows->setContentsMargins(kMarginX, kMarginY, kMarginX, kMarginY);
  rows->setSpacing(kRowSpacing);
  auto* health = new QHBoxLayout;
  health->setSpacing(6);
  auto* task = new QHBoxLayout;
  task->setSpacing(10);
  rows->addLayout(health);
  rows->addLayout(task);

  executor_ = new QLabel;
  executor_->setAccessibleDescription(tr("Robot state"));
  message_ = new QLabel;
  message_->setObjectName("executorMessage");
  message_->setAccessibleDescription(tr("Executor message"));
  message_->setWordWrap(true);
  message_->setAlignment(Qt::AlignLeft | Qt::AlignVCenter);
  message_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  message_->ensurePolished();
  message_->setFixedHeight(kMessageLines * message_->fontMetrics().lineSpacing() + 2);
  topics_ = new QHBoxLayout;
  topics_->setSpacing(6);
  roundTrip_ = new QLabel;
  roundTrip_->setAccessibleDescription(tr("Command round trip"));
  simBadge_ = new QLabel(tr("SIMULATED ROBOT"));
  simBadge_->setStyleSheet(chipStyle("#2A2147", "#C9B8FF", "#6B55C7"));
  simBadge_->setToolTip(tr("The embedded simulator (pats-sim), not a real robot"));
  problem_ = new QLabel;
  problem_->setStyleSheet(chipStyle("#4A1C1C", "#FFB4B4", "#E5484D"));
  problem_->setMaximumWidth(kProblemMaxWidth);
  problem_->setAccessibleDescription(tr("Crashed process"));
  restart_ = new QToolButton;
  restart_->setObjectName("restartButton");
  restart_->setText(tr("Restart"));
  restart_->setIcon(themeIcon("restart"));
  restart_->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  restart_->setFixedHeight(kHealthRowHeight);
  restart_->setAccessibleName(tr("Restart"));
  restart_->setToolTip(tr("Start the crashed process again"));
  detail::EnterActivation::install(*restart_);
  connect(restart_, &QToolButton::clicked, this, [this] {
    if (!restartName_.isEmpty()) emit restartRequested(restartName_);
  });
  health->addWidget(problem_);
  health->addWidget(restart_);
  health->addWidget(simBadge_);
  health->addLayout(topics_);
  health->addWidget(roundTrip_);
  health->addStretch(1);
  task->addWidget(executor_, 0, Qt::AlignVCenter);
  task->addWidget(message_, 1);
  setFixedHeight(2 * kMarginY + kHealthRowHeight + kRowSpacing + message_->height());
  connect(&controller_, &OperatorController::healthChanged, this, &StatusStrip::refresh);
  connect(&controller_, &OperatorController::changed, this, &StatusStrip::refresh);
  refresh();
}

QString StatusStrip::executorText() const { return executor_->text(); }

void StatusStrip::refresh() {
  const LinkHealth& h = controller_.linkHealth();
  const StationStatus station = controller_.stationStatus();
  applyText(executor_, stateText(station));
  applySheet(executor_, stateStyle(station.activity));
  QString message;
  using session::Hold;
  const bool alarm =
      station.hold.hold == Hold::kStopUnacknowledged || station.hold.hold == Hold::kLatched;
  if (station.hold.hold != Hold::kNone) {
    // The workflow's own line ("STOP not acknowledged", "Station lost — press Resume", …), then
    // what the executor says.
    message = QString::fromStdString(station.hold.text);
    if (const auto& status = controller_.workflow().robotStatus();
        status && !status->message.empty())
      message += " · " + QString::fromStdString(status->message);
  } else if (station.activity == StationActivity::kConnecting) {
    message = tr("Waiting for the robot's executor to answer");
  } else if (station.activity == StationActivity::kLinkLost) {
    message = tr("No status from the robot: commands wait until it is back");
  } else if (const auto& status = controller_.workflow().robotStatus()) {
    message = QString::fromStdString(status->message);
  }
  const std::string& beat = controller_.workflow().heartbeatFailure();
  if (!beat.empty()) message += tr(" · heartbeat failing: %1").arg(QString::fromStdString(beat));
  applyText(message_, message);
  applySheet(message_,
             alarm ? QStringLiteral("QLabel { color: #FF6B6B; font-weight: bold; }") : QString());
  // Topic chips: one per topic, kept; text and style change in place.
  while (chips_.size() > h.topics.size()) {
    delete chips_.back();
    chips_.pop_back();
  }
  while (chips_.size() < h.topics.size()) {
    auto* chip = new QLabel;
    topics_->addWidget(chip);
    chip->show();  // a child added to a visible parent stays hidden until shown
    chips_.push_back(chip);
  }
  for (std::size_t i = 0; i < h.topics.size(); ++i) {
    const auto& t = h.topics[i];
    QLabel* chip = chips_[i];
    if (chip->property("widthFor").toString() != QString::fromStdString(t.name)) {
      applySheet(chip, normalChipStyle());  // the padding it is measured in
      reserveWidthFor(chip, typicalTopicText(t.name));
      chip->setProperty("widthFor", QString::fromStdString(t.name));
    }
    applyText(chip, tr("%1 %2 Hz · %3")
                        .arg(QString::fromStdString(t.name))
                        .arg(t.rateHz, 0, 'f', t.rateHz < 10 ? 1 : 0)
                        .arg(ageText(t.ageSeconds)));
    applySheet(chip, t.stale ? chipStyle("#161C24", "#4E5A68", "#232C37") : normalChipStyle());
    const QString state = t.stale ? tr("stale: no recent data on this topic") : tr("receiving");
    if (chip->toolTip() != state) chip->setToolTip(state);
  }
  applyText(roundTrip_, h.roundTripMs ? tr("request→plan %1 ms").arg(*h.roundTripMs, 0, 'f', 0)
                                      : tr("request→plan –"));
  if (roundTrip_->toolTip().isEmpty())
    roundTrip_->setToolTip(
        tr("Time from sending the last request to the robot's answer (includes planning)"));
  applySheet(roundTrip_, normalChipStyle());
  if (roundTrip_->minimumWidth() == 0) reserveWidthFor(roundTrip_, tr("request→plan 9999 ms"));
  simBadge_->setVisible(h.simulatedRobot);
  if (!h.children.empty()) {
    const auto& c = h.children.front();
    const QString full = QString::fromStdString(c.name + " " + c.message);
    // At most kProblemMaxWidth wide (elided; the whole report in its tooltip).
    const int room = kProblemMaxWidth - 16;
    applyText(problem_, problem_->fontMetrics().elidedText(full, Qt::ElideRight, room));
    if (problem_->toolTip() != full) problem_->setToolTip(full);
    restartName_ = QString::fromStdString(c.name);
    problem_->show();
    restart_->show();
  } else {
    restartName_.clear();
    problem_->hide();
    restart_->hide();
  }
}

}  // namespace pats::ui
