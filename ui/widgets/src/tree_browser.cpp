#include "pats/ui/tree_browser.hpp"

#include <QHelpEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QScrollBar>
#include <QTimer>
#include <QToolTip>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "overlay_painter.hpp"
#include "pats/ui/operator_controller.hpp"

namespace pats::ui {

namespace {
constexpr int kRowHeight = 76;
constexpr int kRowSpacing = 6;
constexpr int kThumb = 64;
constexpr int kRebuildDelayMs = 1;  ///< the rows follow a selection change after this

/// What one rung of the ladder says (its node is the browser's ladder()[i]; the thumbnail is
/// made when the row is first painted).
struct Rung {
  QString title, detail;
  double saliency = 0;  ///< 0..1 of the snapshot's largest
  bool active = false, mostSalient = false;
};
}  // namespace

/// The rows of the ladder, painted in one widget: thumbnail, scale, area, saliency bar; a tap
/// on a row jumps to its scale. Its height is that of the rows; the scroll area scrolls it.
class LadderList : public QWidget {
 public:
  explicit LadderList(TreeBrowser& browser) : browser_(browser) {
    setObjectName("treeRows");
    setFocusPolicy(Qt::NoFocus);
    setCursor(Qt::PointingHandCursor);
  }

  void setRungs(std::vector<Rung> rungs) {
    rungs_ = std::move(rungs);
    pressed_ = -1;
    const int n = static_cast<int>(rungs_.size());
    setFixedHeight(n == 0 ? 0 : n * kRowHeight + (n - 1) * kRowSpacing);
    update();
  }
  const std::vector<Rung>& rungs() const { return rungs_; }

  static QRect rowRect(int i, int width) { return {0, i * (kRowHeight + kRowSpacing), width, kRowHeight}; }
  /// The row under `y`, or −1 (between rows, below the last).
  int rowAt(int y) const {
    if (y < 0) return -1;
    const int i = y / (kRowHeight + kRowSpacing);
    if (i >= static_cast<int>(rungs_.size()) || y - i * (kRowHeight + kRowSpacing) >= kRowHeight) return -1;
    return i;
  }

 protected:
  void paintEvent(QPaintEvent* event) override {
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    const QRect dirty = event->rect();
    const int first = std::max(0, dirty.top() / (kRowHeight + kRowSpacing));
    for (int i = first; i < static_cast<int>(rungs_.size()); ++i) {
      const QRect row = rowRect(i, width());
      if (row.top() > dirty.bottom()) break;
      paintRung(p, row, rungs_[static_cast<std::size_t>(i)], browser_.thumbnail(static_cast<std::size_t>(i)),
                i == pressed_);
    }
  }

  void mousePressEvent(QMouseEvent* event) override {
    if (event->button() != Qt::LeftButton) return event->ignore();
    setPressed(rowAt(event->position().toPoint().y()));
  }
  void mouseMoveEvent(QMouseEvent* event) override {
    // A press that slides off its row is no tap (as a button's).
    if (pressed_ >= 0 && rowAt(event->position().toPoint().y()) != pressed_) setPressed(-1);
  }
  void mouseReleaseEvent(QMouseEvent* event) override {
    const int row = pressed_;
    setPressed(-1);
    if (event->button() != Qt::LeftButton || row < 0 || rowAt(event->position().toPoint().y()) != row) return;
    browser_.controller_.jumpToScale(browser_.ladder_[static_cast<std::size_t>(row)]);
  }

  bool event(QEvent* event) override {
    if (event->type() == QEvent::ToolTip) {
      auto* help = static_cast<QHelpEvent*>(event);
      const int i = rowAt(help->pos().y());
      if (i < 0) {
        QToolTip::hideText();
        event->ignore();
        return true;
      }
      const Rung& r = rungs_[static_cast<std::size_t>(i)];
      QToolTip::showText(help->globalPos(),
                         r.title + " — " + r.detail + (r.mostSalient ? " (the most salient scale)" : "") +
                             ". Tap to jump to this scale.",
                         this, rowRect(i, width()));
      return true;
    }
    return QWidget::event(event);
  }

