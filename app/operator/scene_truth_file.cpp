#include "scene_truth_file.hpp"

#include <fstream>

#include <nlohmann/json.hpp>

namespace pats::operator_app {

const TruthObject* SceneTruthFile::object(const std::string& name) const {
  for (const auto& o : objects)
    if (o.name == name) return &o;
  return nullptr;
}

std::optional<SceneTruthFile> readTruthFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    const auto j = nlohmann::json::parse(in);
    SceneTruthFile t;
    t.sequence = j.at("sequence").get<long>();
    t.scene = j.value("scene", "");
    for (const auto& o : j.at("objects")) {
      TruthObject x;
      x.name = o.at("name").get<std::string>();
      x.visiblePixels = o.at("visible_pixels").get<long>();
      const auto& ip = o.at("interior_pixel");
      x.interior = {ip.at("u").get<int>(), ip.at("v").get<int>()};
      x.interiorDistancePx = ip.at("distance_px").get<double>();
      if (const auto f = o.find("front_face_pixel"); f != o.end() && !f->is_null()) {
        x.frontFace = cv::Point(f->at("u").get<int>(), f->at("v").get<int>());
      }
      const auto& b = o.at("bbox");
      x.box = cv::Rect(cv::Point(b.at("u_min").get<int>(), b.at("v_min").get<int>()),
                       cv::Point(b.at("u_max").get<int>() + 1, b.at("v_max").get<int>() + 1));
      const auto& p = o.at("position_base");
      x.positionBase = {p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()};
      x.upright = o.value("upright", false);
      t.objects.push_back(x);
    }
    if (j.contains("held_object") && j.at("held_object").is_string())
      t.heldObject = j.at("held_object").get<std::string>();
    for (const auto& s : j.at("free_table_spots")) {
      TruthSpot spot;
      spot.pixel = {s.at("pixel").at("u").get<int>(), s.at("pixel").at("v").get<int>()};
      const auto& p = s.at("point_base");
      spot.pointBase = {p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()};
      spot.clearance = s.value("clearance_m", 0.0);
      t.freeSpots.push_back(spot);
    }
    return t;
  } catch (const std::exception&) {
    return std::nullopt;  // being written, or not a truth file
  }
}

}  // namespace pats::operator_app
