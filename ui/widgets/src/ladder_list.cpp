#include "ladder_list.hpp"

#include <QAccessible>
#include <QHelpEvent>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QToolTip>
#include <algorithm>

#include "overlay_painter.hpp"
#include "pats/ui/operator_controller.hpp"
#include "pats/ui/tree_browser.hpp"

namespace pats::ui {

namespace {
/// The keys the list takes while it has the focus, before the window's shortcuts (Up / Down
/// change the scale, Enter confirms) see them.
bool listKey(int key) {
  return key == Qt::Key_Up || key == Qt::Key_Down || key == Qt::Key_Home || key == Qt::Key_End ||
         key == Qt::Key_Return || key == Qt::Key_Enter;
}
}  // namespace

QString detail::Rung::description() const {
  return mostSalient ? LadderList::tr("%1 — %2 (the most salient scale)").arg(title, detail)
                     : LadderList::tr("%1 — %2").arg(title, detail);
}

LadderList::LadderList(TreeBrowser& browser) : browser_(browser) {
  setObjectName("treeRows");
  setFocusPolicy(Qt::TabFocus);
  setCursor(Qt::PointingHandCursor);
  setAccessibleName(tr("Scales, finest to whole image"));
  setAccessibleDescription(tr("Up / Down choose a scale, Enter jumps to it"));
}

void LadderList::setRungs(std::vector<detail::Rung> rungs) {
  rungs_ = std::move(rungs);
  pressed_ = -1;
  const int n = static_cast<int>(rungs_.size());
  if (current_ >= n) current_ = n - 1;
  setFixedHeight(n == 0 ? 0 : n * kRowHeight + (n - 1) * kRowSpacing);
  update();
  if (QAccessible::isActive()) {
    QAccessibleEvent e(this, QAccessible::ObjectReorder);
    QAccessible::updateAccessibility(&e);
  }
}

QRect LadderList::rowRect(int i, int width) {
  return {0, i * (kRowHeight + kRowSpacing), width, kRowHeight};
}

int LadderList::rowAt(int y) const {
  if (y < 0) return -1;
  const int i = y / (kRowHeight + kRowSpacing);
  if (i >= static_cast<int>(rungs_.size()) || y - i * (kRowHeight + kRowSpacing) >= kRowHeight)
    return -1;
  return i;
}

void LadderList::activate(int row) {
  if (row < 0 || row >= static_cast<int>(browser_.ladder_.size())) return;
  browser_.controller_.jumpToScale(browser_.ladder_[static_cast<std::size_t>(row)]);
}

void LadderList::paintEvent(QPaintEvent* event) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  const QRect dirty = event->rect();
  const int first = std::max(0, dirty.top() / (kRowHeight + kRowSpacing));
  for (int i = first; i < static_cast<int>(rungs_.size()); ++i) {
    const QRect row = rowRect(i, width());
    if (row.top() > dirty.bottom()) break;
    paintRung(p, row, rungs_[static_cast<std::size_t>(i)],
              browser_.thumbnail(static_cast<std::size_t>(i)), i == pressed_,
              hasFocus() && i == current_);
  }
}

void LadderList::mousePressEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton) return event->ignore();
  setPressed(rowAt(event->position().toPoint().y()));
}

void LadderList::mouseMoveEvent(QMouseEvent* event) {
  // A press that slides off its row is no tap (as a button's).
  if (pressed_ >= 0 && rowAt(event->position().toPoint().y()) != pressed_) setPressed(-1);
}

void LadderList::mouseReleaseEvent(QMouseEvent* event) {
  const int row = pressed_;
  setPressed(-1);
  if (event->button() != Qt::LeftButton || row < 0 || rowAt(event->position().toPoint().y()) != row)
    return;
  setCurrent(row);
  activate(row);
}

void LadderList::keyPressEvent(QKeyEvent* event) {
  const int n = static_cast<int>(rungs_.size());
  if (n == 0) return QWidget::keyPressEvent(event);
  switch (event->key()) {
    case Qt::Key_Up:
      setCurrent(std::max(0, current_ - 1));
      break;
    case Qt::Key_Down:
      setCurrent(std::min(n - 1, current_ + 1));
      break;
    case Qt::Key_Home:
      setCurrent(0);
      break;
    case Qt::Key_End:
      setCurrent(n - 1);
      break;
    case Qt::Key_Return:
    case Qt::Key_Enter:
      activate(current_);
      break;
    default:
      return QWidget::keyPressEvent(event);
  }
}

void LadderList::focusInEvent(QFocusEvent* event) {
  QWidget::focusInEvent(event);
  if (current_ < 0 && !rungs_.empty()) {
    const auto active =
        std::find_if(rungs_.begin(), rungs_.end(), [](const detail::Rung& r) { return r.active; });
    current_ = active == rungs_.end() ? 0 : static_cast<int>(active - rungs_.begin());
  }
  setCurrent(current_);
  update();
}

