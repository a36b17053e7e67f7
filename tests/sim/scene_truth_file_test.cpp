// The scene truth file's writer and its one reader (pats::sim_truth, no MuJoCo): a hand-built
// truth comes back field for field, and every kind of malformed file is one clear SimError that
// names the place of the problem.
#include "pats/sim/scene_truth_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <unistd.h>

#include "pats/sim/sim_error.hpp"

namespace pats::sim {
namespace {

using nlohmann::json;

// 4 × 3 pixels: a visible cup with a front face, a hidden box, one free spot, the cup held.
SceneTruth handBuilt() {
  SceneTruth t;
  t.scene = "cabinet1";
  t.sequence = 12345678901234ULL;
  t.stamp = 1.0 / 3.0;
  t.width = 4;
  t.height = 3;
  VisibleObject cup;
  cup.name = "cup";
  cup.visible_pixels = 4;
  cup.box = PixelBox{1, 0, 3, 1};
  cup.interior = InteriorPixel{2, 0, 1.4142135623730951};
  cup.front_face = InteriorPixel{1, 1, 0.5};
  cup.position_base = Eigen::Vector3d(0.7, -0.2, 0.25000000000000006);
  cup.half_extents = Eigen::Vector3d(0.03, 0.03, 0.05);
  cup.upright = true;
  cup.mask_runs = {{1, 3}, {5, 1}};
  VisibleObject box;
  box.name = "box";
  box.position_base = Eigen::Vector3d(-1e-300, 0.0, 0.2);
  box.half_extents = Eigen::Vector3d(0.04, 0.04, 0.04);
  t.objects = {cup, box};
  t.free_spots = {FreeSpot{1, 2, Eigen::Vector3d(0.48, 0.58, -0.06), 0.1}};
  t.table_height = -0.06;
  t.held_object = "cup";
  ArmTruth arm;
  arm.joints = {{"panda_joint1", 0.1}, {"panda_joint2", -1.0 / 3.0}, {"panda_joint3", 2.5e-7}};
  arm.tcp_base = Eigen::Vector3d(0.4, -0.1, 0.30000000000000004);
  arm.gripper_opening_m = 0.0412;
  t.arm = arm;
  return t;
}

void expectSame(const SceneTruth& a, const SceneTruth& b) {
  EXPECT_EQ(a.scene, b.scene);
  EXPECT_EQ(a.sequence, b.sequence);
  EXPECT_EQ(a.stamp, b.stamp);  // exactly: the JSON keeps every digit a double needs
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.table_height, b.table_height);
  EXPECT_EQ(a.held_object, b.held_object);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    const auto& x = a.objects[i];
    const auto& y = b.objects[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.visible_pixels, y.visible_pixels) << x.name;
    EXPECT_EQ(x.box.u_min, y.box.u_min) << x.name;
    EXPECT_EQ(x.box.v_min, y.box.v_min) << x.name;
    EXPECT_EQ(x.box.u_max, y.box.u_max) << x.name;
    EXPECT_EQ(x.box.v_max, y.box.v_max) << x.name;
    EXPECT_EQ(x.interior.u, y.interior.u) << x.name;
    EXPECT_EQ(x.interior.v, y.interior.v) << x.name;
    EXPECT_EQ(x.interior.distance_px, y.interior.distance_px) << x.name;
    ASSERT_EQ(x.front_face.has_value(), y.front_face.has_value()) << x.name;
    if (x.front_face) {
      EXPECT_EQ(x.front_face->u, y.front_face->u) << x.name;
      EXPECT_EQ(x.front_face->v, y.front_face->v) << x.name;
      EXPECT_EQ(x.front_face->distance_px, y.front_face->distance_px) << x.name;
    }
    EXPECT_EQ(x.position_base, y.position_base) << x.name;
    EXPECT_EQ(x.half_extents, y.half_extents) << x.name;
    EXPECT_EQ(x.upright, y.upright) << x.name;
    EXPECT_EQ(x.mask_runs, y.mask_runs) << x.name;
  }
  ASSERT_EQ(a.arm.has_value(), b.arm.has_value());
  if (a.arm) {
    EXPECT_EQ(a.arm->joints, b.arm->joints);
    EXPECT_EQ(a.arm->tcp_base, b.arm->tcp_base);
    EXPECT_EQ(a.arm->gripper_opening_m, b.arm->gripper_opening_m);
  }
  ASSERT_EQ(a.free_spots.size(), b.free_spots.size());
  for (std::size_t i = 0; i < a.free_spots.size(); ++i) {
    EXPECT_EQ(a.free_spots[i].u, b.free_spots[i].u);
    EXPECT_EQ(a.free_spots[i].v, b.free_spots[i].v);
    EXPECT_EQ(a.free_spots[i].point_base, b.free_spots[i].point_base);
    EXPECT_EQ(a.free_spots[i].clearance_m, b.free_spots[i].clearance_m);
  }
}

