#include "scene_truth_file.hpp"

#include <nlohmann/json.hpp>

#include <stdexcept>

namespace pats::cli::trial {
namespace {

using nlohmann::json;

Vec3 vec3(const json& j, const char* what) {
  if (!j.is_array() || j.size() != 3)
    throw std::runtime_error(std::string(what) + " is not [x, y, z]");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

cv::Point pixel(const json& j) { return {j.at("u").get<int>(), j.at("v").get<int>()}; }

}  // namespace

const TruthObject* SceneTruthFile::find(const std::string& name) const {
  for (const auto& o : objects) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

SceneTruthFile parseSceneTruth(const std::string& text) {
  try {
    const json j = json::parse(text);
    SceneTruthFile t;
    t.scene = j.at("scene").get<std::string>();
    t.sequence = j.at("sequence").get<std::uint64_t>();
    t.stamp_s = j.at("stamp_s").get<double>();
    t.width = j.at("image").at("width").get<int>();
    t.height = j.at("image").at("height").get<int>();
    if (t.width <= 0 || t.height <= 0) throw std::runtime_error("image size is not positive");
    t.table_height = j.at("table_height").get<double>();
    if (!j.at("held_object").is_null()) t.held_object = j.at("held_object").get<std::string>();
    const auto pixels = static_cast<std::size_t>(t.width) * static_cast<std::size_t>(t.height);
    for (const auto& o : j.at("objects")) {
      TruthObject object;
      object.name = o.at("name").get<std::string>();
      object.visible_pixels = o.at("visible_pixels").get<int>();
      object.interior = pixel(o.at("interior_pixel"));
      if (!o.at("front_face_pixel").is_null()) object.front_face = pixel(o.at("front_face_pixel"));
      object.position = vec3(o.at("position_base"), "position_base");
      object.half_extents = vec3(o.at("half_extents"), "half_extents");
      object.upright = o.at("upright").get<bool>();
      object.mask = cv::Mat1b(t.height, t.width, uchar{0});
      const auto& runs = o.at("mask_rle");
      if (runs.size() % 2 != 0) throw std::runtime_error(object.name + ": mask_rle has odd length");
      for (std::size_t i = 0; i < runs.size(); i += 2) {
        const auto first = runs[i].get<std::size_t>();
        const auto length = runs[i + 1].get<std::size_t>();
        if (first >= pixels || length > pixels - first) {
          throw std::runtime_error(object.name + ": mask run leaves the image");
        }
        std::fill_n(object.mask.ptr<uchar>() + first, length, uchar{255});
      }
      t.objects.push_back(std::move(object));
    }
    for (const auto& s : j.at("free_table_spots")) {
      TruthSpot spot;
      spot.pixel = pixel(s.at("pixel"));
      spot.point = vec3(s.at("point_base"), "point_base");
      spot.clearance_m = s.at("clearance_m").get<double>();
      t.free_spots.push_back(spot);
    }
    return t;
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("scene truth: ") + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("scene truth: ") + e.what());
  }
}

}  // namespace pats::cli::trial
