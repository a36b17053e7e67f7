// The scene truth's JSON: the writer (toJson) and the one reader (parseSceneTruth) of pats-sim's
// --truth-json file, side by side on the same key names (schema: core/sim/README.md).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <tuple>
#include <limits>

#include "pats/sim/camera_info.hpp"
#include "pats/sim/scene_truth_file.hpp"
#include "pats/sim/sim_error.hpp"

namespace pats::sim {
namespace {

using Json = nlohmann::json;

constexpr std::uint8_t kMaskOn = 255;  // as SegmentationImage::mask()
// Larger images are refused: a decoded mask is width · height bytes per object.
constexpr int kMaxImageSide = 32768;

// The key names, written and read.
namespace key {
constexpr const char* kScene = "scene";
constexpr const char* kSequence = "sequence";
constexpr const char* kStamp = "stamp_s";
constexpr const char* kImage = "image";
constexpr const char* kWidth = "width";
constexpr const char* kHeight = "height";
constexpr const char* kFrame = "frame";
constexpr const char* kObjects = "objects";
constexpr const char* kName = "name";
constexpr const char* kVisiblePixels = "visible_pixels";
constexpr const char* kBox = "bbox";
constexpr const char* kUMin = "u_min";
constexpr const char* kVMin = "v_min";
constexpr const char* kUMax = "u_max";
constexpr const char* kVMax = "v_max";
constexpr const char* kFrontFace = "front_face_pixel";
constexpr const char* kInterior = "interior_pixel";
constexpr const char* kU = "u";
constexpr const char* kV = "v";
constexpr const char* kDistance = "distance_px";
constexpr const char* kPosition = "position_base";
constexpr const char* kHalfExtents = "half_extents";
constexpr const char* kUpright = "upright";
constexpr const char* kMask = "mask_rle";
constexpr const char* kTableHeight = "table_height";
constexpr const char* kHeld = "held_object";
constexpr const char* kSpots = "free_table_spots";
constexpr const char* kPixel = "pixel";
constexpr const char* kPoint = "point_base";
constexpr const char* kClearance = "clearance_m";
constexpr const char* kArm = "arm";
constexpr const char* kJoints = "joints";
constexpr const char* kTcp = "tcp";
constexpr const char* kGripperOpening = "gripper_opening";
}  // namespace key

nlohmann::ordered_json vec3Json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::ordered_json interiorJson(const InteriorPixel& p) {
  return {{key::kU, p.u}, {key::kV, p.v}, {key::kDistance, p.distance_px}};
}

// ---- reading: every accessor names the place of a problem ("objects[1].bbox.u_min").

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw SimError("scene truth: " + where + " " + what);
}

std::string child(const std::string& where, const char* name) {
  return where.empty() ? std::string(name) : where + "." + name;
}

std::string element(const std::string& where, std::size_t i) {
  return where + "[" + std::to_string(i) + "]";
}

const Json& field(const Json& object, const char* name, const std::string& where) {
  if (!object.is_object()) fail(where.empty() ? "top level" : where, "is not an object");
  const auto it = object.find(name);
  if (it == object.end()) fail(child(where, name), "is missing");
  return *it;
}

const Json& array(const Json& j, const std::string& where) {
  if (!j.is_array()) fail(where, "is not an array");
  return j;
}

double number(const Json& j, const std::string& where) {
  if (!j.is_number()) fail(where, "is not a number");
  const double value = j.get<double>();
  if (!std::isfinite(value)) fail(where, "is not finite");
  return value;
}

long long integer(const Json& j, const std::string& where, long long min, long long max) {
  if (!j.is_number_integer()) fail(where, "is not an integer");
  if (j.is_number_unsigned() &&
      j.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<long long>::max())) {
    fail(where, "is out of range");
  }
  const auto value = j.get<long long>();
  if (value < min || value > max) {
    fail(where, std::to_string(value) + " is outside [" + std::to_string(min) + ", " +
                    std::to_string(max) + "]");
  }
  return value;
}

std::uint64_t unsignedInteger(const Json& j, const std::string& where) {
  if (!j.is_number_unsigned()) fail(where, "is not a non-negative integer");
  return j.get<std::uint64_t>();
}

std::string text(const Json& j, const std::string& where) {
  if (!j.is_string()) fail(where, "is not a string");
  return j.get<std::string>();
}

bool boolean(const Json& j, const std::string& where) {
  if (!j.is_boolean()) fail(where, "is not true or false");
  return j.get<bool>();
}

Eigen::Vector3d vec3(const Json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) fail(where, "is not [x, y, z]");
  return {number(j[0], element(where, 0)), number(j[1], element(where, 1)),
          number(j[2], element(where, 2))};
}

// A pixel {u, v} inside the width × height image.
std::pair<int, int> pixel(const Json& j, const std::string& where, int width, int height) {
  const auto u = static_cast<int>(integer(field(j, key::kU, where), child(where, key::kU), 0,
                                          width - 1));
  const auto v = static_cast<int>(integer(field(j, key::kV, where), child(where, key::kV), 0,
                                          height - 1));
  return {u, v};
}

