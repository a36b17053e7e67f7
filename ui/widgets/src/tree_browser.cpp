#include "pats/ui/tree_browser.hpp"

#include <QAccessible>
#include <QLabel>
#include <QScrollBar>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "ladder_accessible.hpp"
#include "ladder_list.hpp"
#include "overlay_painter.hpp"
#include "pats/ui/operator_controller.hpp"

namespace pats::ui {

namespace {
constexpr int kRebuildDelayMs = 1;  ///< the rows follow a selection change after this
}  // namespace

TreeBrowser::TreeBrowser(OperatorController& controller, QWidget* parent)
    : QScrollArea(parent), controller_(controller) {
  setObjectName("treeBrowser");
  static const bool accessible = [] {
    QAccessible::installFactory(&detail::ladderAccessibleFactory);
    return true;
  }();
  (void)accessible;
  // The rows take the focus, not the scroll area around them.
  setFocusPolicy(Qt::NoFocus);
  setAccessibleName(tr("Scales"));
  setAccessibleDescription(tr("The active segment's scales, from the finest to the whole image"));
  setWidgetResizable(true);
  setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  auto* content = new QWidget;
  content->setObjectName("treeContent");
  auto* layout = new QVBoxLayout(content);
  layout->setContentsMargins(0, 0, 4, 0);
  layout->setSpacing(LadderList::kRowSpacing);
  empty_ = new QLabel(tr("Tap an object: its scales, from the finest segment to the whole image, "
                         "appear here."));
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

void TreeBrowser::ensureWidgetRowVisible(const QRect& inList) {
  const QRect r = inList.translated(list_->pos());
  ensureVisible(r.center().x(), r.center().y(), 0, r.height() / 2 + LadderList::kRowSpacing);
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
    it = thumbnails_.emplace(node, detail::nodeThumbnail(*snapshot_, node, LadderList::kThumbnailSize)).first;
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
  std::vector<detail::Rung> rungs;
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
      detail::Rung r;
      r.title = n == tree.root() ? tr("Whole image") : tr("Scale %1/%2").arg(i + 1).arg(ladder_.size());
      r.detail = tr("%1% of image · sal. %2%")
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
