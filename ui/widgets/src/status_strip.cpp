#include "pats/ui/status_strip.hpp"

#include <QHBoxLayout>
#include <QLabel>
#include <QPainter>
#include <QToolButton>

#include "pats/ui/operator_controller.hpp"
#include "pats/ui/theme.hpp"

namespace pats::ui {

namespace {

constexpr int kProblemMaxWidth = 320;  ///< px, the crashed-child chip (its text elided)

QString chipStyle(const char* bg, const char* fg, const char* border) {
  return QString("QLabel { background: %1; color: %2; border: 1px solid %3; border-radius: 8px; "
                 "padding: 4px 7px; font-size: 12px; }")
      .arg(bg, fg, border);
}

/// The chip of a topic or the round trip in its normal state (live data).
QString normalChipStyle() { return chipStyle("#232F3E", "#C9D4E0", "#33414F"); }

QString ageText(double s) {
  if (s < 0) return "never";
  if (s < 1) return QString("%1 ms").arg(static_cast<int>(s * 1000));
  if (s < 120) return QString("%1 s").arg(s, 0, 'f', 1);
  return QString("%1 min").arg(static_cast<int>(s / 60));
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

}  // namespace

/// A one-line label that ends its text with "…" where it does not fit (a QLabel cuts it
/// mid-word: "approachi").
class ElidedLabel : public QLabel {
 public:
  using QLabel::QLabel;
  QString shown() const {
    return fontMetrics().elidedText(text(), Qt::ElideRight, contentsRect().width());
  }

 protected:
  void paintEvent(QPaintEvent*) override {
    QPainter p(this);
    p.setPen(palette().color(foregroundRole()));
    p.drawText(contentsRect(), Qt::AlignLeft | Qt::AlignVCenter, shown());
  }
};

StatusStrip::StatusStrip(OperatorController& controller, QWidget* parent)
    : QFrame(parent), controller_(controller) {
  setObjectName("panel");
  setFixedHeight(52);
  // The strip never widens the window: when its chips do not fit, the message gives way first,
  // then the strip is cut at its right end.
  setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  auto* row = new QHBoxLayout(this);
  row->setContentsMargins(10, 6, 10, 6);
  row->setSpacing(6);
  executor_ = new QLabel;
  message_ = new ElidedLabel;
  message_->setObjectName("hint");
  message_->setMinimumWidth(40);
  message_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  topics_ = new QHBoxLayout;
  topics_->setSpacing(6);
  roundTrip_ = new QLabel;
  simBadge_ = new QLabel("SIMULATED ROBOT");
  simBadge_->setStyleSheet(chipStyle("#2A2147", "#C9B8FF", "#6B55C7"));
  simBadge_->setToolTip("The embedded simulator (pats-sim), not a real robot");
  problem_ = new QLabel;
  problem_->setStyleSheet(chipStyle("#4A1C1C", "#FFB4B4", "#E5484D"));
  problem_->setMaximumWidth(kProblemMaxWidth);
  restart_ = new QToolButton;
  restart_->setObjectName("restartButton");
  restart_->setText("Restart");
  restart_->setIcon(themeIcon("restart"));
  restart_->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  restart_->setFocusPolicy(Qt::NoFocus);
  connect(restart_, &QToolButton::clicked, this, [this] {
    if (!restartName_.isEmpty()) emit restartRequested(restartName_);
  });
  row->addWidget(executor_);
  row->addWidget(message_, 1);
  row->addLayout(topics_);
  row->addWidget(roundTrip_);
  row->addWidget(problem_);
  row->addWidget(restart_);
  row->addWidget(simBadge_);
  connect(&controller_, &OperatorController::healthChanged, this, &StatusStrip::refresh);
  connect(&controller_, &OperatorController::changed, this, &StatusStrip::refresh);
  refresh();
}

QString StatusStrip::executorText() const { return executor_->text(); }
QString StatusStrip::messageShown() const { return message_->shown(); }
QString StatusStrip::messageToolTip() const { return message_->toolTip(); }

void StatusStrip::refresh() {
  const LinkHealth& h = controller_.linkHealth();
  const auto& status = controller_.workflow().robotStatus();
  if (!h.executorAlive) {
    applyText(executor_, h.everConnected ? "EXECUTOR · reconnecting…" : "EXECUTOR · connecting…");
    applySheet(executor_, chipStyle("#4A3A12", "#F5B83D", "#F5B83D"));
    applyText(message_, h.everConnected ? "robot silent" : "waiting for the executor");
    message_->setToolTip(h.everConnected
                             ? "No status from the robot: commands wait until it is back"
                             : "Waiting for the robot's executor to answer");
  } else {
    const QString phase = status ? QString::fromLatin1(session::toString(status->phase)) : "idle";
    QString text = "EXECUTOR · " + phase.toUpper();
    if (status && status->holding) text += " · HOLDING";
    applyText(executor_, text);
    applySheet(executor_, chipStyle("#1F3A2B", "#3FD07A", "#2E7D4F"));
    applyText(message_, status ? QString::fromStdString(status->message) : QString());
    if (message_->toolTip() != message_->text()) message_->setToolTip(message_->text());
  }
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
    applyText(chip, QString("%1 %2 Hz · %3")
                      .arg(QString::fromStdString(t.name))
                      .arg(t.rateHz, 0, 'f', t.rateHz < 10 ? 1 : 0)
                      .arg(ageText(t.ageSeconds)));
    applySheet(chip, t.stale ? chipStyle("#161C24", "#4E5A68", "#232C37")
                           : normalChipStyle());
    chip->setToolTip(t.stale ? "stale: no recent data on this topic" : "receiving");
  }
  applyText(roundTrip_, h.roundTripMs ? QString("request→plan %1 ms").arg(*h.roundTripMs, 0, 'f', 0)
                                    : QString("request→plan –"));
  roundTrip_->setToolTip("Time from sending the last request to the robot's answer (includes planning)");
  applySheet(roundTrip_, normalChipStyle());
  if (roundTrip_->minimumWidth() == 0) reserveWidthFor(roundTrip_, "request→plan 9999 ms");
  simBadge_->setVisible(h.simulatedRobot);
  if (!h.children.empty()) {
    const auto& c = h.children.front();
    const QString full = QString::fromStdString(c.name + " " + c.message);
    // At most kProblemMaxWidth wide (elided; the whole text in the tooltip).
    const int room = kProblemMaxWidth - 16;
    applyText(problem_, problem_->fontMetrics().elidedText(full, Qt::ElideRight, room));
    problem_->setToolTip(full);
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