InteriorPixel interiorPixel(const Json& j, const std::string& where, int width, int height) {
  const auto [u, v] = pixel(j, where, width, height);
  const double distance = number(field(j, key::kDistance, where), child(where, key::kDistance));
  if (distance < 0.0) fail(child(where, key::kDistance), "is negative");
  return {u, v, distance};
}

PixelBox box(const Json& j, const std::string& where, int width, int height) {
  const auto coordinate = [&](const char* name, int limit) {
    // A hidden object's box is empty: {0, 0, -1, -1}.
    return static_cast<int>(integer(field(j, name, where), child(where, name), -1, limit - 1));
  };
  return {coordinate(key::kUMin, width), coordinate(key::kVMin, height),
          coordinate(key::kUMax, width), coordinate(key::kVMax, height)};
}

// mask_rle [start, length, ...]: ascending, non-overlapping runs inside the image.
std::vector<std::pair<std::size_t, std::size_t>> runs(const Json& j, const std::string& where,
                                                      std::size_t pixels) {
  array(j, where);
  if (j.size() % 2 != 0) fail(where, "has an odd length");
  std::vector<std::pair<std::size_t, std::size_t>> out;
  out.reserve(j.size() / 2);
  std::size_t end = 0;
  for (std::size_t i = 0; i < j.size(); i += 2) {
    const std::uint64_t first = unsignedInteger(j[i], element(where, i));
    const std::uint64_t length = unsignedInteger(j[i + 1], element(where, i + 1));
    if (first >= pixels || length > pixels - first) {
      fail(where, "run " + std::to_string(first) + "+" + std::to_string(length) +
                      " leaves the image");
    }
    if (i > 0 && first < end) fail(where, "runs are not ascending and apart");
    end = static_cast<std::size_t>(first + length);
    out.emplace_back(static_cast<std::size_t>(first), static_cast<std::size_t>(length));
  }
  return out;
}

VisibleObject visibleObject(const Json& o, const std::string& where, int width, int height) {
  VisibleObject object;
  object.name = text(field(o, key::kName, where), child(where, key::kName));
  object.visible_pixels = static_cast<std::size_t>(
      unsignedInteger(field(o, key::kVisiblePixels, where), child(where, key::kVisiblePixels)));
  object.box = box(field(o, key::kBox, where), child(where, key::kBox), width, height);
  object.interior =
      interiorPixel(field(o, key::kInterior, where), child(where, key::kInterior), width, height);
  if (const Json& front = field(o, key::kFrontFace, where); !front.is_null()) {
    object.front_face = interiorPixel(front, child(where, key::kFrontFace), width, height);
  }
  object.position_base = vec3(field(o, key::kPosition, where), child(where, key::kPosition));
  object.half_extents = vec3(field(o, key::kHalfExtents, where), child(where, key::kHalfExtents));
  object.upright = boolean(field(o, key::kUpright, where), child(where, key::kUpright));
  const auto pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  object.mask_runs = runs(field(o, key::kMask, where), child(where, key::kMask), pixels);
  std::size_t masked = 0;
  for (const auto& run : object.mask_runs) masked += run.second;
  if (masked != object.visible_pixels) {
    fail(child(where, key::kVisiblePixels),
         std::to_string(object.visible_pixels) + " disagrees with mask_rle's " +
             std::to_string(masked) + " pixels");
  }
  return object;
}

FreeSpot freeSpot(const Json& s, const std::string& where, int width, int height) {
  FreeSpot spot;
  std::tie(spot.u, spot.v) =
      pixel(field(s, key::kPixel, where), child(where, key::kPixel), width, height);
  spot.point_base = vec3(field(s, key::kPoint, where), child(where, key::kPoint));
  spot.clearance_m = number(field(s, key::kClearance, where), child(where, key::kClearance));
  return spot;
}

}  // namespace

const VisibleObject* SceneTruth::find(const std::string& name) const {
  const auto it = std::find_if(objects.begin(), objects.end(),
                               [&](const VisibleObject& o) { return o.name == name; });
  return it == objects.end() ? nullptr : &*it;
}

std::vector<std::uint8_t> maskFromRuns(const std::vector<std::pair<std::size_t, std::size_t>>& runs,
                                       int width, int height) {
  if (width <= 0 || height <= 0) throw SimError("mask runs: image size must be positive");
  const auto pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  std::vector<std::uint8_t> mask(pixels, 0);
  for (const auto& [first, length] : runs) {
    if (first >= pixels || length > pixels - first) {
      throw SimError("mask run " + std::to_string(first) + "+" + std::to_string(length) +
                     " leaves the " + std::to_string(width) + "x" + std::to_string(height) +
                     " image");
    }
    std::fill_n(mask.begin() + static_cast<std::ptrdiff_t>(first), length, kMaskOn);
  }
  return mask;
}

