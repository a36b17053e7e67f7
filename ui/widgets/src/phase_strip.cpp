#include "pats/ui/phase_strip.hpp"

#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <array>

#include "overlay_painter.hpp"
#include "pats/ui/operator_controller.hpp"

namespace pats::ui {

using session::Phase;
using session::WorkflowState;

namespace {

constexpr std::array<Phase, 5> kPick = {Phase::kPlanning, Phase::kApproaching, Phase::kGrasping,
                                        Phase::kLifting, Phase::kHolding};
constexpr std::array<Phase, 5> kPlace = {Phase::kPlanning, Phase::kPlacing, Phase::kReleasing,
                                         Phase::kRetreating, Phase::kDone};

QString label(Phase p) {
  switch (p) {
    case Phase::kPlanning: return PhaseStrip::tr("Planning");
    case Phase::kApproaching: return PhaseStrip::tr("Approaching");
    case Phase::kGrasping: return PhaseStrip::tr("Grasping");
    case Phase::kLifting: return PhaseStrip::tr("Lifting");
    case Phase::kHolding: return PhaseStrip::tr("Holding");
    case Phase::kPlacing: return PhaseStrip::tr("Placing");
    case Phase::kReleasing: return PhaseStrip::tr("Releasing");
    case Phase::kRetreating: return PhaseStrip::tr("Retreating");
    case Phase::kDone: return PhaseStrip::tr("Done");
    default: return QString::fromLatin1(session::toString(p));
  }
}

bool placeChain(WorkflowState s) {
  switch (s) {
    case WorkflowState::kHolding:
    case WorkflowState::kPlacePointChosen:
    case WorkflowState::kAwaitingPlaceProposal:
    case WorkflowState::kPlaceProposalShown:
    case WorkflowState::kPlaceRejected:
    case WorkflowState::kPlacing:
    case WorkflowState::kDone:
      return true;
    default:
      return false;
  }
}

}  // namespace

PhaseStrip::PhaseStrip(OperatorController& controller, QWidget* parent)
    : QWidget(parent), controller_(controller) {
  setObjectName("phaseStrip");
  setAccessibleName(tr("Execution phases"));
  setAccessibleDescription(tr("Planning, approaching, grasping, lifting, holding; then placing, "
                              "releasing, retreating, done"));
  setFixedHeight(64);
  connect(&controller_, &OperatorController::changed, this, [this] { update(); });
}

void PhaseStrip::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  const QRectF all = QRectF(rect()).adjusted(1, 1, -1, -1);
  p.setPen(QPen(QColor(0x2F3B4C), 1));
  p.setBrush(QColor(0x1B2430));
  p.drawRoundedRect(all, 10, 10);

  const auto& wf = controller_.workflow();
  const WorkflowState s = wf.state();
  const bool place = placeChain(s);
  const auto& chain = place ? kPlace : kPick;
  const bool moving = s == WorkflowState::kExecuting || s == WorkflowState::kPlacing;
  const bool failed = s == WorkflowState::kFailed || s == WorkflowState::kStopped;

  // Index of the current phase in the chain: -1 before, chain.size() when complete.
  int current = -1;
  double progress = 0;
  if (moving || failed) {
    if (const auto& st = wf.taskStatus()) {
      const auto it = std::find(chain.begin(), chain.end(), st->phase);
      if (it != chain.end()) current = static_cast<int>(it - chain.begin());
      progress = std::clamp(st->progress, 0.0, 1.0);
    }
    if (current < 0 && moving) current = 0;  // confirmed, no status yet: planning
  } else if (s == WorkflowState::kHolding && !place) {
    current = static_cast<int>(chain.size());
  } else if (place && (s == WorkflowState::kHolding || s == WorkflowState::kPlacePointChosen ||
                       s == WorkflowState::kAwaitingPlaceProposal ||
                       s == WorkflowState::kPlaceProposalShown ||
                       s == WorkflowState::kPlaceRejected)) {
    current = -1;
  } else if (s == WorkflowState::kDone) {
    current = static_cast<int>(chain.size());
  }

