#include "pats/ui/help_overlay.hpp"

#include <QAction>
#include <QEvent>
#include <QKeyEvent>
#include <QPainter>
#include <vector>

#include "pats/ui/operator_actions.hpp"

namespace pats::ui {

HelpOverlay::HelpOverlay(const OperatorActions& actions, QWidget& parent)
    : QWidget(&parent), actions_(actions) {
  setObjectName("helpOverlay");
  setFocusPolicy(Qt::StrongFocus);
  setAccessibleName(tr("Keyboard shortcuts"));
  setAccessibleDescription(tr("Every action with its keys; any key or a tap closes it"));
  parent.installEventFilter(this);
  hide();
}

void HelpOverlay::toggle() {
  if (isVisible()) {
    hide();
    return;
  }
  setGeometry(parentWidget()->rect());
  show();
  raise();
  setFocus();
}

bool HelpOverlay::eventFilter(QObject* watched, QEvent* e) {
  if (watched == parentWidget() && e->type() == QEvent::Resize)
    setGeometry(parentWidget()->rect());
  return QWidget::eventFilter(watched, e);
}

bool HelpOverlay::event(QEvent* e) {
  // While shown, a key closes the overlay instead of triggering its shortcut — except STOP.
  if (e->type() == QEvent::ShortcutOverride && isVisible()) {
    auto* k = static_cast<QKeyEvent*>(e);
    const QKeySequence pressed(k->keyCombination());
    bool isStop = false;
    for (const QKeySequence& s : actions_.stop->shortcuts())
      if (s.matches(pressed) == QKeySequence::ExactMatch) isStop = true;
    if (!isStop) {
      e->accept();
      return true;
    }
  }
  return QWidget::event(e);
}

void HelpOverlay::setStationInfo(const QString& text) {
  stationInfo_ = text;
  setAccessibleDescription(tr("Every action with its keys; any key or a tap closes it") +
                           (text.isEmpty() ? QString() : ". " + text));
  update();
}

void HelpOverlay::mousePressEvent(QMouseEvent*) { hide(); }

void HelpOverlay::keyPressEvent(QKeyEvent*) { hide(); }

void HelpOverlay::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), QColor(5, 8, 12, 200));
  // Every action with its shortcuts, then the keys that belong to no action.
  struct Entry {
    QString keys, text;
  };
  std::vector<Entry> list;
  for (const QAction* a : actions_.all()) {
    QStringList keys;
    for (const auto& k : a->shortcuts()) keys << k.toString(QKeySequence::NativeText);
    list.push_back({keys.join(" / "), a->text() + " — " + a->property("baseToolTip").toString()});
  }
  list.push_back({tr("← ↑ → ↓"), tr("Move the image cursor; Shift: big steps")});
  list.push_back({tr("Enter"), tr("Tap at the cursor, image focused (else Confirm)")});
  list.push_back({tr("Tab / Shift+Tab"), tr("Next / previous control; Enter activates it")});
  const int rows = static_cast<int>((list.size() + 1) / 2);
  const int rowH = 34;
  const int footH = stationInfo_.isEmpty() ? 0 : 30;
  const QSizeF cardSize(std::min(width() - 80, 980), 110 + rows * rowH + footH);
  const QRectF card(QPointF((width() - cardSize.width()) / 2, (height() - cardSize.height()) / 2),
                    cardSize);
  p.setPen(QPen(QColor(0x4EA8F7), 1.5));
  p.setBrush(QColor(0x1B2430));
  p.drawRoundedRect(card, 16, 16);
  QFont f = font();
  f.setPixelSize(22);
  f.setBold(true);
  p.setFont(f);
  p.setPen(QColor(0xE6EDF3));
  p.drawText(card.adjusted(28, 18, -28, 0), Qt::AlignLeft | Qt::AlignTop, tr("Keyboard shortcuts"));
  f.setPixelSize(13);
  f.setBold(false);
  p.setFont(f);
  p.setPen(QColor(0x8B98A9));
  p.drawText(card.adjusted(28, 50, -28, 0), Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap,
             tr("Everything also works by touch: tap to act, press and hold to preview, pinch to "
                "zoom, drag to pan. Space is always STOP. Tap anywhere or press a key to "
                "close."));
  const double colW = (card.width() - 56) / 2;
  for (int i = 0; i < static_cast<int>(list.size()); ++i) {
    const Entry& e = list[static_cast<std::size_t>(i)];
    const double x = card.left() + 28 + (i / rows) * colW;
    const double y = card.top() + 90 + (i % rows) * rowH;
    f.setBold(true);
    f.setPixelSize(13);
    p.setFont(f);
    const QFontMetrics fm(f);
    const QRectF keyRect(x, y, std::max(64, fm.horizontalAdvance(e.keys) + 16), 26);
    p.setPen(QPen(QColor(0x33414F), 1));
    p.setBrush(QColor(0x232F3E));
    p.drawRoundedRect(keyRect, 6, 6);
    p.setPen(QColor(0xF5B83D));
    p.drawText(keyRect, Qt::AlignCenter, e.keys);
    f.setBold(false);
    p.setFont(f);
    p.setPen(QColor(0xE6EDF3));
    p.drawText(QRectF(keyRect.right() + 12, y, colW - keyRect.width() - 24, 26),
               Qt::AlignVCenter | Qt::AlignLeft, e.text);
  }
  if (!stationInfo_.isEmpty()) {
    f.setPixelSize(13);
    f.setBold(false);
    p.setFont(f);
    p.setPen(QColor(0x8B98A9));
    p.drawText(QRectF(card.left() + 28, card.bottom() - footH - 8, card.width() - 56, footH),
               Qt::AlignLeft | Qt::AlignVCenter, stationInfo_);
  }
}

}  // namespace pats::ui