 private:
  void setPressed(int row) {
    if (row == pressed_) return;
    if (pressed_ >= 0) update(rowRect(pressed_, width()));
    pressed_ = row;
    if (pressed_ >= 0) update(rowRect(pressed_, width()));
  }

  void paintRung(QPainter& p, const QRect& row, const Rung& rung, const QImage& thumb, bool down) const {
    const QRectF r = QRectF(row).adjusted(2, 2, -2, -2);
    p.setPen(rung.active ? QPen(QColor(detail::kSelectionGreen), 2.5) : QPen(QColor(0x2F3B4C), 1));
    p.setBrush(down ? QColor(0x35506B) : rung.active ? QColor(0x1F3A2B) : QColor(0x232F3E));
    p.drawRoundedRect(r, 8, 8);
    const QRectF thumbRect(r.left() + 6, r.top() + (r.height() - kThumb) / 2, kThumb, kThumb);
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
    p.drawText(QRectF(x, r.top() + 8, r.right() - x - 8, 20), Qt::AlignLeft | Qt::AlignVCenter, rung.title);
    if (rung.mostSalient) {
      f.setPixelSize(11);
      p.setFont(f);
      const QString tag = "★ BEST";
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
    p.drawText(QRectF(x, r.top() + 30, r.right() - x - 8, 18), Qt::AlignLeft | Qt::AlignVCenter, rung.detail);
    // Saliency bar.
    const QRectF bar(x, r.bottom() - 18, r.right() - x - 12, 7);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0x161C24));
    p.drawRoundedRect(bar, 3.5, 3.5);
    p.setBrush(QColor(detail::kGraspAmber));
    p.drawRoundedRect(QRectF(bar.topLeft(), QSizeF(bar.width() * rung.saliency, bar.height())), 3.5, 3.5);
  }

  TreeBrowser& browser_;
  std::vector<Rung> rungs_;
  int pressed_ = -1;  ///< the row pressed and not yet released, or −1
};

TreeBrowser::TreeBrowser(OperatorController& controller, QWidget* parent)
    : QScrollArea(parent), controller_(controller) {
  setObjectName("treeBrowser");
  setWidgetResizable(true);
  setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  auto* content = new QWidget;
  content->setObjectName("treeContent");
  auto* layout = new QVBoxLayout(content);
  layout->setContentsMargins(0, 0, 4, 0);
  layout->setSpacing(kRowSpacing);
  empty_ = new QLabel("Tap an object: its scales, from the finest segment to the whole image, "
                      "appear here.");
  empty_->setObjectName("hint");
  empty_->setWordWrap(true);
  layout->addWidget(empty_);
  list_ = new LadderList(*this);
  list_->setFixedHeight(0);
  list_->hide();
  layout->addWidget(list_);
  layout->addStretch(1);
  setWidget(content);
  connect(&controller_, &OperatorController::changed, this, &TreeBrowser::scheduleRebuild);
}

TreeBrowser::~TreeBrowser() = default;

QWidget* TreeBrowser::rows() const { return list_; }

QRect TreeBrowser::rowRect(std::size_t i) const {
  return i < ladder_.size() ? LadderList::rowRect(static_cast<int>(i), list_->width()) : QRect();
}

void TreeBrowser::scheduleRebuild() {
  if (rebuildPending_) return;
  rebuildPending_ = true;
  // One rebuild for the changes of this pass, on a real timer: a 0 ms single shot is a queued
  // call in Qt 6 and ran in the same pass as the window's repaint (the demo's first tap: 10-13
  // ms of GUI CPU in one gap); with 1 ms the event loop runs in between (input, timers).
  QTimer::singleShot(kRebuildDelayMs, Qt::PreciseTimer, this, [this] {
    rebuildPending_ = false;
    rebuild();
  });
}

