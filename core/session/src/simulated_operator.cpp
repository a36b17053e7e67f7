#include "pats/session/simulated_operator.hpp"

#include <algorithm>
#include <functional>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "pats/session/selection.hpp"

namespace pats::session {

namespace {

constexpr uchar kOn = 255;
constexpr int kConnectivity = 8;
/// A zero frame around a region so that the image border counts as border.
constexpr int kBorderFrame = 1;

void requireTruth(const cv::Mat1b& truth, cv::Size size) {
  if (truth.empty()) throw std::invalid_argument("the ground-truth mask is empty");
  if (truth.size() != size)
    throw std::invalid_argument("the ground-truth mask is " + std::to_string(truth.cols) + "x" +
                                std::to_string(truth.rows) + " but the image is " +
                                std::to_string(size.width) + "x" + std::to_string(size.height));
  if (cv::countNonZero(truth) == 0)
    throw std::invalid_argument("the ground-truth mask has no object pixel");
}

struct Component {
  int area = 0;
  cv::Mat1b region;  ///< the component within `box`
  cv::Rect box;
};

Component largestComponent(const cv::Mat1b& mask) {
  Component best;
  if (cv::countNonZero(mask) == 0) return best;
  cv::Mat1i labels, stats;
  cv::Mat centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, kConnectivity,
                                                 CV_32S);
  int bestLabel = 0;
  for (int k = 1; k < n; ++k) {
    const int area = stats(k, cv::CC_STAT_AREA);
    if (area > best.area) {
      best.area = area;
      bestLabel = k;
    }
  }
  best.box = cv::Rect(stats(bestLabel, cv::CC_STAT_LEFT), stats(bestLabel, cv::CC_STAT_TOP),
                      stats(bestLabel, cv::CC_STAT_WIDTH), stats(bestLabel, cv::CC_STAT_HEIGHT));
  best.region = labels(best.box) == bestLabel;
  return best;
}

}  // namespace

int ClickTrace::clicksToReach(double threshold, int cap) const {
  for (std::size_t i = 0; i < iou.size() && static_cast<int>(i) < cap; ++i)
    if (iou[i] >= threshold) return static_cast<int>(i) + 1;
  return cap;
}

ClickSummary summarize(const std::vector<ClickTrace>& traces, int cap) {
  ClickSummary s;
  s.n = static_cast<int>(traces.size());
  if (traces.empty()) return s;
  for (const ClickTrace& t : traces) {
    s.iou1 += t.firstIou();
    s.share1_85 += t.firstIou() >= kIou85 ? 1.0 : 0.0;
    s.noc85 += t.clicksToReach(kIou85, cap);
    s.noc90 += t.clicksToReach(kIou90, cap);
  }
  const double n = static_cast<double>(s.n);
  s.iou1 /= n;
  s.share1_85 /= n;
  s.noc85 /= n;
  s.noc90 /= n;
  return s;
}

double iou(const cv::Mat1b& a, const cv::Mat1b& b) {
  if (a.size() != b.size()) throw std::invalid_argument("iou: the masks differ in size");
  const cv::Mat1b ia = a > 0, ib = b > 0;
  const int inter = cv::countNonZero(ia & ib);
  const int uni = cv::countNonZero(ia | ib);
  return uni == 0 ? 1.0 : static_cast<double>(inter) / uni;
}