std::string toJson(const SceneTruth& truth) {
  nlohmann::ordered_json out;
  out[key::kScene] = truth.scene;
  out[key::kSequence] = truth.sequence;
  out[key::kStamp] = truth.stamp;
  out[key::kImage] = {{key::kWidth, truth.width}, {key::kHeight, truth.height}};
  out[key::kFrame] = kBaseFrame;
  auto& objects = out[key::kObjects] = nlohmann::ordered_json::array();
  for (const auto& object : truth.objects) {
    nlohmann::ordered_json o;
    o[key::kName] = object.name;
    o[key::kVisiblePixels] = object.visible_pixels;
    o[key::kBox] = {{key::kUMin, object.box.u_min},
                    {key::kVMin, object.box.v_min},
                    {key::kUMax, object.box.u_max},
                    {key::kVMax, object.box.v_max}};
    o[key::kFrontFace] =
        object.front_face ? interiorJson(*object.front_face) : nlohmann::ordered_json();
    o[key::kInterior] = interiorJson(object.interior);
    o[key::kPosition] = vec3Json(object.position_base);
    o[key::kHalfExtents] = vec3Json(object.half_extents);
    o[key::kUpright] = object.upright;
    auto& runs = o[key::kMask] = nlohmann::ordered_json::array();
    for (const auto& [first, length] : object.mask_runs) {
      runs.push_back(first);
      runs.push_back(length);
    }
    objects.push_back(std::move(o));
  }
  out[key::kTableHeight] = truth.table_height;
  out[key::kHeld] =
      truth.held_object ? nlohmann::ordered_json(*truth.held_object) : nlohmann::ordered_json();
  auto& spots = out[key::kSpots] = nlohmann::ordered_json::array();
  for (const auto& spot : truth.free_spots) {
    spots.push_back({{key::kPixel, {{key::kU, spot.u}, {key::kV, spot.v}}},
                     {key::kPoint, vec3Json(spot.point_base)},
                     {key::kClearance, spot.clearance_m}});
  }
  if (truth.arm) {
    nlohmann::ordered_json joints = nlohmann::ordered_json::object();
    for (const auto& [name, position] : truth.arm->joints) joints[name] = position;
    out[key::kArm] = {{key::kJoints, std::move(joints)},
                      {key::kTcp, vec3Json(truth.arm->tcp_base)},
                      {key::kGripperOpening, truth.arm->gripper_opening_m}};
  }
  return out.dump(2) + "\n";
}

ArmTruth armTruth(const Json& j) {
  ArmTruth arm;
  const Json& joints = field(j, key::kJoints, key::kArm);
  const std::string where = child(key::kArm, key::kJoints);
  if (!joints.is_object()) fail(where, "is not an object of joint name: rad");
  for (const auto& [name, position] : joints.items()) {
    arm.joints.emplace_back(name, number(position, where + "." + name));
  }
  arm.tcp_base = vec3(field(j, key::kTcp, key::kArm), child(key::kArm, key::kTcp));
  arm.gripper_opening_m =
      number(field(j, key::kGripperOpening, key::kArm), child(key::kArm, key::kGripperOpening));
  return arm;
}

SceneTruth parseSceneTruth(const std::string& json) {
  Json j;
  try {
    j = Json::parse(json);
  } catch (const Json::exception& e) {  // syntax, or a number too large for a double
    throw SimError(std::string("scene truth: not JSON (") + e.what() + ")");
  }
  SceneTruth truth;
  truth.scene = text(field(j, key::kScene, ""), key::kScene);
  truth.sequence = unsignedInteger(field(j, key::kSequence, ""), key::kSequence);
  truth.stamp = number(field(j, key::kStamp, ""), key::kStamp);
  const Json& image = field(j, key::kImage, "");
  truth.width = static_cast<int>(integer(field(image, key::kWidth, key::kImage),
                                         child(key::kImage, key::kWidth), 1, kMaxImageSide));
  truth.height = static_cast<int>(integer(field(image, key::kHeight, key::kImage),
                                          child(key::kImage, key::kHeight), 1, kMaxImageSide));
  if (const std::string frame = text(field(j, key::kFrame, ""), key::kFrame); frame != kBaseFrame)
    fail(key::kFrame, "is \"" + frame + "\", not \"" + kBaseFrame + "\"");
  const Json& objects = array(field(j, key::kObjects, ""), key::kObjects);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    truth.objects.push_back(
        visibleObject(objects[i], element(key::kObjects, i), truth.width, truth.height));
  }
  truth.table_height = number(field(j, key::kTableHeight, ""), key::kTableHeight);
  if (const Json& held = field(j, key::kHeld, ""); !held.is_null()) {
    truth.held_object = text(held, std::string(key::kHeld) + " (a name or null)");
  }
  const Json& spots = array(field(j, key::kSpots, ""), key::kSpots);
  for (std::size_t i = 0; i < spots.size(); ++i) {
    truth.free_spots.push_back(
        freeSpot(spots[i], element(key::kSpots, i), truth.width, truth.height));
  }
  if (const auto arm = j.find(key::kArm); arm != j.end()) truth.arm = armTruth(*arm);
  return truth;
}

SceneTruth readSceneTruthFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SimError("scene truth: cannot read " + path.string());
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw SimError("scene truth: cannot read " + path.string());
  try {
    return parseSceneTruth(text);
  } catch (const SimError& e) {
    throw SimError(path.string() + ": " + e.what());
  }
}

}  // namespace pats::sim