void LadderList::focusOutEvent(QFocusEvent* event) {
  QWidget::focusOutEvent(event);
  update();
}

bool LadderList::event(QEvent* event) {
  if (event->type() == QEvent::ShortcutOverride && !rungs_.empty() &&
      listKey(static_cast<QKeyEvent*>(event)->key()) &&
      static_cast<QKeyEvent*>(event)->modifiers() == Qt::NoModifier) {
    event->accept();
    return true;
  }
  if (event->type() == QEvent::ToolTip) {
    auto* help = static_cast<QHelpEvent*>(event);
    const int i = rowAt(help->pos().y());
    if (i < 0) {
      QToolTip::hideText();
      event->ignore();
      return true;
    }
    QToolTip::showText(
        help->globalPos(),
        rungs_[static_cast<std::size_t>(i)].description() + ". " + tr("Tap to jump to this scale."),
        this, rowRect(i, width()));
    return true;
  }
  return QWidget::event(event);
}

void LadderList::setPressed(int row) {
  if (row == pressed_) return;
  if (pressed_ >= 0) update(rowRect(pressed_, width()));
  pressed_ = row;
  if (pressed_ >= 0) update(rowRect(pressed_, width()));
}

void LadderList::setCurrent(int row) {
  if (row < 0 || row >= static_cast<int>(rungs_.size())) return;
  if (current_ >= 0) update(rowRect(current_, width()));
  current_ = row;
  update(rowRect(current_, width()));
  browser_.ensureWidgetRowVisible(rowRect(current_, width()));
  if (QAccessible::isActive() && hasFocus()) {
    QAccessibleEvent e(this, QAccessible::Focus);
    e.setChild(current_);
    QAccessible::updateAccessibility(&e);
  }
}

void LadderList::paintRung(QPainter& p, const QRect& row, const detail::Rung& rung,
                           const QImage& thumb, bool down, bool current) const {
  const QRectF r = QRectF(row).adjusted(2, 2, -2, -2);
  p.setPen(rung.active ? QPen(QColor(detail::kSelectionGreen), 2.5) : QPen(QColor(0x2F3B4C), 1));
  p.setBrush(down ? QColor(0x35506B) : rung.active ? QColor(0x1F3A2B) : QColor(0x232F3E));
  p.drawRoundedRect(r, 8, 8);
  const QRectF thumbRect(r.left() + 6, r.top() + (r.height() - kThumbnailSize) / 2, kThumbnailSize,
                         kThumbnailSize);
  p.drawImage(thumbRect, thumb);
  p.setPen(QPen(QColor(0x11161D), 1));
  p.setBrush(Qt::NoBrush);
  p.drawRect(thumbRect);
  const double x = thumbRect.right() + 10;
  QFont f = font();
  f.setPixelSize(14);
  f.setBold(true);
  p.setFont(f);
  p.setPen(QColor(0xE6EDF3));
  p.drawText(QRectF(x, r.top() + 8, r.right() - x - 8, 20), Qt::AlignLeft | Qt::AlignVCenter,
             rung.title);
  if (rung.mostSalient) {
    f.setPixelSize(11);
    p.setFont(f);
    const QString tag = tr("★ BEST");
    const int w = QFontMetrics(f).horizontalAdvance(tag) + 12;
    const QRectF t(r.right() - w - 8, r.top() + 9, w, 18);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0x5A4A12));
    p.drawRoundedRect(t, 9, 9);
    p.setPen(QColor(detail::kGraspAmber));
    p.drawText(t, Qt::AlignCenter, tag);
  }
  f.setBold(false);
  f.setPixelSize(12);
  p.setFont(f);
  p.setPen(QColor(0x8B98A9));
  p.drawText(QRectF(x, r.top() + 30, r.right() - x - 8, 18), Qt::AlignLeft | Qt::AlignVCenter,
             rung.detail);
  // Saliency bar.
  const QRectF bar(x, r.bottom() - 18, r.right() - x - 12, 7);
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(0x161C24));
  p.drawRoundedRect(bar, 3.5, 3.5);
  p.setBrush(QColor(detail::kGraspAmber));
  p.drawRoundedRect(QRectF(bar.topLeft(), QSizeF(bar.width() * rung.saliency, bar.height())), 3.5,
                    3.5);
  if (current) {  // the keyboard's row: the focus ring of the buttons
    p.setPen(QPen(Qt::white, 3));
    p.setBrush(Qt::NoBrush);
    p.drawRoundedRect(QRectF(row).adjusted(1.5, 1.5, -1.5, -1.5), 9, 9);
  }
}

}  // namespace pats::ui