TEST(SceneTruthFile, WriterToReaderGivesEveryFieldBackExactly) {
  const SceneTruth written = handBuilt();
  const SceneTruth read = parseSceneTruth(toJson(written));
  expectSame(read, written);
  ASSERT_NE(read.find("box"), nullptr);
  EXPECT_FALSE(read.find("box")->front_face.has_value());
  EXPECT_EQ(read.find("plate"), nullptr);
  // Nothing held is null in the file and nullopt back.
  SceneTruth empty_hand = written;
  empty_hand.held_object.reset();
  EXPECT_FALSE(parseSceneTruth(toJson(empty_hand)).held_object.has_value());
  // The arm block is optional for a reader (a hand-written file); written, it comes back whole.
  SceneTruth no_arm = written;
  no_arm.arm.reset();
  EXPECT_EQ(toJson(no_arm).find("\"arm\""), std::string::npos);
  EXPECT_FALSE(parseSceneTruth(toJson(no_arm)).arm.has_value());
}

// The problem's message, or "" when `edit`ed JSON of the hand-built truth parses.
std::string errorOf(const std::function<void(json&)>& edit) {
  json j = json::parse(toJson(handBuilt()));
  edit(j);
  try {
    parseSceneTruth(j.dump());
  } catch (const SimError& e) {
    return e.what();
  }
  return "";
}

MATCHER_P(Says, part, "") {
  return arg.rfind("scene truth: ", 0) == 0 && arg.find(part) != std::string::npos &&
         arg.find('\n') == std::string::npos;
}

TEST(SceneTruthFile, NotJsonIsOneClearError) {
  try {
    parseSceneTruth("{\"scene\": ");
    FAIL() << "truncated JSON must throw";
  } catch (const SimError& e) {
    EXPECT_THAT(std::string(e.what()), Says("not JSON"));
  }
  EXPECT_THROW(parseSceneTruth("[1, 2, 3]"), SimError);  // JSON, not a truth
}

TEST(SceneTruthFile, EveryMissingFieldIsNamed) {
  for (const char* name : {"scene", "sequence", "stamp_s", "image", "frame", "objects",
                           "table_height", "held_object", "free_table_spots"}) {
    EXPECT_THAT(errorOf([&](json& j) { j.erase(name); }),
                Says(std::string(name) + " is missing"));
  }
  for (const char* name : {"name", "visible_pixels", "bbox", "interior_pixel", "front_face_pixel",
                           "position_base", "half_extents", "upright", "mask_rle"}) {
    EXPECT_THAT(errorOf([&](json& j) { j["objects"][1].erase(name); }),
                Says(std::string("objects[1].") + name + " is missing"));
  }
  EXPECT_THAT(errorOf([](json& j) { j["objects"][0]["front_face_pixel"].erase("distance_px"); }),
              Says("objects[0].front_face_pixel.distance_px is missing"));
  EXPECT_THAT(errorOf([](json& j) { j["image"].erase("height"); }), Says("image.height is missing"));
  EXPECT_THAT(errorOf([](json& j) { j["free_table_spots"][0].erase("clearance_m"); }),
              Says("free_table_spots[0].clearance_m is missing"));
}

TEST(SceneTruthFile, WrongTypesAreNamed) {
  EXPECT_THAT(errorOf([](json& j) { j["stamp_s"] = "soon"; }), Says("stamp_s is not a number"));
  EXPECT_THAT(errorOf([](json& j) { j["scene"] = 3; }), Says("scene is not a string"));
  EXPECT_THAT(errorOf([](json& j) { j["sequence"] = -1; }), Says("sequence is not a non-negative"));
  EXPECT_THAT(errorOf([](json& j) { j["objects"] = json::object(); }),
              Says("objects is not an array"));
  EXPECT_THAT(errorOf([](json& j) { j["objects"][0]["upright"] = "yes"; }),
              Says("objects[0].upright is not true or false"));
  EXPECT_THAT(errorOf([](json& j) { j["objects"][0]["position_base"] = {1.0, 2.0}; }),
              Says("objects[0].position_base is not [x, y, z]"));
  EXPECT_THAT(errorOf([](json& j) { j["objects"][0]["half_extents"][1] = nullptr; }),
              Says("objects[0].half_extents[1] is not a number"));
  EXPECT_THAT(errorOf([](json& j) { j["objects"][0]["interior_pixel"]["u"] = 1.5; }),
              Says("objects[0].interior_pixel.u is not an integer"));
  EXPECT_THAT(errorOf([](json& j) { j["held_object"] = 7; }), Says("held_object"));
  EXPECT_THAT(errorOf([](json& j) { j["free_table_spots"][0]["pixel"] = "here"; }),
              Says("free_table_spots[0].pixel is not an object"));
  EXPECT_THAT(errorOf([](json& j) { j["frame"] = "camera_color_optical_frame"; }),
              Says("frame is \"camera_color_optical_frame\", not \"base\""));
}

