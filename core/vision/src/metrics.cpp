#include "pats/vision/metrics.hpp"

#include <algorithm>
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

double fBeta(double precision, double recall, double betaSquared) {
  const double den = betaSquared * precision + recall;
  return den > 0 ? (1 + betaSquared) * precision * recall / den : 0.0;
}

void BenchmarkScores::add(const ImageScores& s) {
  ++n_;
  fBeta_ += s.bestFBeta;
  mcc_ += s.bestMcc;
  mae_ += s.mae;
  for (int t = 0; t < kThresholds; ++t) {
    // Recall 0 means no true positive: precision 0 or, with nothing predicted, undefined.
    precision_[t] += s.recall[t] > 0 ? s.precision[t] : 0.0;
    recall_[t] += s.recall[t];
  }
}

double BenchmarkScores::meanFBeta() const { return n_ > 0 ? fBeta_ / n_ : 0.0; }
double BenchmarkScores::meanMcc() const { return n_ > 0 ? mcc_ / n_ : 0.0; }
double BenchmarkScores::meanMae() const { return n_ > 0 ? mae_ / n_ : 0.0; }

std::array<double, kThresholds> BenchmarkScores::meanPrecision() const {
  std::array<double, kThresholds> p{};
  for (int t = 0; t < kThresholds && n_ > 0; ++t) p[t] = precision_[t] / n_;
  return p;
}

std::array<double, kThresholds> BenchmarkScores::meanRecall() const {
  std::array<double, kThresholds> r{};
  for (int t = 0; t < kThresholds && n_ > 0; ++t) r[t] = recall_[t] / n_;
  return r;
}

double BenchmarkScores::maxFBeta() const {
  const auto p = meanPrecision(), r = meanRecall();
  double best = 0;
  for (int t = 0; t < kThresholds; ++t) best = std::max(best, fBeta(p[t], r[t]));
  return best;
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
