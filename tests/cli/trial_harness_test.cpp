// The trial harness's parts that need no robot: reading pats-sim's truth file, judging an
// attempt from truth states, and the Table I it writes.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>

#include "attempt_judge.hpp"
#include "scene_truth_file.hpp"
#include "trial_table.hpp"

namespace pats::cli::trial {
namespace {

using nlohmann::json;

// A 4 × 3 image with two objects; `cup` at `cup_xyz`, upright or not, optionally held.
json truthJson(std::uint64_t sequence, std::array<double, 3> cup_xyz, bool cup_upright,
               const char* held = nullptr) {
  json j;
  j["scene"] = "cabinet1";
  j["sequence"] = sequence;
  j["stamp_s"] = 1.5 + static_cast<double>(sequence);
  j["image"] = {{"width", 4}, {"height", 3}};
  j["frame"] = "base";
  j["table_height"] = -0.06;
  j["held_object"] = held ? json(held) : json();
  j["objects"] = json::array();
  j["objects"].push_back({{"name", "cup"},
                          {"visible_pixels", 3},
                          {"bbox", {{"u_min", 1}, {"v_min", 0}, {"u_max", 3}, {"v_max", 0}}},
                          {"front_face_pixel", {{"u", 2}, {"v", 0}, {"distance_px", 1.0}}},
                          {"interior_pixel", {{"u", 2}, {"v", 0}, {"distance_px", 1.0}}},
                          {"position_base", cup_xyz},
                          {"half_extents", {0.03, 0.03, 0.05}},
                          {"upright", cup_upright},
                          {"mask_rle", {1, 3}}});
  j["objects"].push_back({{"name", "box"},
                          {"visible_pixels", 2},
                          {"bbox", {{"u_min", 0}, {"v_min", 2}, {"u_max", 1}, {"v_max", 2}}},
                          {"front_face_pixel", nullptr},
                          {"interior_pixel", {{"u", 0}, {"v", 2}, {"distance_px", 1.0}}},
                          {"position_base", {0.7, 0.0, 0.2}},
                          {"half_extents", {0.04, 0.04, 0.04}},
                          {"upright", true},
                          {"mask_rle", {8, 2}}});
  j["free_table_spots"] = json::array();
  j["free_table_spots"].push_back(
      {{"pixel", {{"u", 1}, {"v", 1}}}, {"point_base", {0.48, 0.58, -0.06}}, {"clearance_m", 0.1}});
  return j;
}

SceneTruthFile truth(std::uint64_t sequence, std::array<double, 3> cup_xyz, bool upright = true,
                     const char* held = nullptr) {
  return parseSceneTruth(truthJson(sequence, cup_xyz, upright, held).dump());
}

TEST(SceneTruthFile, ReadsEveryFieldAndDecodesTheMasks) {
  const SceneTruthFile t = truth(2, {0.7, -0.2, 0.25}, true, "cup");
  EXPECT_EQ(t.scene, "cabinet1");
  EXPECT_EQ(t.sequence, 2U);
  EXPECT_EQ(t.width, 4);
  EXPECT_EQ(t.height, 3);
  EXPECT_DOUBLE_EQ(t.table_height, -0.06);
  ASSERT_TRUE(t.held_object.has_value());
  EXPECT_EQ(*t.held_object, "cup");
  ASSERT_EQ(t.objects.size(), 2U);
  const TruthObject* cup = t.find("cup");
  ASSERT_NE(cup, nullptr);
  ASSERT_TRUE(cup->front_face.has_value());
  EXPECT_EQ(*cup->front_face, cv::Point(2, 0));
  EXPECT_EQ(cv::countNonZero(cup->mask), 3);
  EXPECT_EQ(cup->mask(0, 0), 0);
  EXPECT_EQ(cup->mask(0, 1), 255);
  EXPECT_EQ(cup->mask(0, 3), 255);
  const TruthObject* box = t.find("box");
  ASSERT_NE(box, nullptr);
  EXPECT_FALSE(box->front_face.has_value());
  EXPECT_EQ(box->mask(2, 0), 255);
  EXPECT_EQ(box->mask(2, 1), 255);
  EXPECT_EQ(t.find("plate"), nullptr);
  ASSERT_EQ(t.free_spots.size(), 1U);
  EXPECT_EQ(t.free_spots[0].pixel, cv::Point(1, 1));
}

TEST(SceneTruthFile, BadInputIsOneClearError) {
  EXPECT_THROW(parseSceneTruth("not json"), std::runtime_error);
  json j = truthJson(0, {0.7, -0.2, 0.25}, true);
  j["objects"][0]["mask_rle"] = {10, 5};  // leaves the 12-pixel image
  EXPECT_THROW(parseSceneTruth(j.dump()), std::runtime_error);
  j = truthJson(0, {0.7, -0.2, 0.25}, true);
  j.erase("table_height");
  try {
    parseSceneTruth(j.dump());
    FAIL() << "a missing field must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("table_height"), std::string::npos) << e.what();
  }
}

// The cup stands on the shelf at z 0.25, is lifted to 0.40, and placed at (0.50, 0.57) on the
// table (top -0.06; the cup's centre is 0.05 above its bottom).
AttemptObservation goodAttempt() {
  AttemptObservation o;
  o.object = "cup";
  o.before = truth(0, {0.7, -0.2, 0.25});
  o.after_grasp = truth(1, {0.6, -0.1, 0.40}, true, "cup");
  o.after_place = truth(2, {0.50, 0.57, -0.01});
  o.target = Vec3{0.48, 0.58, -0.06};
  return o;
}

TEST(JudgeAttempt, LiftedCarriedReleasedUprightAtTheTargetIsASuccess) {
  const Verdict v = judgeAttempt(goodAttempt());
  EXPECT_TRUE(v.success) << v.reason;
  EXPECT_TRUE(v.reason.empty());
  EXPECT_TRUE(v.lifted && v.released && v.on_table && v.upright && v.at_target);
  ASSERT_TRUE(v.target_error_m.has_value());
  EXPECT_NEAR(*v.target_error_m, std::hypot(0.02, 0.01), 1e-9);
  EXPECT_TRUE(v.disturbed.empty());
}

TEST(JudgeAttempt, EachFailedStepGivesItsReason) {
  auto o = goodAttempt();
  o.after_grasp = truth(1, {0.7, -0.2, 0.25}, true, nullptr);  // the hand closed on nothing
  EXPECT_EQ(judgeAttempt(o).reason, "not in the hand after the grasp");

  o = goodAttempt();
  o.after_grasp = truth(1, {0.7, -0.2, 0.26}, true, "cup");  // held, but only 1 cm up
  EXPECT_EQ(judgeAttempt(o).reason, "held but moved only 0.010 m");

  o = goodAttempt();
  o.after_grasp = truth(1, {0.5, 0.1, 0.05}, true, "cup");  // carried below the shelf: lifted
  EXPECT_TRUE(judgeAttempt(o).success);

  o = goodAttempt();
  o.after_place = truth(2, {0.50, 0.57, -0.01}, true, "cup");
  EXPECT_EQ(judgeAttempt(o).reason, "still in the hand after the place");

  o = goodAttempt();
  o.after_place = truth(2, {0.50, 0.57, -0.03}, false);  // lying on its side
  EXPECT_EQ(judgeAttempt(o).reason, "fell over, lies at (0.50, 0.57, -0.03)");

  o = goodAttempt();
  o.after_place = truth(2, {0.50, 0.70, -0.01});  // 12 cm beside the target
  const Verdict far = judgeAttempt(o);
  EXPECT_FALSE(far.success);
  EXPECT_EQ(far.reason, "0.122 m from the target");

  o = goodAttempt();
  o.after_place = truth(2, {0.30, 0.90, -0.70});  // dropped onto the floor
  EXPECT_EQ(judgeAttempt(o).reason.rfind("not on the table", 0), 0U);

  o = goodAttempt();
  o.after_grasp.reset();
  o.after_place.reset();
  o.workflow_error = "grasp rejected: the approach is blocked";
  EXPECT_EQ(judgeAttempt(o).reason, "grasp rejected: the approach is blocked (not grasped)");
}

TEST(JudgeAttempt, NotesOtherObjectsThatWereKnockedOverOrMoved) {
  auto o = goodAttempt();
  json moved = truthJson(2, {0.50, 0.57, -0.01}, true);
  moved["objects"][1]["upright"] = false;
  o.after_place = parseSceneTruth(moved.dump());
  Verdict v = judgeAttempt(o);
  EXPECT_TRUE(v.success);  // the attempt itself succeeded
  ASSERT_EQ(v.disturbed.size(), 1U);
  EXPECT_EQ(v.disturbed[0], "box knocked over");
  moved["objects"][1]["upright"] = true;
  moved["objects"][1]["position_base"] = {0.7, 0.05, 0.2};
  o.after_place = parseSceneTruth(moved.dump());
  v = judgeAttempt(o);
  ASSERT_EQ(v.disturbed.size(), 1U);
  EXPECT_EQ(v.disturbed[0], "box moved 0.050 m");
}

TryRecord tried(int number, bool success, const std::string& reason = "") {
  TryRecord t;
  t.number = number;
  t.verdict.success = success;
  t.verdict.reason = reason;
  return t;
}

TEST(TrialTable, MarksCountsAndReasonsAsInTableI) {
  std::vector<ObjectResult> results = {
      {"cabinet1", "cup", {tried(1, true)}},
      {"cabinet1", "box", {tried(1, false, "fell over"), tried(2, true)}},
      {"cabinet2", "cup", {tried(1, false, "not grasped"), tried(2, false, "a | b")}},
  };
  EXPECT_EQ(results[0].mark(), "✓");
  EXPECT_EQ(results[1].mark(), "(✓)");
  EXPECT_EQ(results[2].mark(), "✗");
  const TrialSummary s = summarize(results);
  EXPECT_EQ(s.attempts, 3);
  EXPECT_EQ(s.first_try, 1);
  EXPECT_EQ(s.second_try, 1);
  EXPECT_EQ(s.failed, 1);

  const std::string md = toMarkdown(results, {"cabinet1", "cabinet2", "tabletop"});
  EXPECT_NE(md.find("| object | cabinet1 | cabinet2 | tabletop |"), std::string::npos) << md;
  EXPECT_NE(md.find("| cup | ✓ | ✗ | – |"), std::string::npos) << md;
  EXPECT_NE(md.find("| box | (✓) | – | – |"), std::string::npos) << md;
  EXPECT_NE(md.find("1 / 3 at the first try, 1 at the second, 1 failed."), std::string::npos) << md;
  EXPECT_NE(md.find("| cabinet1 | box | 1 | ✗ | fell over |"), std::string::npos) << md;
  EXPECT_NE(md.find("a \\| b"), std::string::npos) << md;  // a '|' in a reason is escaped

  const auto j = toJson(results);
  EXPECT_EQ(j["attempts"], 3);
  EXPECT_EQ(j["first_try_successes"], 1);
  EXPECT_EQ(j["second_try_successes"], 1);
  EXPECT_EQ(j["failures"], 1);
  ASSERT_EQ(j["table"].size(), 3U);
  EXPECT_EQ(j["table"][1]["result"], "second_try");
  EXPECT_EQ(j["table"][1]["tries"][0]["reason"], "fell over");
  EXPECT_EQ(j["table"][2]["mark"], "✗");
  // A try that made no selection (the object still in the hand) has no IoU, not 0.
  EXPECT_TRUE(j["table"][1]["tries"][0]["selection_iou"].is_null());
  results[1].tries[0].selection_iou = 0.97;
  EXPECT_DOUBLE_EQ(toJson(results)["table"][1]["tries"][0]["selection_iou"].get<double>(), 0.97);
}

}  // namespace
}  // namespace pats::cli::trial