const QImage& TreeBrowser::thumbnail(std::size_t i) {
  const vision::NodeId node = ladder_[i];
  auto it = thumbnails_.find(node);
  if (it == thumbnails_.end()) {
    it = thumbnails_.emplace(node, detail::nodeThumbnail(*snapshot_, node, kThumb)).first;
  }
  return it->second;
}

void TreeBrowser::rebuild() {
  const session::Selection* selection = controller_.workflow().selection();
  const bool show = controller_.showsSnapshot() && selection != nullptr;
  const std::shared_ptr<const session::Snapshot> snap = show ? selection->sharedSnapshot() : nullptr;
  const std::uint64_t rev = show ? selection->revision() : 0;
  if (show == shown_ && snap == snapshot_ && rev == selectionRevision_) return;
  if (snap != snapshot_) thumbnails_.clear();
  shown_ = show;
  snapshot_ = snap;
  selectionRevision_ = rev;

  ladder_ = show ? selection->scaleLadder() : std::vector<vision::NodeId>{};
  std::vector<Rung> rungs;
  int activeRow = -1;
  if (!ladder_.empty()) {
    const auto& tree = snapshot_->tree;
    const auto& sal = snapshot_->saliency;
    const double maxSal = sal.maxValue > 0 ? sal.maxValue : 1.0;
    const vision::NodeId best = sal.mostSalient[static_cast<std::size_t>(ladder_.front())];
    const vision::NodeId active = selection->activeNode();
    const double imageArea = static_cast<double>(tree.width()) * tree.height();
    rungs.reserve(ladder_.size());
    for (std::size_t i = 0; i < ladder_.size(); ++i) {
      const vision::NodeId n = ladder_[i];
      const double areaShare = tree.area(n) / imageArea;
      const double saliency = std::clamp(sal.hier[static_cast<std::size_t>(n)] / maxSal, 0.0, 1.0);
      Rung r;
      r.title = n == tree.root() ? QString("Whole image") : QString("Scale %1/%2").arg(i + 1).arg(ladder_.size());
      r.detail = QString("%1% of image · sal. %2%")
                     .arg(100.0 * areaShare, 0, 'f', areaShare < 0.1 ? 1 : 0)
                     .arg(static_cast<int>(std::lround(100.0 * saliency)));
      r.saliency = saliency;
      r.active = n == active;
      r.mostSalient = n == best;
      if (r.active) activeRow = static_cast<int>(i);
      rungs.push_back(std::move(r));
    }
  }
  empty_->setVisible(rungs.empty());
  list_->setVisible(!rungs.empty());
  list_->setRungs(std::move(rungs));
  if (activeRow < 0) return;
  // Keep the active rung in view, a third of the view's height clear of its edge, once the
  // scroll area has taken the new height (its range follows a posted layout request).
  QMetaObject::invokeMethod(
      this,
      [this, activeRow] {
        if (activeRow >= static_cast<int>(ladder_.size())) return;
        widget()->layout()->activate();
        widget()->resize(viewport()->width(),
                         std::max(viewport()->height(), widget()->minimumSizeHint().height()));
        const int margin = viewport()->height() / 3;
        const QRect row = rowRect(static_cast<std::size_t>(activeRow)).translated(list_->pos());
        const int top = verticalScrollBar()->value();
        const int bottom = top + viewport()->height();
        if (row.top() >= top && row.bottom() < bottom) return;  // already in view
        if (row.height() + 2 * margin > viewport()->height()) {
          verticalScrollBar()->setValue(row.center().y() - viewport()->height() / 2);
        } else if (row.bottom() + margin >= bottom) {
          verticalScrollBar()->setValue(row.bottom() + margin - viewport()->height() + 1);
        } else {
          verticalScrollBar()->setValue(row.top() - margin);
        }
      },
      Qt::QueuedConnection);
}

}  // namespace pats::ui
