#pragma once
/// \file
/// \brief The interactive-segmentation protocol of ALGORITHMS.md §4: a simulated operator taps
/// until the selection matches a ground-truth mask, on PaTS (Selection) and, as the peer, on
/// OpenCV GrabCut. Pure computation; one call per object; calls may run in parallel threads.
///
/// Protocol. The first tap goes to the object's interior point farthest from its border (the
/// image border counts as border). Each further tap goes to the interior point farthest from
/// the border of the largest error region — the largest 8-connected component among the missed
/// pixels (false negatives) and the wrongly selected ones (false positives). On PaTS that tap
/// applies whichever refinement gives the highest IoU: add or subtract the most salient segment
/// at the tap, or the active part's up / down. When no single click improves the IoU, the
/// operator tries the shortest plan that does — add / subtract / down followed by presses of
/// down (narrowing a too-coarse segment to its child that holds the tap), up to `maxPlanClicks`
/// clicks, each click counted; when none helps the operator stops (NoC = cap). Optionally the
/// tree browser's scale jumps are allowed too (`useScaleLadder`). On GrabCut it paints a foreground disc (false
/// negative) or background disc (false positive) of `grabCutRadius` into the running GrabCut
/// mask and reruns `grabCutIterations` iterations from that mask (GC_INIT_WITH_MASK); pixels
/// never seeded start as "probably background". Every tap or refinement counts as one click.

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "pats/session/snapshot.hpp"

namespace pats::session {

inline constexpr int kDefaultMaxClicks = 20;
inline constexpr double kIou85 = 0.85;
inline constexpr double kIou90 = 0.90;
inline constexpr int kDefaultGrabCutRadius = 5;      ///< px, seed disc radius
inline constexpr int kDefaultGrabCutIterations = 5;
inline constexpr int kDefaultMaxPlanClicks = 6;  ///< a tap and up to five presses of down

struct ClickOptions {
  int maxClicks = kDefaultMaxClicks;  ///< cap of NoC
  double stopIou = kIou90;            ///< stop tapping once the IoU reaches this
  int maxPlanClicks = kDefaultMaxPlanClicks;  ///< longest refinement plan tried (PaTS)
  /// Also let the operator use the tree browser (OPERATOR_UI.md): one tap jumps the active part
  /// to any scale of its ladder, alone or right after an add / subtract at the tap. Off by
  /// default: the protocol of ALGORITHMS.md §4 names add / subtract / up / down only.
  bool useScaleLadder = false;
  int grabCutRadius = kDefaultGrabCutRadius;
  int grabCutIterations = kDefaultGrabCutIterations;
};

/// What happened on one object.
struct ClickTrace {
  std::vector<double> iou;          ///< IoU after each click (iou[0]: after the first tap)
  std::vector<cv::Point> taps;      ///< pixel of each click (u = column, v = row)
  /// "select", "add", "subtract", "up", "down", "scale" (tree-browser jump), "fg", "bg"
  std::vector<std::string> actions;

  /// Clicks until IoU >= threshold; `cap` when it is never reached within `cap` clicks.
  int clicksToReach(double threshold, int cap) const;
  double firstIou() const { return iou.empty() ? 0.0 : iou.front(); }
};

/// Means over objects (the figures `pats clicks` prints).
struct ClickSummary {
  int n = 0;               ///< objects
  double iou1 = 0;         ///< mean IoU after one tap
  double share1_85 = 0;    ///< share of objects with IoU >= 0.85 after one tap
  double noc85 = 0;        ///< mean clicks to IoU >= 0.85 (capped)
  double noc90 = 0;        ///< mean clicks to IoU >= 0.90 (capped)
};
ClickSummary summarize(const std::vector<ClickTrace>& traces, int cap = kDefaultMaxClicks);

/// Intersection over union of two binary masks (non-zero = inside) of one size; 1 when both are
/// empty. Throws std::invalid_argument when sizes differ.
double iou(const cv::Mat1b& a, const cv::Mat1b& b);

/// The pixel of `region` (non-zero = inside) farthest (L2) from every outside pixel and from the
/// image border; the first in raster order among ties. Throws std::invalid_argument when the
/// region is empty.
cv::Point farthestInteriorPoint(const cv::Mat1b& region);

/// Where the next corrective tap goes and whether it marks missed object (true) or wrongly
/// selected background (false); nullopt-like `found == false` when prediction equals truth.
struct CorrectiveTap {
  bool found = false;
  cv::Point pixel;
  bool foreground = false;
  int regionArea = 0;  ///< pixels of the chosen error region
};
CorrectiveTap nextCorrectiveTap(const cv::Mat1b& truth, const cv::Mat1b& predicted);

class SimulatedOperator {
 public:
  explicit SimulatedOperator(ClickOptions options = {}) : options_(options) {}
  const ClickOptions& options() const { return options_; }

  /// Runs the protocol on PaTS. `truth` (non-zero = object) must have the tree's size and at
  /// least one object pixel; throws std::invalid_argument otherwise.
  ClickTrace onPats(std::shared_ptr<const Snapshot> snapshot, const cv::Mat1b& truth) const;
  /// Runs the protocol on GrabCut over `image` (CV_8UC3, BGR). Same contract for `truth`.
  ClickTrace onGrabCut(const cv::Mat& image, const cv::Mat1b& truth) const;

 private:
  ClickOptions options_;
};

}  // namespace pats::session
