#include "pats/ui/tree_browser.hpp"

#include <QAbstractButton>
#include <QLabel>
#include <QPainter>
#include <QPointer>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "overlay_painter.hpp"
#include "pats/ui/operator_controller.hpp"

namespace pats::ui {

namespace {
constexpr int kRowHeight = 76;
constexpr int kThumb = 64;
constexpr int kRebuildDelayMs = 1;  ///< the rows follow a selection change after this
constexpr int kPreparedRows = 24;  ///< rows made up front (a ladder is the tree's depth: ~10-20)
}  // namespace

/// One rung of the ladder: thumbnail, scale, area, saliency bar.
class LadderRow : public QAbstractButton {
 public:
  explicit LadderRow(QWidget* parent) : QAbstractButton(parent) {
    setFixedHeight(kRowHeight);
    setFocusPolicy(Qt::NoFocus);
    setCursor(Qt::PointingHandCursor);
  }

  /// What the row shows (rows are kept and refilled, so a new selection makes no widgets).
  void set(vision::NodeId node, QImage thumb, QString title, QString detail, double saliency, bool active,
           bool mostSalient) {
    node_ = node;
    thumb_ = std::move(thumb);
    title_ = std::move(title);
    detail_ = std::move(detail);
    saliency_ = saliency;
    active_ = active;
    mostSalient_ = mostSalient;
    setToolTip(title_ + " — " + detail_ + (mostSalient_ ? " (the most salient scale)" : "") +
               ". Tap to jump to this scale.");
    update();
  }
  vision::NodeId node() const { return node_; }

 protected:
  void paintEvent(QPaintEvent*) override {
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    const QRectF r = QRectF(rect()).adjusted(2, 2, -2, -2);
    p.setPen(active_ ? QPen(QColor(detail::kSelectionGreen), 2.5) : QPen(QColor(0x2F3B4C), 1));
    p.setBrush(isDown() ? QColor(0x35506B) : active_ ? QColor(0x1F3A2B) : QColor(0x232F3E));
    p.drawRoundedRect(r, 8, 8);
    const QRectF thumbRect(r.left() + 6, r.top() + (r.height() - kThumb) / 2, kThumb, kThumb);
    p.drawImage(thumbRect, thumb_);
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
               title_);
    if (mostSalient_) {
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
    p.drawText(QRectF(x, r.top() + 30, r.right() - x - 8, 18), Qt::AlignLeft | Qt::AlignVCenter,
               detail_);
    // Saliency bar.
    const QRectF bar(x, r.bottom() - 18, r.right() - x - 12, 7);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0x161C24));
    p.drawRoundedRect(bar, 3.5, 3.5);
    p.setBrush(QColor(detail::kGraspAmber));
    p.drawRoundedRect(QRectF(bar.topLeft(), QSizeF(bar.width() * saliency_, bar.height())), 3.5,
                      3.5);
  }

 private:
  vision::NodeId node_ = vision::kNoNode;
  QImage thumb_;
  QString title_, detail_;
  double saliency_ = 0;
  bool active_ = false, mostSalient_ = false;
};

