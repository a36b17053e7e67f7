// Frame time of the cloud view: an mOSD scene (test31) as the preview cloud (every 2nd row and
// column, 76,800 points, as the executor publishes it) and at full resolution (307,200), with a
// selection, a ghost gripper and a place target, at 800×600 and (preview) at the main window's
// side-panel size 300×250; the camera orbits 1° per frame so
// every frame is a full render. Prints the median and 90th percentile of CloudView::lastFrameMs
// (on the render thread: VTK render + read-back) and of the GUI thread's paint of the frame.
// Run under the test X server:
//   tests/ui/support/xvfb-run-test.sh build/bin/pats-bench-cloud-view [--frames N] [--json]
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <QApplication>

#include "mosd_preview.hpp"
#include "pats/ui/cloud_view.hpp"
#include "pats/ui/test/widget_capture.hpp"

namespace {

struct Figures {
  int step = 1;
  QSize size;
  std::size_t points = 0;
  double medianMs = 0, p90Ms = 0, minMs = 0;
  double paintMedianMs = 0, paintMaxMs = 0;  ///< GUI thread: drawing the frame
};

Figures measure(const std::string& file, int step, QSize size, int frames) {
  using namespace pats::ui;
  const auto preview = test::loadMosdPreview(file, step);
  CloudView view;
  view.setViewpoint(preview.cameraInBase());
  view.setCloud(preview.cloud);
  view.setHighlight(preview.scene.objectMask(2));
  view.showProposal(test::topGraspProposal(preview, 2));
  view.setPlaceTarget(test::tablePointNear(preview, 2, {-0.05, 0.15}));
  if (!test::showExposed(view, size)) {
    std::fprintf(stderr, "pats-bench-cloud-view: window not exposed\n");
    std::exit(1);
  }
  std::vector<double> ms, paint;
  for (int i = 0; i < frames + 3; ++i) {
    view.orbit(size.height() / 180.0, 0);  // 1° (a drag of height/180 px)
    for (int k = 0; k < 2000 && !view.frameCurrent(); ++k)
      pats::ui::test::settle(2);
    view.repaint();  // the GUI thread's part: draw the frame
    if (i >= 3) {  // first frames upload the buffers
      ms.push_back(view.lastFrameMs());
      paint.push_back(view.lastPaintMs());
    }
  }
  std::sort(paint.begin(), paint.end());
  std::sort(ms.begin(), ms.end());
  Figures f;
  f.step = step;
  f.size = size;
  f.points = view.visiblePoints();
  f.medianMs = ms[ms.size() / 2];
  f.p90Ms = ms[ms.size() * 9 / 10];
  f.minMs = ms.front();
  f.paintMedianMs = paint[paint.size() / 2];
  f.paintMaxMs = paint.back();
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 40;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--frames") == 0 && i + 1 < argc) {
      frames = std::max(5, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--json") == 0) {
      json = true;
    } else {
      std::fprintf(stderr, "usage: pats-bench-cloud-view [--frames N] [--json]\n");
      return 2;
    }
  }
  pats::ui::configureDefaultSurfaceFormat();
  QApplication app(argc, argv);
  std::vector<Figures> all;
  all.push_back(measure("test31.pcd", 2, QSize(800, 600), frames));
  all.push_back(measure("test31.pcd", 1, QSize(800, 600), frames));
  all.push_back(measure("test31.pcd", 2, QSize(300, 250), frames));  // main window side panel
  if (json) {
    std::printf("[");
    for (std::size_t i = 0; i < all.size(); ++i)
      std::printf("%s{\"step\":%d,\"width\":%d,\"height\":%d,\"points\":%zu,\"median_ms\":%.2f,"
                  "\"p90_ms\":%.2f,\"min_ms\":%.2f,\"paint_median_ms\":%.3f,\"paint_max_ms\":%.3f}",
                  i ? "," : "", all[i].step, all[i].size.width(), all[i].size.height(),
                  all[i].points, all[i].medianMs, all[i].p90Ms, all[i].minMs, all[i].paintMedianMs,
                  all[i].paintMaxMs);
    std::printf("]\n");
  } else {
    std::printf("cloud view frame time, mOSD test31, %d frames each\n", frames);
    for (const auto& f : all)
      std::printf("  %-20s %4dx%-4d %7zu points: median %6.1f ms (%5.1f fps), p90 %6.1f ms, "
                  "min %6.1f ms; GUI paint median %.2f ms, max %.2f ms\n",
                  f.step == 2 ? "preview (every 2nd)" : "full resolution", f.size.width(),
                  f.size.height(), f.points, f.medianMs, 1000.0 / f.medianMs, f.p90Ms, f.minMs,
                  f.paintMedianMs, f.paintMaxMs);
  }
  return 0;
}
