#pragma once
/// \file
/// \brief The operator's selection on one snapshot: tap, add, subtract, up, down, delete, reset,
/// undo / redo, and its outputs (mask, bounding box, outline, area, nodes).
///
/// Coordinates are pixels of the snapshot's image: u = column, v = row, origin top-left.
/// A Selection is a plain value owned by one thread (the GUI thread or a worker); it is not
/// thread-safe, but it only reads the shared, immutable Snapshot.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "pats/session/snapshot.hpp"
#include "pats/vision/partition_tree.hpp"

namespace pats::session {

/// What a plain tap does (the tool chosen in the UI).
enum class SelectionMode {
  kSelect,    ///< start over: the most salient segment at the tap becomes the whole selection
  kAdd,       ///< union with the most salient segment at the tap
  kSubtract,  ///< remove the most salient segment at the tap
};
const char* toString(SelectionMode mode);

/// One layer of the selection. Parts are applied in order: an added part sets its pixels, a
/// subtracted part clears them, so a later part wins where two overlap.
struct Part {
  vision::NodeId node = vision::kNoNode;
  bool subtract = false;  ///< false: the part adds its pixels; true: it removes them
  cv::Point tap;          ///< the tap that created the part; `down` follows it
  bool operator==(const Part&) const = default;
};

/// Why an edit was refused. A refused edit changes nothing and is not recorded for undo.
enum class EditError {
  kNone,
  kOutsideImage,     ///< the tap is not on the image
  kNothingSelected,  ///< subtract / delete / reset / up / down with an empty selection
  kAtRoot,           ///< up from the whole image
  kAtLeaf,           ///< down from an atomic segment
  kNotOnLadder,      ///< jumpToScale to a node that does not contain the active part's tap
  kNothingToUndo,
  kNothingToRedo,
};

struct EditResult {
  EditError error = EditError::kNone;
  /// On success the edit's description ("add part at (212, 140)"), otherwise the reason.
  std::string message;
  bool ok() const { return error == EditError::kNone; }
  explicit operator bool() const { return ok(); }
};

/// Half-open range [begin, end) of the tree's leafOrder() (depth-first leaf ranks).
struct LeafInterval {
  int begin = 0;
  int end = 0;
  bool operator==(const LeafInterval&) const = default;
};

/// What a tap at a pixel would do in the current mode, without doing it.
struct Preview {
  EditError error = EditError::kNone;
  SelectionMode mode = SelectionMode::kSelect;
  vision::NodeId node = vision::kNoNode;  ///< the segment the tap would pick
  double area = 0;                        ///< pixels selected after the tap
  cv::Rect boundingBox;                   ///< of the selection after the tap
  std::string description;                ///< what the edit would be called
  bool ok() const { return error == EditError::kNone; }
};

class Selection {
 public:
  /// An empty selection on `snapshot` (must be non-null). Throws std::invalid_argument when the
  /// snapshot is null or its saliency does not cover the tree.
  explicit Selection(std::shared_ptr<const Snapshot> snapshot);

  const Snapshot& snapshot() const { return *snapshot_; }
  const std::shared_ptr<const Snapshot>& sharedSnapshot() const { return snapshot_; }

  // --- edits (each one undoable; a refused edit returns the reason and changes nothing) ---

  void setMode(SelectionMode mode) { mode_ = mode; }  ///< UI state, not an edit
  SelectionMode mode() const { return mode_; }
  /// A tap in the current mode.
  EditResult tap(int u, int v);
  /// Start over with the most salient segment at (u, v).
  EditResult select(int u, int v);
  /// Add the most salient segment at (u, v) as a new part (on an empty selection the result
  /// equals select()).
  EditResult add(int u, int v);
  /// Subtract the most salient segment at (u, v); refused on an empty selection.
  EditResult subtract(int u, int v);
  /// Active part → its parent (coarser).
  EditResult up();
  /// Active part → its child that contains the tap that created the part (finer).
  EditResult down();
  /// Active part → `node`, which must contain the active part's tap (the tree browser's ladder).
  EditResult jumpToScale(vision::NodeId node);
  /// Remove the active part; the previous part (if any) becomes active.
  EditResult removeActive();
  /// Clear the selection.
  EditResult reset();
  EditResult undo();
  EditResult redo();