TreeBrowser::TreeBrowser(OperatorController& controller, QWidget* parent)
    : QScrollArea(parent), controller_(controller) {
  setObjectName("treeBrowser");
  setWidgetResizable(true);
  setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  content_ = new QWidget;
  content_->setObjectName("treeContent");
  rows_ = new QVBoxLayout(content_);
  rows_->setContentsMargins(0, 0, 4, 0);
  rows_->setSpacing(6);
  empty_ = new QLabel("Tap an object: its scales, from the finest segment to the whole image, "
                      "appear here.");
  empty_->setObjectName("hint");
  empty_->setWordWrap(true);
  rows_->addWidget(empty_);
  // Rows made (and polished) now, not on the first tap; more are added when a ladder is longer.
  for (int i = 0; i < kPreparedRows; ++i) {
    LadderRow* row = makeRow();
    row->hide();
    rows_->insertWidget(i, row);
  }
  rows_->addStretch(1);
  setWidget(content_);
  connect(&controller_, &OperatorController::changed, this, &TreeBrowser::scheduleRebuild);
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

QWidget* TreeBrowser::row(std::size_t i) const {
  return i < ladder_.size() && i < rowWidgets_.size() ? rowWidgets_[i] : nullptr;
}

LadderRow* TreeBrowser::makeRow() {
  auto* row = new LadderRow(content_);
  row->ensurePolished();
  connect(row, &QAbstractButton::clicked, this, [this, row] {
    if (row->node() != vision::kNoNode) controller_.jumpToScale(row->node());
  });
  rowWidgets_.push_back(row);
  return row;
}

void TreeBrowser::rebuild() {
  const session::Selection* selection = controller_.workflow().selection();
  const bool show = controller_.showsSnapshot() && selection != nullptr;
  const void* snap = show ? selection->sharedSnapshot().get() : nullptr;
  const std::uint64_t rev = show ? selection->revision() : 0;
  if (show == shown_ && snap == snapshot_ && rev == selectionRevision_) return;
  shown_ = show;
  snapshot_ = snap;
  selectionRevision_ = rev;

  std::vector<vision::NodeId> ladder = show ? selection->scaleLadder() : std::vector<vision::NodeId>{};
  const vision::NodeId active = show ? selection->activeNode() : vision::kNoNode;
  ladder_ = ladder;
  empty_->setVisible(ladder.empty());
  for (std::size_t i = ladder.size(); i < rowWidgets_.size(); ++i) rowWidgets_[i]->hide();
  if (ladder.empty()) return;
  while (rowWidgets_.size() < ladder.size()) {
    LadderRow* row = makeRow();
    rows_->insertWidget(static_cast<int>(rowWidgets_.size() - 1), row);
  }

  const auto& snapshot = selection->snapshot();
  const auto& tree = snapshot.tree;
  const auto& sal = snapshot.saliency;
  const double maxSal = sal.maxValue > 0 ? sal.maxValue : 1.0;
  const vision::NodeId best = sal.mostSalient[static_cast<std::size_t>(ladder.front())];
  const double imageArea = static_cast<double>(tree.width()) * tree.height();
  LadderRow* activeWidget = nullptr;
  for (std::size_t i = 0; i < ladder.size(); ++i) {
    const vision::NodeId n = ladder[i];
    const bool isRoot = n == tree.root();
    const QString title = isRoot ? QString("Whole image")
                                 : QString("Scale %1/%2").arg(i + 1).arg(ladder.size());
    const QString detailText =
        QString("%1% of image · sal. %2%")
            .arg(100.0 * tree.area(n) / imageArea, 0, 'f', tree.area(n) / imageArea < 0.1 ? 1 : 0)
            .arg(static_cast<int>(std::lround(
                100.0 * std::clamp(sal.hier[static_cast<std::size_t>(n)] / maxSal, 0.0, 1.0))));
    LadderRow* row = rowWidgets_[i];
    row->set(n, detail::nodeThumbnail(snapshot, n, kThumb), title, detailText,
             std::clamp(sal.hier[static_cast<std::size_t>(n)] / maxSal, 0.0, 1.0), n == active, n == best);
    row->show();
    if (n == active) activeWidget = row;
  }
  // Keep the active rung in view once the rows are laid out.
  if (activeWidget != nullptr) {
    QPointer<LadderRow> target(activeWidget);
    QMetaObject::invokeMethod(
        this,
        [this, target] {
          if (!target) return;
          rows_->activate();
          content_->resize(viewport()->width(),
                           std::max(viewport()->height(), content_->minimumSizeHint().height()));
          ensureWidgetVisible(target, 0, viewport()->height() / 3);
        },
        Qt::QueuedConnection);
  }
}

}  // namespace pats::ui
