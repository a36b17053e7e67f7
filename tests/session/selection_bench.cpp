// Speed of the operator's edits on a 640×480 tree (targets: ≤ 1 ms per edit, ≤ 2 ms for the
// mask). The tree comes from the real pipeline on the colour image of an mOSD scene, or on a
// synthetic image of coloured boxes when the shared data is absent.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "pats/session/labelled_scene.hpp"
#include "pats/common/pcd_reader.hpp"
#include "pats/session/selection.hpp"
#include "pats/vision/segmenter.hpp"

namespace {

using pats::session::Selection;

constexpr int kWidth = 640, kHeight = 480;
constexpr int kGrid = 8;           ///< taps on a kGrid × kGrid lattice
constexpr int kAddsPerReset = 16;  ///< a long refinement before starting over
constexpr int kSyntheticBoxes = 60;

cv::Mat sceneImage() {
  const std::string path = std::string(PATS_SHARED_DATA_DIR) + "/rgbd/pcl_mosd/test0.pcd";
  if (std::filesystem::exists(path))
    return pats::session::labelledSceneFromCloud(pats::common::readPcd(path), path).image;
  cv::Mat3b img(kHeight, kWidth, cv::Vec3b(120, 120, 120));
  cv::RNG rng(1);
  for (int i = 0; i < kSyntheticBoxes; ++i) {
    const cv::Point a(rng.uniform(0, kWidth), rng.uniform(0, kHeight));
    const cv::Point b(rng.uniform(0, kWidth), rng.uniform(0, kHeight));
    cv::rectangle(img, a, b, cv::Scalar(rng.uniform(0, 255), rng.uniform(0, 255),
                                        rng.uniform(0, 255)), cv::FILLED);
  }
  return img;
}

const std::shared_ptr<const pats::session::Snapshot>& snapshot() {
  static const std::shared_ptr<const pats::session::Snapshot> snap = [] {
    const cv::Mat image = sceneImage();
    pats::vision::Segmentation seg = pats::vision::segment(image);
    return pats::session::makeSnapshot(0, image, std::move(seg.tree), std::move(seg.saliency));
  }();
  return snap;
}

std::vector<cv::Point> taps() {
  std::vector<cv::Point> out;
  for (int j = 0; j < kGrid; ++j)
    for (int i = 0; i < kGrid; ++i)
      out.emplace_back((2 * i + 1) * kWidth / (2 * kGrid), (2 * j + 1) * kHeight / (2 * kGrid));
  return out;
}

void BM_Select(benchmark::State& state) {
  Selection s(snapshot());
  const auto pts = taps();
  std::size_t k = 0;
  for (auto _ : state) {
    const cv::Point p = pts[k++ % pts.size()];
    benchmark::DoNotOptimize(s.select(p.x, p.y));
  }
  state.counters["leaves"] = snapshot()->tree.leafCount();
}
BENCHMARK(BM_Select);

void BM_AddAndSubtract(benchmark::State& state) {
  Selection s(snapshot());
  const auto pts = taps();
  std::size_t k = 0;
  for (auto _ : state) {
    const cv::Point p = pts[k % pts.size()];
    if (k % kAddsPerReset == 0)
      s.select(p.x, p.y);
    else if (k % 3 == 0)
      s.subtract(p.x, p.y);
    else
      s.add(p.x, p.y);
    ++k;
  }
  state.counters["parts"] = static_cast<double>(s.parts().size());
}
BENCHMARK(BM_AddAndSubtract);

void BM_UpDown(benchmark::State& state) {
  Selection s(snapshot());
  s.select(kWidth / 2, kHeight / 2);
  bool goUp = true;
  for (auto _ : state) {
    const auto r = goUp ? s.up() : s.down();
    if (!r.ok()) {
      goUp = !goUp;
      continue;
    }
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_UpDown);

void BM_UndoRedo(benchmark::State& state) {
  Selection s(snapshot());
  for (const cv::Point& p : taps()) s.add(p.x, p.y);
  bool undo = true;
  for (auto _ : state) {
    const auto r = undo ? s.undo() : s.redo();
    if (!r.ok()) undo = !undo;
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_UndoRedo);

void BM_Preview(benchmark::State& state) {
  Selection s(snapshot());
  s.select(kWidth / 2, kHeight / 2);
  s.setMode(pats::session::SelectionMode::kAdd);
  const auto pts = taps();
  std::size_t k = 0;
  for (auto _ : state) {
    const cv::Point p = pts[k++ % pts.size()];
    benchmark::DoNotOptimize(s.preview(p.x, p.y));
  }
}
BENCHMARK(BM_Preview);

/// Mask of a selection that covers `scale` levels above the tapped segment (0 = as tapped);
/// the coarser, the larger the bounding box.
void BM_Mask(benchmark::State& state) {
  Selection s(snapshot());
  s.select(kWidth / 2, kHeight / 2);
  for (int i = 0; i < state.range(0); ++i) s.up();
  cv::Mat1b mask;
  for (auto _ : state) {
    s.maskInto(mask);
    benchmark::DoNotOptimize(mask.data);
  }
  state.counters["area"] = s.area();
}
BENCHMARK(BM_Mask)->Arg(0)->Arg(4)->Arg(1000);

void BM_MaskManyParts(benchmark::State& state) {
  Selection s(snapshot());
  for (const cv::Point& p : taps()) s.add(p.x, p.y);
  cv::Mat1b mask;
  for (auto _ : state) {
    s.maskInto(mask);
    benchmark::DoNotOptimize(mask.data);
  }
  state.counters["nodes"] = static_cast<double>(s.nodes().size());
}
BENCHMARK(BM_MaskManyParts);

void BM_Outline(benchmark::State& state) {
  Selection s(snapshot());
  s.select(kWidth / 2, kHeight / 2);
  s.up();
  for (auto _ : state) benchmark::DoNotOptimize(s.outline());
}
BENCHMARK(BM_Outline);

}  // namespace

BENCHMARK_MAIN();