  bool canUndo() const { return !undo_.empty(); }
  bool canRedo() const { return !redo_.empty(); }
  /// Description of the edit undo() would revert (for its tooltip).
  std::optional<std::string> undoDescription() const;
  std::optional<std::string> redoDescription() const;
  /// Descriptions of the applied edits, oldest first.
  std::vector<std::string> history() const;
  /// Increments on every applied edit, undo and redo: a cheap "has it changed" check.
  std::uint64_t revision() const { return revision_; }

  // --- queries (none mutates) ---

  /// What a tap at (u, v) would do in the current mode (or in `mode`).
  Preview preview(int u, int v) const { return preview(mode_, u, v); }
  Preview preview(SelectionMode mode, int u, int v) const;
  /// The selection's mask after a tap at (u, v) in the current mode; empty Mat when refused.
  cv::Mat1b previewMask(int u, int v) const;

  bool empty() const { return intervals_.empty(); }
  const std::vector<Part>& parts() const { return state_.parts; }
  /// Index into parts() of the active segment; nullopt when there is none.
  std::optional<std::size_t> activeIndex() const { return state_.active; }
  /// Node of the active segment; kNoNode when there is none.
  vision::NodeId activeNode() const;
  /// The tree browser's ladder: the active part's tap leaf up to the root (finest first);
  /// empty without an active part.
  std::vector<vision::NodeId> scaleLadder() const;

  /// Binary mask (255 inside), the image's size. O(pixels of the bounding box + leaves).
  cv::Mat1b mask() const;
  /// Same, written into `out` (reallocated only when its size or type differs).
  void maskInto(cv::Mat1b& out) const;
  /// Smallest rectangle holding every selected pixel; empty when nothing is selected.
  cv::Rect boundingBox() const { return box_; }
  /// Boundaries of the selected region (outer borders and holes), pixel coordinates.
  std::vector<std::vector<cv::Point>> outline() const;
  /// Selected pixels.
  double area() const { return area_; }
  /// The fewest tree nodes whose union is the selection (maximal fully selected subtrees),
  /// in depth-first order.
  const std::vector<vision::NodeId>& nodes() const { return cover_; }
  /// The selection as sorted, disjoint, non-adjacent ranges of the tree's leafOrder().
  const std::vector<LeafInterval>& leafIntervals() const { return intervals_; }
  /// True when pixel (u, v) is selected (false outside the image).
  bool contains(int u, int v) const;

 private:
  struct State {
    std::vector<Part> parts;
    std::optional<std::size_t> active;
  };
  struct Derived {
    std::vector<LeafInterval> intervals;
    std::vector<vision::NodeId> cover;
    double area = 0;
    cv::Rect box;
  };
  struct Edit {
    State before;
    State after;
    std::string description;
  };
  struct Candidate {
    EditError error = EditError::kNone;
    std::string message;  ///< description or reason
    State state;
    vision::NodeId node = vision::kNoNode;
  };

  Candidate tapCandidate(SelectionMode mode, int u, int v) const;
  EditResult commit(Candidate candidate);
  Derived derive(const State& state) const;
  void paintInto(const std::vector<LeafInterval>& intervals, const cv::Rect& box,
                 cv::Mat1b& out) const;
  void applyState(State state);

  std::shared_ptr<const Snapshot> snapshot_;
  const vision::PartitionTree* tree_ = nullptr;
  std::vector<double> prefixArea_;  ///< Σ leaf area over leafOrder()[0, r)
  SelectionMode mode_ = SelectionMode::kSelect;
  State state_;
  std::vector<LeafInterval> intervals_;
  std::vector<vision::NodeId> cover_;
  double area_ = 0;
  cv::Rect box_;
  std::vector<Edit> undo_, redo_;
  std::uint64_t revision_ = 0;
};

/// Describes a pixel as the edit descriptions do: "(212, 140)".
std::string formatPixel(int u, int v);

}  // namespace pats::session
