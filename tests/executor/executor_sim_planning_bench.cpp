// Planning figures on the simulator's scenes (pats::sim in-process, the executor's TaskPlanner on
// the rendered cloud, from the arm's start pose): for every object, the operator's tap on its
// front face (side grasp) and, if that gives nothing, on its most interior pixel (often its top).
// Prints per object the outcome and time, and per scene the success rate and median / p95
// planning time of every request. Asserts nothing.
// Usage: executor_sim_planning_bench [TARGET_CONTACT_RADIUS_M]
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <string>
#include <vector>

#include "pats/motion/robot_configs.hpp"
#include "pats/sim/simulator.hpp"
#include "sim_targets.hpp"
#include "pats/executor/task_planner.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double rank = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(rank);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (rank - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

int main(int argc, char** argv) {
  pats::executor::TaskPlannerOptions base_options;
  if (argc > 1) base_options.targetContactRadius = std::atof(argv[1]);
  std::printf("target contact radius %.3f m\n", base_options.targetContactRadius);
  const auto model = pats::motion::ArmModel::load(pats::motion::pandaConfig(PATS_SHARED_DATA_DIR "/robots"));
  std::vector<double> all_times;
  int all_objects = 0, all_planned = 0;
  for (const char* scene : {"cabinet1", "cabinet2", "tabletop"}) {
    auto sim = pats::sim::Simulator::loadScene(scene);
    const pats::sim::RgbdFrame frame = sim->renderRgbd();
    const pats::sim::SegmentationImage labels = sim->renderSegmentation();
    pats::executor::CameraCloud cloud;
    cloud.frameId = frame.info.frame_id;
    cloud.cloud.width = frame.color.width;
    cloud.cloud.height = frame.color.height;
    for (const auto& p : frame.cloud) cloud.cloud.points.emplace_back(p.x, p.y, p.z);
    const auto joints = sim->jointState();
    Eigen::VectorXd start(7);
    for (int i = 0; i < 7; ++i) start[i] = joints.positions[static_cast<std::size_t>(i)];
    pats::executor::TaskPlannerOptions options = base_options;
    options.seed = 1;
    pats::executor::TaskPlanner planner(model, options);
    std::vector<double> times;
    int objects = 0, planned = 0;
    for (const auto& object : sim->objects()) {
      pats::grasp::Mask mask;
      mask.width = labels.width;
      mask.height = labels.height;
      mask.data = labels.mask(object.name);
      if (mask.count() < 200) {
        std::printf("%-9s %-18s hidden (%zu px)\n", scene, object.name.c_str(), mask.count());
        continue;
      }
      ++objects;
      std::vector<pats::grasp::Pixel> taps;
      if (const auto t = pats::executor::testing::frontFacePixel(frame, mask.data, object.base_from_object.translation())) {
        taps.push_back({t->u, t->v});
      }
      taps.push_back(pats::grasp::maskInteriorPixel(mask));
      std::string outcome;
      bool ok = false;
      for (std::size_t k = 0; k < taps.size() && !ok; ++k) {
        const auto t0 = Clock::now();
        const auto p = planner.planGrasp(cloud, mask, taps[k], frame.info.base_from_camera, start, start);
        const double s = std::chrono::duration<double>(Clock::now() - t0).count();
        times.push_back(s);
        char text[400];
        if (p.ok()) {
          ok = true;
          std::snprintf(text, sizeof text, "%s tap: %s grasp planned in %.3f s", k + 1 < taps.size() ? "front" : "interior",
                        pats::grasp::toString(p->geometry.type), s);
        } else {
          std::snprintf(text, sizeof text, "%s tap: %s (%.3f s); ", k + 1 < taps.size() ? "front" : "interior",
                        p.rejection().reason.c_str(), s);
        }
        outcome += text;
      }
      if (ok) ++planned;
      std::printf("%-9s %-18s %s\n", scene, object.name.c_str(), outcome.c_str());
    }
    std::printf("%s: %d of %d visible objects planned; %zu requests, median %.3f s, p95 %.3f s\n\n", scene, planned,
                objects, times.size(), percentile(times, 0.5), percentile(times, 0.95));
    all_times.insert(all_times.end(), times.begin(), times.end());
    all_objects += objects;
    all_planned += planned;
  }
  std::printf("simulator scenes: %d of %d objects planned (%.0f%%); planning per request median %.3f s, p95 %.3f s\n",
              all_planned, all_objects, all_objects ? 100.0 * all_planned / all_objects : 0.0,
              percentile(all_times, 0.5), percentile(all_times, 0.95));
  return 0;
}
