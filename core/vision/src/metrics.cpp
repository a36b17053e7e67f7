#include "pats/vision/metrics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pats::vision {

double fBeta(const Confusion& c, double betaSquared) {
  if (c.tp == 0) return 0.0;
  const double tp = static_cast<double>(c.tp);
  return (1 + betaSquared) * tp / ((1 + betaSquared) * tp + c.fp + betaSquared * c.fn);
}

double mcc(const Confusion& c) {
  const double tp = c.tp, fp = c.fp, tn = c.tn, fn = c.fn;
  const double den = (tp + fp) * (tp + fn) * (tn + fp) * (tn + fn);
  if (den <= 0) return 0.0;
  return (tp * tn - fp * fn) / std::sqrt(den);
}

ImageScores evaluateMap(const cv::Mat1b& map, const cv::Mat1b& gt) {
  if (map.empty() || gt.empty())
    throw std::invalid_argument("evaluateMap: empty map or ground truth");
  if (map.size() != gt.size()) {
    throw std::invalid_argument("evaluateMap: map " + std::to_string(map.cols) + "x" +
                                std::to_string(map.rows) + " differs from ground truth " +
                                std::to_string(gt.cols) + "x" + std::to_string(gt.rows));
  }
  constexpr uchar kForeground = 128;
  std::array<std::int64_t, kThresholds> fgHist{}, bgHist{};
  double absErr = 0;
  for (int y = 0; y < map.rows; ++y) {
    const uchar* m = map.ptr<uchar>(y);
    const uchar* g = gt.ptr<uchar>(y);
    for (int x = 0; x < map.cols; ++x) {
      const bool fg = g[x] >= kForeground;
      (fg ? fgHist : bgHist)[m[x]]++;
      absErr += std::abs(m[x] / 255.0 - g[x] / 255.0);
    }
  }
  std::int64_t fgTotal = 0, bgTotal = 0;
  for (int t = 0; t < kThresholds; ++t) {
    fgTotal += fgHist[t];
    bgTotal += bgHist[t];
  }
  if (fgTotal == 0)
    throw std::invalid_argument("evaluateMap: ground truth has no foreground pixel");

  ImageScores s;
  s.mae = absErr / (static_cast<double>(map.rows) * map.cols);
  // Predicted positive = map >= t: accumulate from the top threshold down.
  std::int64_t tp = 0, fp = 0;
  for (int t = kThresholds - 1; t >= 0; --t) {
    tp += fgHist[t];
    fp += bgHist[t];
    const Confusion c{tp, fp, bgTotal - fp, fgTotal - tp};
    s.bestFBeta = std::max(s.bestFBeta, fBeta(c));
    s.bestMcc = std::max(s.bestMcc, mcc(c));
    s.precision[t] = tp + fp > 0 ? static_cast<double>(tp) / (tp + fp) : 1.0;
    s.recall[t] = static_cast<double>(tp) / fgTotal;
  }
  return s;
}

}  // namespace pats::vision
