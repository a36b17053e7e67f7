// pats-sim-render: loads shipped scenes, writes a colour and a segmentation PNG of each and
// prints timings (render time per frame, physics real-time factor).
// Usage: pats-sim-render [--out DIR] [--scene NAME]... (default: every scene, DIR = .)
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "pats/sim/image_io.hpp"
#include "pats/sim/resource_locator.hpp"
#include "pats/sim/sim_error.hpp"
#include "pats/sim/simulator.hpp"

namespace {

constexpr int kTimedFrames = 5;
constexpr double kTimedPhysicsSeconds = 2.0;

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::filesystem::path out_dir = ".";
    std::vector<std::string> scenes;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--out" && i + 1 < argc) {
        out_dir = argv[++i];
      } else if (arg == "--scene" && i + 1 < argc) {
        scenes.emplace_back(argv[++i]);
      } else {
        std::fprintf(stderr, "usage: pats-sim-render [--out DIR] [--scene NAME]...\n");
        return 2;
      }
    }
    if (scenes.empty()) scenes = pats::sim::sceneNames();
    std::filesystem::create_directories(out_dir);
    for (const auto& name : scenes) {
      auto sim = pats::sim::Simulator::loadScene(name);
      const auto physics_start = std::chrono::steady_clock::now();
      sim->advance(kTimedPhysicsSeconds);
      const double physics_wall = secondsSince(physics_start);
      pats::sim::RgbdFrame frame;
      const auto render_start = std::chrono::steady_clock::now();
      for (int f = 0; f < kTimedFrames; ++f) frame = sim->renderRgbd();
      const double render_wall = secondsSince(render_start) / kTimedFrames;
      const auto seg_start = std::chrono::steady_clock::now();
      const auto segmentation = sim->renderSegmentation();
      const double seg_wall = secondsSince(seg_start);
      const auto colour_path = out_dir / (name + "_color.png");
      const auto seg_path = out_dir / (name + "_segmentation.png");
      pats::sim::writePng(colour_path, frame.color);
      pats::sim::writePng(seg_path, pats::sim::colorize(segmentation));
      std::printf("%s: physics %.1fx real time, RGB-D frame %.1f ms, segmentation %.1f ms -> %s\n",
                  name.c_str(), kTimedPhysicsSeconds / physics_wall, 1000.0 * render_wall, 1000.0 * seg_wall,
                  colour_path.c_str());
      for (const auto& object : sim->objects()) {
        std::printf("  %-18s %6zu px  at (%.3f, %.3f, %.3f)%s\n", object.name.c_str(),
                    segmentation.pixelCount(object.name), object.base_from_object.translation().x(),
                    object.base_from_object.translation().y(), object.base_from_object.translation().z(),
                    object.upright ? "" : "  NOT UPRIGHT");
      }
    }
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "pats-sim-render: %s\n", error.what());
    return 1;
  }
}