  QFont f = font();
  f.setPixelSize(13);
  f.setBold(true);
  p.setFont(f);
  // The right side: title and elapsed times.
  const double infoWidth = 230;
  const QRectF info(all.right() - infoWidth, all.top(), infoWidth - 14, all.height());
  QString title = place ? tr("PLACE") : tr("PICK");
  QString times;
  if (const auto e = controller_.executionElapsed()) {
    times = tr("elapsed %1 s").arg(*e, 0, 'f', 1);
    if (const auto ph = controller_.phaseElapsed())
      times += tr(" · phase %1 s").arg(*ph, 0, 'f', 1);
  } else if (s == WorkflowState::kDone) {
    times = tr("placed");
  } else if (failed) {
    times = s == WorkflowState::kStopped ? tr("stopped") : tr("failed");
  } else {
    times = tr("starts on Confirm");
  }
  p.setPen(QColor(0x8B98A9));
  p.drawText(info.adjusted(0, 8, 0, -info.height() / 2), Qt::AlignRight | Qt::AlignVCenter, title);
  p.setPen(failed ? QColor(detail::kSubtractRed) : QColor(0xE6EDF3));
  p.drawText(info.adjusted(0, info.height() / 2 - 4, 0, -8), Qt::AlignRight | Qt::AlignVCenter,
             times);

  const int n = static_cast<int>(chain.size());
  const double gap = 10;
  const double left = all.left() + 12;
  const double width = (info.left() - 12 - left - gap * (n - 1)) / n;
  for (int i = 0; i < n; ++i) {
    const QRectF chip(left + i * (width + gap), all.top() + 12, width, all.height() - 24);
    const bool done = i < current;
    const bool active = i == current && current < n;
    QColor fill(0x232F3E), border(0x33414F), text(0x8B98A9);
    if (done) {
      fill = QColor(0x1F3A2B);
      border = QColor(0x2E7D4F);
      text = QColor(detail::kSelectionGreen);
    }
    if (active) {
      fill = failed ? QColor(0x4A1C1C) : QColor(0x2B3A4C);
      border = failed ? QColor(detail::kSubtractRed) : QColor(detail::kGraspAmber);
      text = QColor(0xFFFFFF);
    }
    p.setPen(QPen(border, active ? 2 : 1));
    p.setBrush(fill);
    p.drawRoundedRect(chip, 8, 8);
    if (active && !failed) {  // progress inside the chip
      QPainterPath clip;
      clip.addRoundedRect(chip.adjusted(2, 2, -2, -2), 6, 6);
      p.save();
      p.setClipPath(clip);
      p.setPen(Qt::NoPen);
      p.setBrush(QColor(245, 184, 61, 70));
      p.drawRect(QRectF(chip.left(), chip.top(), chip.width() * progress, chip.height()));
      p.restore();
    }
    p.setPen(text);
    QString t = label(chain[static_cast<std::size_t>(i)]);
    if (done) t = "✓ " + t;
    if (active && !failed) t += tr("  %1%").arg(static_cast<int>(progress * 100));
    p.drawText(chip, Qt::AlignCenter, t);
    if (i + 1 < n) {  // arrow to the next chip
      const double ax = chip.right() + gap / 2;
      p.setPen(QPen(QColor(0x4E5A68), 2));
      p.drawLine(QPointF(ax - 3, chip.center().y() - 4), QPointF(ax + 1, chip.center().y()));
      p.drawLine(QPointF(ax - 3, chip.center().y() + 4), QPointF(ax + 1, chip.center().y()));
    }
  }

  // An unacknowledged STOP or a latch covers the chain: no phase means anything until it ends.
  const session::HoldNotice hold = controller_.stationStatus().hold;
  if (hold.hold == session::Hold::kStopUnacknowledged || hold.hold == session::Hold::kLatched) {
    const QRectF banner(left, all.top() + 8, info.left() - 12 - left, all.height() - 16);
    const bool unacknowledged = hold.hold == session::Hold::kStopUnacknowledged;
    p.setPen(QPen(QColor(0xFF6B6B), 2));
    p.setBrush(unacknowledged ? QColor(0xB3171D) : QColor(0x4A1C1C));
    p.drawRoundedRect(banner, 8, 8);
    QFont b = font();
    b.setPixelSize(unacknowledged ? 20 : 16);
    b.setBold(true);
    p.setFont(b);
    p.setPen(unacknowledged ? QColor(0xFFFFFF) : QColor(0xFFB4B4));
    p.drawText(banner, Qt::AlignCenter, QString::fromStdString(hold.text));
  }
}

}  // namespace pats::ui
