#include "pats/session/selection.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "pats/vision/saliency.hpp"

namespace pats::session {

namespace {

constexpr uchar kInside = 255;
/// Padding around the bounding box so contours of regions touching the box close properly.
constexpr int kOutlinePadding = 1;

/// Union of [b, e) into sorted, disjoint, non-adjacent intervals.
std::vector<LeafInterval> uniteInterval(const std::vector<LeafInterval>& in, LeafInterval add) {
  std::vector<LeafInterval> out;
  out.reserve(in.size() + 1);
  std::size_t i = 0;
  while (i < in.size() && in[i].end < add.begin) out.push_back(in[i++]);
  while (i < in.size() && in[i].begin <= add.end) {
    add.begin = std::min(add.begin, in[i].begin);
    add.end = std::max(add.end, in[i].end);
    ++i;
  }
  out.push_back(add);
  while (i < in.size()) out.push_back(in[i++]);
  return out;
}

/// Difference in \ [b, e); keeps the list sorted, disjoint and non-adjacent.
std::vector<LeafInterval> subtractInterval(const std::vector<LeafInterval>& in, LeafInterval cut) {
  std::vector<LeafInterval> out;
  out.reserve(in.size() + 1);
  for (const LeafInterval& iv : in) {
    if (iv.end <= cut.begin || iv.begin >= cut.end) {
      out.push_back(iv);
      continue;
    }
    if (iv.begin < cut.begin) out.push_back({iv.begin, cut.begin});
    if (iv.end > cut.end) out.push_back({cut.end, iv.end});
  }
  return out;
}

std::string describeSize(const vision::PartitionTree& tree) {
  std::ostringstream os;
  os << tree.width() << "x" << tree.height();
  return os.str();
}

}  // namespace

const char* toString(SelectionMode mode) {
  switch (mode) {
    case SelectionMode::kSelect:
      return "select";
    case SelectionMode::kAdd:
      return "add";
    case SelectionMode::kSubtract:
      return "subtract";
  }
  return "unknown";
}

std::string formatPixel(int u, int v) {
  std::ostringstream os;
  os << "(" << u << ", " << v << ")";
  return os.str();
}

Selection::Selection(std::shared_ptr<const Snapshot> snapshot) : snapshot_(std::move(snapshot)) {
  if (!snapshot_) throw std::invalid_argument("Selection: the snapshot is null");
  tree_ = &snapshot_->tree;
  if (tree_->nodeCount() == 0 || tree_->leafCount() == 0)
    throw std::invalid_argument("Selection: the snapshot's tree is empty");
  if (static_cast<int>(snapshot_->saliency.mostSalient.size()) != tree_->nodeCount())
    throw std::invalid_argument("Selection: the saliency does not belong to the tree (" +
                                std::to_string(snapshot_->saliency.mostSalient.size()) +
                                " values for " + std::to_string(tree_->nodeCount()) + " nodes)");
  const std::vector<vision::NodeId>& order = tree_->leafOrder();
  prefixArea_.assign(order.size() + 1, 0.0);
  for (std::size_t r = 0; r < order.size(); ++r)
    prefixArea_[r + 1] = prefixArea_[r] + tree_->area(order[r]);
}

// ---------------------------------------------------------------------------------------------
// Edits

Selection::Candidate Selection::tapCandidate(SelectionMode mode, int u, int v) const {
  Candidate c;
  const vision::NodeId node = vision::mostSalientAt(*tree_, snapshot_->saliency, u, v);
  if (node == vision::kNoNode) {
    c.error = EditError::kOutsideImage;
    c.message = "tap at " + formatPixel(u, v) + " is outside the " + describeSize(*tree_) +
                " image";
    return c;
  }
  c.node = node;
  const Part part{node, mode == SelectionMode::kSubtract, cv::Point(u, v)};
  switch (mode) {
    case SelectionMode::kSelect:
      c.state.parts = {part};
      c.state.active = 0;
      c.message = "select segment at " + formatPixel(u, v);
      return c;
    case SelectionMode::kAdd:
      c.state = state_;
      c.state.parts.push_back(part);
      c.state.active = c.state.parts.size() - 1;
      c.message = "add part at " + formatPixel(u, v);
      return c;
    case SelectionMode::kSubtract:
      if (empty()) {
        c.error = EditError::kNothingSelected;
        c.message = "nothing is selected to subtract from";
        return c;
      }
      c.state = state_;
      c.state.parts.push_back(part);
      c.state.active = c.state.parts.size() - 1;
      c.message = "subtract part at " + formatPixel(u, v);
      return c;
  }
  c.error = EditError::kOutsideImage;
  c.message = "unknown selection mode";
  return c;
}

EditResult Selection::commit(Candidate candidate) {
  if (candidate.error != EditError::kNone) return {candidate.error, std::move(candidate.message)};
  undo_.push_back({state_, candidate.state, candidate.message});
  redo_.clear();
  applyState(std::move(candidate.state));
  return {EditError::kNone, std::move(candidate.message)};
}

EditResult Selection::tap(int u, int v) { return commit(tapCandidate(mode_, u, v)); }
EditResult Selection::select(int u, int v) {
  return commit(tapCandidate(SelectionMode::kSelect, u, v));
}
EditResult Selection::add(int u, int v) { return commit(tapCandidate(SelectionMode::kAdd, u, v)); }
EditResult Selection::subtract(int u, int v) {
  return commit(tapCandidate(SelectionMode::kSubtract, u, v));
}

EditResult Selection::up() {
  if (!state_.active) return {EditError::kNothingSelected, "there is no active segment to scale up"};
  const Part& part = state_.parts[*state_.active];
  const vision::NodeId parent = tree_->parent(part.node);
  if (parent == vision::kNoNode)
    return {EditError::kAtRoot, "the active segment is already the whole image"};
  Candidate c;
  c.state = state_;
  c.state.parts[*state_.active].node = parent;
  c.message = "scale up";
  return commit(std::move(c));
}

EditResult Selection::down() {
  if (!state_.active)
    return {EditError::kNothingSelected, "there is no active segment to scale down"};
  const Part& part = state_.parts[*state_.active];
  if (tree_->isLeaf(part.node))
    return {EditError::kAtLeaf, "the active segment is already an atomic segment"};
  const vision::NodeId leaf = tree_->leafAt(part.tap.x, part.tap.y);
  vision::NodeId next = vision::kNoNode;
  for (vision::NodeId child : tree_->children(part.node))
    if (child != vision::kNoNode && tree_->contains(child, leaf)) next = child;
  if (next == vision::kNoNode)  // cannot happen for parts made by taps; guards foreign trees
    return {EditError::kNotOnLadder, "the tap of the active segment lies in neither child"};
  Candidate c;
  c.state = state_;
  c.state.parts[*state_.active].node = next;
  c.message = "scale down";
  return commit(std::move(c));
}

EditResult Selection::jumpToScale(vision::NodeId node) {
  if (!state_.active) return {EditError::kNothingSelected, "there is no active segment"};
  const Part& part = state_.parts[*state_.active];
  const vision::NodeId leaf = tree_->leafAt(part.tap.x, part.tap.y);
  if (!tree_->valid(node) || !tree_->contains(node, leaf))
    return {EditError::kNotOnLadder, "node " + std::to_string(node) +
                                         " does not contain the active segment's tap " +
                                         formatPixel(part.tap.x, part.tap.y)};
  Candidate c;
  c.state = state_;
  c.state.parts[*state_.active].node = node;
  std::ostringstream os;
  os << "jump to segment of " << static_cast<long long>(tree_->area(node)) << " px";
  c.message = os.str();
  return commit(std::move(c));
}

EditResult Selection::removeActive() {
  if (!state_.active) return {EditError::kNothingSelected, "there is no active segment to delete"};
  const Part part = state_.parts[*state_.active];
  Candidate c;
  c.state = state_;
  c.state.parts.erase(c.state.parts.begin() + static_cast<std::ptrdiff_t>(*state_.active));
  c.state.active = c.state.parts.empty() ? std::nullopt
                                         : std::optional<std::size_t>(c.state.parts.size() - 1);
  c.message = std::string(part.subtract ? "delete subtracted part at " : "delete part at ") +
              formatPixel(part.tap.x, part.tap.y);
  return commit(std::move(c));
}

EditResult Selection::reset() {
  if (state_.parts.empty())
    return {EditError::kNothingSelected, "the selection is already empty"};
  Candidate c;
  c.message = "reset selection";
  return commit(std::move(c));
}

EditResult Selection::undo() {
  if (undo_.empty()) return {EditError::kNothingToUndo, "nothing to undo"};
  Edit edit = std::move(undo_.back());
  undo_.pop_back();
  applyState(edit.before);
  std::string description = edit.description;
  redo_.push_back(std::move(edit));
  return {EditError::kNone, std::move(description)};
}

EditResult Selection::redo() {
  if (redo_.empty()) return {EditError::kNothingToRedo, "nothing to redo"};
  Edit edit = std::move(redo_.back());
  redo_.pop_back();
  applyState(edit.after);
  std::string description = edit.description;
  undo_.push_back(std::move(edit));
  return {EditError::kNone, std::move(description)};
}

std::optional<std::string> Selection::undoDescription() const {
  if (undo_.empty()) return std::nullopt;
  return undo_.back().description;
}

std::optional<std::string> Selection::redoDescription() const {
  if (redo_.empty()) return std::nullopt;
  return redo_.back().description;
}

std::vector<std::string> Selection::history() const {
  std::vector<std::string> out;
  out.reserve(undo_.size());
  for (const Edit& e : undo_) out.push_back(e.description);
  return out;
}

void Selection::applyState(State state) {
  state_ = std::move(state);
  Derived d = derive(state_);
  intervals_ = std::move(d.intervals);
  cover_ = std::move(d.cover);
  area_ = d.area;
  box_ = d.box;
  ++revision_;
}

Selection::Derived Selection::derive(const State& state) const {
  Derived d;
  for (const Part& part : state.parts) {
    const auto [begin, end] = tree_->leafRange(part.node);
    d.intervals = part.subtract ? subtractInterval(d.intervals, {begin, end}) : uniteInterval(d.intervals, {begin, end});
  }
  const std::vector<vision::NodeId>& order = tree_->leafOrder();
  for (const LeafInterval& iv : d.intervals) {
    d.area += prefixArea_[iv.end] - prefixArea_[iv.begin];
    // Greedy maximal cover: climb from the interval's first uncovered leaf while the parent's
    // leaves stay inside the interval. Subtrees are contiguous in leafOrder, so this is exact.
    int r = iv.begin;
    while (r < iv.end) {
      vision::NodeId n = order[r];
      for (vision::NodeId p = tree_->parent(n); p != vision::kNoNode; p = tree_->parent(n)) {
        const auto [pb, pe] = tree_->leafRange(p);
        if (pb < iv.begin || pe > iv.end) break;
        n = p;
      }
      d.cover.push_back(n);
      d.box = d.box.empty() ? tree_->boundingBox(n) : (d.box | tree_->boundingBox(n));
      r = tree_->leafRange(n).second;
    }
  }
  return d;
}

// ---------------------------------------------------------------------------------------------
// Queries

Preview Selection::preview(SelectionMode mode, int u, int v) const {
  Candidate c = tapCandidate(mode, u, v);
  Preview p;
  p.error = c.error;
  p.mode = mode;
  p.node = c.node;
  p.description = c.message;
  if (c.error != EditError::kNone) return p;
  const Derived d = derive(c.state);
  p.area = d.area;
  p.boundingBox = d.box;
  return p;
}

cv::Mat1b Selection::previewMask(int u, int v) const {
  Candidate c = tapCandidate(mode_, u, v);
  if (c.error != EditError::kNone) return {};
  const Derived d = derive(c.state);
  cv::Mat1b out;
  paintInto(d.intervals, d.box, out);
  return out;
}

vision::NodeId Selection::activeNode() const {
  return state_.active ? state_.parts[*state_.active].node : vision::kNoNode;
}

std::vector<vision::NodeId> Selection::scaleLadder() const {
  if (!state_.active) return {};
  const Part& part = state_.parts[*state_.active];
  return tree_->pathToRoot(tree_->leafAt(part.tap.x, part.tap.y));
}

void Selection::paintInto(const std::vector<LeafInterval>& intervals, const cv::Rect& box,
                          cv::Mat1b& out) const {
  out.create(tree_->height(), tree_->width());
  out.setTo(0);
  if (intervals.empty()) return;
  // One lookup per pixel of the bounding box: leaf → inside?
  std::vector<uchar> lut(static_cast<std::size_t>(tree_->leafCount()), 0);
  const std::vector<vision::NodeId>& order = tree_->leafOrder();
  for (const LeafInterval& iv : intervals)
    for (int r = iv.begin; r < iv.end; ++r) lut[static_cast<std::size_t>(order[r])] = kInside;
  const cv::Mat1i& labels = tree_->leafLabels();
  for (int y = box.y; y < box.y + box.height; ++y) {
    const int* lab = labels.ptr<int>(y);
    uchar* o = out.ptr<uchar>(y);
    for (int x = box.x; x < box.x + box.width; ++x) o[x] = lut[static_cast<std::size_t>(lab[x])];
  }
}

cv::Mat1b Selection::mask() const {
  cv::Mat1b out;
  paintInto(intervals_, box_, out);
  return out;
}

void Selection::maskInto(cv::Mat1b& out) const { paintInto(intervals_, box_, out); }

std::vector<std::vector<cv::Point>> Selection::outline() const {
  std::vector<std::vector<cv::Point>> contours;
  if (intervals_.empty()) return contours;
  const cv::Mat1b full = mask();
  cv::Mat1b padded(box_.height + 2 * kOutlinePadding, box_.width + 2 * kOutlinePadding, uchar{0});
  full(box_).copyTo(padded(cv::Rect(kOutlinePadding, kOutlinePadding, box_.width, box_.height)));
  cv::findContours(padded, contours, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE,
                   box_.tl() - cv::Point(kOutlinePadding, kOutlinePadding));
  return contours;
}

bool Selection::contains(int u, int v) const {
  const vision::NodeId leaf = tree_->leafAt(u, v);
  if (leaf == vision::kNoNode) return false;
  const int rank = tree_->leafRank(leaf);
  auto it = std::upper_bound(intervals_.begin(), intervals_.end(), rank,
                             [](int r, const LeafInterval& iv) { return r < iv.end; });
  return it != intervals_.end() && it->begin <= rank;
}

}  // namespace pats::session
