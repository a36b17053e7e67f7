// Tap on the live image -> highlighted selection painted, with a noisy camera: the operator
// window (MainWindow over OperatorController, as in the app) is fed a real mOSD scene at 15 Hz,
// every frame with fresh Gaussian noise (σ grey levels per channel, as a real sensor), and the
// scene view is tapped on an object every 1.5 s like an operator would (mouse events), N times;
// after each selection the workflow goes back to live. Prints the median and max of the
// controller's tap -> painted latencies and how often the speculative tree served the tap.
// --exact compares frames pixel for pixel (the behaviour before SceneTolerance).
// Run under the test X server:
//   tests/ui/support/xvfb-run-test.sh build/bin/pats-bench-live-tap [--sigma S] [--taps N] [--exact]
#include <QApplication>
#include <QElapsedTimer>
#include <QTest>
#include <QTimer>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <vector>

#include <opencv2/core.hpp>

#include "pats/session/testing/fake_robot_link.hpp"
#include "pats/ui/main_window.hpp"
#include "pats/ui/operator_controller.hpp"
#include "pats/ui/scene_view.hpp"
#include "pats/ui/test/widget_capture.hpp"
#include "pats/ui/theme.hpp"
#ifdef PATS_UI_HAS_CLOUD
#include "pats/ui/cloud_view.hpp"
#endif
#include "scene_fixture.hpp"

namespace {

using namespace pats;
constexpr session::TimeNs kMs = 1'000'000;
constexpr int kFramePeriodMs = 66;
constexpr int kNoisyFrames = 12;  ///< distinct noise realisations, cycled

cv::Mat noisy(const cv::Mat& image, double sigma, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat noise(image.size(), CV_16SC3);
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(sigma));
  cv::Mat wide, out;
  image.convertTo(wide, CV_16SC3);
  cv::Mat(wide + noise).convertTo(out, CV_8UC3);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  double sigma = 3;
  int taps = 8;
  bool exact = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--sigma") == 0 && i + 1 < argc) {
      sigma = std::atof(argv[++i]);
    } else if (std::strcmp(argv[i], "--taps") == 0 && i + 1 < argc) {
      taps = std::max(1, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--exact") == 0) {
      exact = true;
    } else {
      std::fprintf(stderr, "usage: pats-bench-live-tap [--sigma S] [--taps N] [--exact]\n");
      return 2;
    }
  }
#ifdef PATS_UI_HAS_CLOUD
  ui::configureDefaultSurfaceFormat();
#endif
  QApplication app(argc, argv);
  if (!ui::applyTheme(app)) std::fprintf(stderr, "pats-bench-live-tap: theme missing\n");
  const ui::testing::RealScene* scene = ui::testing::realScene();
  if (scene == nullptr) {
    std::fprintf(stderr, "pats-bench-live-tap: shared data absent (%s)\n", PATS_SHARED_DATA_DIR);
    return 1;
  }
  std::vector<cv::Mat> frames;
  for (int i = 0; i < kNoisyFrames; ++i)
    frames.push_back(sigma > 0 ? noisy(scene->labelled.image, sigma, 100 + i)
                               : scene->labelled.image.clone());

  session::testing::FakeRobotLink link;
  session::testing::ManualClock clock;
  session::TimeNs stamp = scene->snapshot->stamp;
  clock.set(stamp);
  ui::ControllerOptions options;
  if (exact) options.sameScene = {.maxMeanAbsDiff = 0, .changeLevel = 0, .maxChangedFraction = 0};
  ui::OperatorController controller(link, clock, options);
  ui::MainWindow window(controller);
  controller.setPreviewCloud(scene->preview);
  int next = 0;
  auto feed = [&] {
    stamp += kFramePeriodMs * kMs;
    clock.set(stamp + 40 * kMs);
    controller.setLiveFrame({stamp, "camera", frames[static_cast<std::size_t>(next)]});
    next = (next + 1) % kNoisyFrames;
  };
  feed();
  if (!ui::test::showExposed(window, {ui::MainWindow::kDefaultWidth, ui::MainWindow::kDefaultHeight})) {
    std::fprintf(stderr, "pats-bench-live-tap: window not exposed\n");
    return 1;
  }
  QTimer camera;
  camera.setInterval(kFramePeriodMs);
  QObject::connect(&camera, &QTimer::timeout, feed);
  camera.start();

  const cv::Point px = scene->objectCentre(scene->labelled.objects.front());
  int reused = 0;
  for (int t = 0; t < taps; ++t) {
    ui::test::settle(1500);  // live frames keep coming; speculation runs on them
    const auto before = controller.segmentationsStarted();
    const bool ready = controller.liveFrameSegmented();
    ui::SceneView& view = window.sceneView();
    QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, view.widgetPointOf(px).toPoint());
    QElapsedTimer wait;
    wait.start();
    while (controller.state() != session::WorkflowState::kSelecting && wait.elapsed() < 30'000)
      ui::test::settle(5);
    ui::test::settle(100);  // the paint that ends the measurement
    if (controller.segmentationsStarted() == before && ready) ++reused;
    controller.back();
  }
  camera.stop();
  std::vector<double> ms;
  for (const auto& l : controller.tapLatencies())
    if (l.segmented) ms.push_back(l.milliseconds);
  std::sort(ms.begin(), ms.end());
  if (ms.empty()) {
    std::fprintf(stderr, "pats-bench-live-tap: no tap was measured\n");
    return 1;
  }
  std::printf("live tap -> highlighted selection painted, camera noise sigma %.1f, %s frames: "
              "%zu taps, median %.1f ms, max %.1f ms; speculative tree reused on %d of %d taps; "
              "%llu segmentations for %d frames\n",
              sigma, exact ? "pixel-identical" : "same-scene (SceneTolerance)", ms.size(),
              ms[ms.size() / 2], ms.back(), reused, taps,
              static_cast<unsigned long long>(controller.segmentationsStarted()),
              static_cast<int>((stamp - scene->snapshot->stamp) / (kFramePeriodMs * kMs)));
  return 0;
}
