#pragma once
/// \file
/// \brief The tree browser: the ladder of scales of the active segment, from the finest segment
/// under its tap up to the whole image, each row with a thumbnail, its area and its PaTS
/// saliency; tapping a row jumps the active segment to that scale. The rows follow a change of
/// the selection 1 ms later on a timer (the changes of one pass coalesced), after the window's
/// repaint that shows it, so that the two do not hold the GUI thread in one go. GUI thread only.

#include <QScrollArea>
#include <cstdint>
#include <vector>

#include "pats/vision/partition_tree.hpp"

class QVBoxLayout;
class QLabel;

namespace pats::ui {

class OperatorController;
class LadderRow;

class TreeBrowser : public QScrollArea {
  Q_OBJECT

 public:
  /// `controller` is borrowed and must outlive the browser.
  explicit TreeBrowser(OperatorController& controller, QWidget* parent = nullptr);

  /// Nodes shown, finest first (empty without an active segment).
  const std::vector<vision::NodeId>& ladder() const { return ladder_; }
  /// The row widget of ladder index `i` (for tests and the scripted demo); nullptr if absent.
  QWidget* row(std::size_t i) const;

  QSize sizeHint() const override { return {300, 400}; }

 private:
  void scheduleRebuild();
  void rebuild();
  /// A new, polished, hidden row in rowWidgets_ (not yet in the layout).
  LadderRow* makeRow();

  OperatorController& controller_;
  QWidget* content_ = nullptr;
  QVBoxLayout* rows_ = nullptr;
  QLabel* empty_ = nullptr;
  std::vector<LadderRow*> rowWidgets_;  ///< kept; the first ladder_.size() are shown
  std::vector<vision::NodeId> ladder_;
  const void* snapshot_ = nullptr;
  std::uint64_t selectionRevision_ = 0;
  bool shown_ = false;
  bool rebuildPending_ = false;
};

}  // namespace pats::ui
