#include "scene_truth_file.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "pats/sim/scene_truth_file.hpp"

namespace pats::cli::trial {
namespace {

Vec3 vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

const TruthObject* SceneTruthFile::find(const std::string& name) const {
  for (const auto& o : objects) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

SceneTruthFile parseSceneTruth(const std::string& text) {
  const sim::SceneTruth truth = sim::parseSceneTruth(text);
  SceneTruthFile t;
  t.scene = truth.scene;
  t.sequence = truth.sequence;
  t.stamp_s = truth.stamp;
  t.width = truth.width;
  t.height = truth.height;
  t.table_height = truth.table_height;
  t.held_object = truth.held_object;
  for (const auto& o : truth.objects) {
    TruthObject object;
    object.name = o.name;
    object.visible_pixels = static_cast<int>(o.visible_pixels);
    object.interior = cv::Point(o.interior.u, o.interior.v);
    if (o.front_face) object.front_face = cv::Point(o.front_face->u, o.front_face->v);
    object.position = vec3(o.position_base);
    object.half_extents = vec3(o.half_extents);
    object.upright = o.upright;
    object.mask = cv::Mat1b(t.height, t.width, uchar{0});
    // The reader checked that every run lies inside the image.
    for (const auto& [first, length] : o.mask_runs) {
      std::fill_n(object.mask.ptr<uchar>() + first, length, uchar{255});
    }
    t.objects.push_back(std::move(object));
  }
  for (const auto& s : truth.free_spots) {
    t.free_spots.push_back(TruthSpot{cv::Point(s.u, s.v), vec3(s.point_base), s.clearance_m});
  }
  return t;
}

std::string readTruthText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read the truth file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace pats::cli::trial