cv::Point farthestInteriorPoint(const cv::Mat1b& region) {
  if (region.empty() || cv::countNonZero(region) == 0)
    throw std::invalid_argument("farthestInteriorPoint: the region is empty");
  cv::Mat1b framed;
  cv::copyMakeBorder(region > 0, framed, kBorderFrame, kBorderFrame, kBorderFrame, kBorderFrame,
                     cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat1f dist;
  cv::distanceTransform(framed, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  // Scan for the first maximum in raster order (minMaxLoc does not promise an order).
  float best = -1.0f;
  cv::Point at;
  for (int y = 0; y < region.rows; ++y) {
    const float* row = dist.ptr<float>(y + kBorderFrame) + kBorderFrame;
    for (int x = 0; x < region.cols; ++x)
      if (row[x] > best) {
        best = row[x];
        at = cv::Point(x, y);
      }
  }
  return at;
}

CorrectiveTap nextCorrectiveTap(const cv::Mat1b& truth, const cv::Mat1b& predicted) {
  if (truth.size() != predicted.size())
    throw std::invalid_argument("nextCorrectiveTap: the masks differ in size");
  const cv::Mat1b t = truth > 0, p = predicted > 0;
  const Component missed = largestComponent(t & ~p);
  const Component extra = largestComponent(p & ~t);
  CorrectiveTap tap;
  if (missed.area == 0 && extra.area == 0) return tap;
  const bool foreground = missed.area >= extra.area;
  const Component& c = foreground ? missed : extra;
  tap.found = true;
  tap.foreground = foreground;
  tap.regionArea = c.area;
  tap.pixel = farthestInteriorPoint(c.region) + c.box.tl();
  return tap;
}

ClickTrace SimulatedOperator::onPats(std::shared_ptr<const Snapshot> snapshot,
                                     const cv::Mat1b& truth) const {
  if (!snapshot) throw std::invalid_argument("onPats: the snapshot is null");
  const vision::PartitionTree& tree = snapshot->tree;
  requireTruth(truth, cv::Size(tree.width(), tree.height()));

  // Object pixels per leaf, summed along leafOrder(): the IoU of any selection then costs one
  // subtraction per leaf interval.
  std::vector<double> objectPixels(static_cast<std::size_t>(tree.leafCount()), 0.0);
  const cv::Mat1i& labels = tree.leafLabels();
  for (int y = 0; y < truth.rows; ++y) {
    const uchar* t = truth.ptr<uchar>(y);
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < truth.cols; ++x)
      if (t[x]) objectPixels[static_cast<std::size_t>(l[x])] += 1.0;
  }
  const std::vector<vision::NodeId>& order = tree.leafOrder();
  std::vector<double> prefix(order.size() + 1, 0.0);
  for (std::size_t r = 0; r < order.size(); ++r)
    prefix[r + 1] = prefix[r] + objectPixels[static_cast<std::size_t>(order[r])];
  const double objectArea = prefix.back();
  const auto score = [&](const Selection& s) {
    double inter = 0;
    for (const LeafInterval& iv : s.leafIntervals()) inter += prefix[iv.end] - prefix[iv.begin];
    return inter / (objectArea + s.area() - inter);
  };

  ClickTrace trace;
  Selection selection(std::move(snapshot));
  const cv::Point start = farthestInteriorPoint(truth);
  selection.select(start.x, start.y);
  trace.taps.push_back(start);
  trace.actions.emplace_back("select");
  trace.iou.push_back(score(selection));

  // A refinement is a first edit at the tap followed by `downs` presses of down (each one click):
  // a tap that picks too coarse a segment is narrowed to the child holding the tap.
  struct Step {
    const char* name;
    std::function<EditResult(Selection&, cv::Point)> apply;
  };
  const Step firsts[] = {
      {"add", [](Selection& s, cv::Point p) { return s.add(p.x, p.y); }},
      {"subtract", [](Selection& s, cv::Point p) { return s.subtract(p.x, p.y); }},
      {"up", [](Selection& s, cv::Point) { return s.up(); }},
      {"down", [](Selection& s, cv::Point) { return s.down(); }},
  };
  const auto isUp = [&](const Step& f) { return &f == &firsts[2]; };
  // Applies `first` and `downs` downs; fills the IoU after each click; undoes everything.
  // False when an edit is refused.
  const auto tryPlan = [&](const Step& first, int downs, cv::Point p, std::vector<double>& ious) {
    ious.clear();
    int applied = 0;
    bool ok = static_cast<bool>(first.apply(selection, p));
    if (ok) {
      ++applied;
      ious.push_back(score(selection));
    }
    for (int d = 0; ok && d < downs; ++d) {
      ok = static_cast<bool>(selection.down());
      if (ok) {
        ++applied;
        ious.push_back(score(selection));
      }
    }
    for (int k = 0; k < applied; ++k) selection.undo();
    return ok;
  };

  cv::Mat1b predicted;
  std::vector<double> ious, bestIous;
  while (static_cast<int>(trace.iou.size()) < options_.maxClicks &&
         trace.iou.back() < options_.stopIou) {
    selection.maskInto(predicted);
    const CorrectiveTap tap = nextCorrectiveTap(truth, predicted);
    if (!tap.found) break;
    // The shortest plan that improves the IoU, and among those the best one.
    const Step* best = nullptr;
    int bestDowns = 0;
    vision::NodeId bestJump = vision::kNoNode;  // a tree-browser jump ends the plan
    bool found = false;
    const int clicksLeft = options_.maxClicks - static_cast<int>(trace.iou.size());
    for (int length = 1; length <= std::min(options_.maxPlanClicks, clicksLeft) && !found;
         ++length) {
      double bestScore = trace.iou.back();
      const auto consider = [&](const Step* first, int downs, vision::NodeId jump) {
        if (ious.back() <= bestScore) return;
        bestScore = ious.back();
        best = first;
        bestDowns = downs;
        bestJump = jump;
        bestIous = ious;
        found = true;
      };
      for (const Step& first : firsts) {
        if (length > 1 && isUp(first)) continue;  // up then down is where we were
        if (tryPlan(first, length - 1, tap.pixel, ious)) consider(&first, length - 1, vision::kNoNode);
      }
      if (!options_.useScaleLadder || length > 2) continue;
      // Tree browser: one tap jumps the active part to any scale of its ladder; after an add /
      // subtract at the tap that is the ladder of the new part.
      for (const Step* first : {static_cast<const Step*>(nullptr), &firsts[0], &firsts[1]}) {
        if ((first == nullptr) != (length == 1)) continue;
        const double before = first ? 0.0 : trace.iou.back();
        if (first && !first->apply(selection, tap.pixel)) continue;
        const double afterFirst = first ? score(selection) : before;
        for (vision::NodeId node : selection.scaleLadder()) {
          if (node == selection.activeNode() || !selection.jumpToScale(node)) continue;
          ious.assign(first ? 1 : 0, afterFirst);
          ious.push_back(score(selection));
          selection.undo();
          consider(first, 0, node);
        }
        if (first) selection.undo();
      }
    }
    // No plan helps: the greedy operator is stuck and further taps would repeat this one.
    if (!found) break;
    if (best) {
      best->apply(selection, tap.pixel);
      trace.taps.push_back(tap.pixel);
      trace.actions.emplace_back(best->name);
    }
    for (int d = 0; d < bestDowns; ++d) {
      selection.down();
      trace.taps.push_back(tap.pixel);
      trace.actions.emplace_back("down");
    }
    if (bestJump != vision::kNoNode) {
      selection.jumpToScale(bestJump);
      trace.taps.push_back(tap.pixel);
      trace.actions.emplace_back("scale");
    }
    trace.iou.insert(trace.iou.end(), bestIous.begin(), bestIous.end());
  }
  return trace;
}

ClickTrace SimulatedOperator::onGrabCut(const cv::Mat& image, const cv::Mat1b& truth) const {
  if (image.empty() || image.type() != CV_8UC3)
    throw std::invalid_argument("onGrabCut: the image must be 8-bit BGR");
  requireTruth(truth, image.size());
  cv::Mat1b gc(image.size(), static_cast<uchar>(cv::GC_PR_BGD));
  cv::Mat bgdModel, fgdModel;
  cv::Mat1b predicted(image.size(), uchar{0});
  ClickTrace trace;
  cv::Point tap = farthestInteriorPoint(truth);
  bool foreground = true;
  for (;;) {
    cv::circle(gc, tap, options_.grabCutRadius,
               cv::Scalar(foreground ? cv::GC_FGD : cv::GC_BGD), cv::FILLED);
    try {
      cv::grabCut(image, gc, cv::Rect(), bgdModel, fgdModel, options_.grabCutIterations,
                  cv::GC_INIT_WITH_MASK);
    } catch (const cv::Exception&) {
      // GrabCut refuses a mask without background or foreground samples; the seeds stand alone.
    }
    // GC_FGD (1) and GC_PR_FGD (3) are the odd labels.
    cv::Mat1b odd = gc & 1;
    predicted = odd * kOn;
    trace.taps.push_back(tap);
    trace.actions.emplace_back(foreground ? "fg" : "bg");
    trace.iou.push_back(iou(truth, predicted));
    if (static_cast<int>(trace.iou.size()) >= options_.maxClicks ||
        trace.iou.back() >= options_.stopIou)
      break;
    const CorrectiveTap next = nextCorrectiveTap(truth, predicted);
    if (!next.found) break;
    tap = next.pixel;
    foreground = next.foreground;
  }
  return trace;
}

}  // namespace pats::session
