#pragma once
/// \file
/// \brief The tree browser: the ladder of scales of the active segment, from the finest segment
/// under its tap up to the whole image, each row with a thumbnail, its area and its PaTS
/// saliency; tapping a row (or Enter on the keyboard's row, Up / Down moving it) jumps the
/// active segment to that scale. The rows are one accessible list with an item per row.
///
/// The rows are painted by one widget (no widget or layout per row): a new selection costs a
/// copy of the ladder and a resize, and a paint draws only the rows in view, each thumbnail made
/// once per snapshot and node when it first comes into view. The rows follow a change of the
/// selection 1 ms later on a timer (the changes of one pass coalesced), after the window's
/// repaint that shows it, so that the two do not hold the GUI thread in one go. GUI thread only.

#include <QImage>
#include <QScrollArea>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "pats/vision/partition_tree.hpp"

class QLabel;

namespace pats::session {
struct Snapshot;
}

namespace pats::ui {

class OperatorController;
class LadderList;

class TreeBrowser : public QScrollArea {
  Q_OBJECT

 public:
  /// `controller` is borrowed and must outlive the browser.
  explicit TreeBrowser(OperatorController& controller, QWidget* parent = nullptr);
  ~TreeBrowser() override;

  /// Nodes shown, finest first (empty without an active segment).
  const std::vector<vision::NodeId>& ladder() const { return ladder_; }
  /// The widget the rows are painted on (for tests and the scripted demo: taps go to it).
  QWidget* rows() const;
  /// Ladder index `i`'s row in rows()' coordinates; empty if there is no such row.
  QRect rowRect(std::size_t i) const;
  /// Thumbnails made so far for the current snapshot (each once per node).
  std::size_t thumbnailsMade() const { return thumbnails_.size(); }

  QSize sizeHint() const override { return {300, 400}; }

 private:
  friend class LadderList;
  void scheduleRebuild();
  void rebuild();
  /// The thumbnail of ladder row `i` (made on first use for this snapshot).
  const QImage& thumbnail(std::size_t i);
  /// Scrolls so that `inList` (a rectangle of the rows' widget) is in view.
  void ensureWidgetRowVisible(const QRect& inList);

  OperatorController& controller_;
  LadderList* list_ = nullptr;
  QLabel* empty_ = nullptr;
  std::vector<vision::NodeId> ladder_;
  std::unordered_map<vision::NodeId, QImage> thumbnails_;  ///< of snapshot_'s nodes
  std::shared_ptr<const session::Snapshot> snapshot_;  ///< kept while its rows are shown
  std::uint64_t selectionRevision_ = 0;
  bool shown_ = false;
  bool rebuildPending_ = false;
};

}  // namespace pats::ui