TEST(SceneTruthFile, AMalformedArmBlockIsNamed) {
  EXPECT_THAT(errorOf([](json& j) { j["arm"].erase("tcp"); }), Says("arm.tcp is missing"));
  EXPECT_THAT(errorOf([](json& j) { j["arm"]["joints"] = json::array(); }), Says("arm.joints"));
  EXPECT_THAT(errorOf([](json& j) { j["arm"]["joints"]["panda_joint2"] = "x"; }),
              Says("arm.joints.panda_joint2 is not a number"));
  EXPECT_THAT(errorOf([](json& j) { j["arm"]["gripper_opening"] = nullptr; }),
              Says("arm.gripper_opening"));
}

TEST(SceneTruthFile, NonFiniteNumbersAreRefused) {
  // JSON has no NaN or infinity; a number too large for a double reads as infinity.
  const std::string huge = "1e999";
  std::string text = toJson(handBuilt());
  const std::string table = "\"table_height\": -0.06";
  ASSERT_NE(text.find(table), std::string::npos);
  text.replace(text.find(table), table.size(), "\"table_height\": " + huge);
  try {
    parseSceneTruth(text);
    FAIL() << "an infinite table height must throw";
  } catch (const SimError& e) {
    // Either the JSON parser refuses the literal or the reader refuses the infinity.
    EXPECT_TRUE(std::string(e.what()).find("table_height is not finite") != std::string::npos ||
                std::string(e.what()).find("not JSON") != std::string::npos)
        << e.what();
  }
  EXPECT_THAT(errorOf([](json& j) { j["objects"][0]["position_base"][0] = 1e308 * 10; }),
              Says("objects[0].position_base[0] is not a number"));  // written as null
}

TEST(SceneTruthFile, PixelsAndMasksOutsideTheImageAreRefused) {
  EXPECT_THAT(errorOf([](json& j) { j["image"]["width"] = 0; }), Says("image.width 0 is outside"));
  EXPECT_THAT(errorOf([](json& j) { j["objects"][0]["interior_pixel"]["u"] = 4; }),
              Says("objects[0].interior_pixel.u 4 is outside [0, 3]"));
  EXPECT_THAT(errorOf([](json& j) { j["objects"][0]["front_face_pixel"]["v"] = -1; }),
              Says("objects[0].front_face_pixel.v -1 is outside [0, 2]"));
  EXPECT_THAT(errorOf([](json& j) { j["free_table_spots"][0]["pixel"]["v"] = 3; }),
              Says("free_table_spots[0].pixel.v 3 is outside"));
  EXPECT_THAT(errorOf([](json& j) { j["objects"][0]["interior_pixel"]["distance_px"] = -1.0; }),
              Says("objects[0].interior_pixel.distance_px is negative"));
  EXPECT_THAT(errorOf([](json& j) { j["objects"][0]["mask_rle"] = {1, 3, 5}; }),
              Says("objects[0].mask_rle has an odd length"));
  EXPECT_THAT(errorOf([](json& j) { j["objects"][0]["mask_rle"] = {10, 5}; }),
              Says("objects[0].mask_rle run 10+5 leaves the image"));
  EXPECT_THAT(errorOf([](json& j) { j["objects"][0]["mask_rle"] = {5, 1, 1, 3}; }),
              Says("objects[0].mask_rle runs are not ascending"));
  EXPECT_THAT(errorOf([](json& j) { j["objects"][0]["visible_pixels"] = 5; }),
              Says("objects[0].visible_pixels 5 disagrees with mask_rle's 4 pixels"));
}

TEST(SceneTruthFile, ReadsAFileAndNamesItInErrors) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("pats_scene_truth_file_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "truth.json";
  std::ofstream(path) << toJson(handBuilt());
  expectSame(readSceneTruthFile(path), handBuilt());
  std::ofstream(path) << "{\"scene\": \"cabinet1\"}";
  try {
    readSceneTruthFile(path);
    FAIL() << "a truth without its fields must throw";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sequence is missing"), std::string::npos) << e.what();
  }
  EXPECT_THROW(readSceneTruthFile(dir / "absent.json"), SimError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pats::sim
