// Whole pick-and-places on the simulator's scenes, in-process and as fast as the CPU allows (no
// DDS, no real-time pacing): per object, the trial's simulated operator (app/cli/trial) and the
// executor's own planning (TaskPlanner) and step lists (graspSteps / placeSteps) run against
// pats::sim::Simulator, and the attempt is judged by the trial's judge (attempt_judge.hpp) from
// the simulator's truth. Objects that fail stay where they are, like in the trial.
//
// Grasp points as the trial taps them: the front face, the same face lower and higher, the
// interior, the next one when the planner rejects one. Place: the free table spots of the truth
// in the trial's order (operator_taps.hpp), up to 6 on rejection.
//
// Prints per object the outcome and the reason of a failure (planning rejection, the step during
// which the object slipped out, fell over, off target), the object's slip in the hand (its
// displacement relative to the TCP from the close to the end of each step), and per scene and
// overall the number of successes. Asserts nothing.
//
// Usage: executor_sim_pick_bench [--scene S] [--object NAME] [--seed N] [--speed-limit-scale X]
//                                [--grasp-force N] [--verbose] [--trace]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "attempt_judge.hpp"
#include "pats/executor/execution_steps.hpp"
#include "operator_taps.hpp"
#include "pats/motion/robot_configs.hpp"
#include "pats/sim/scene_truth.hpp"
#include "pats/sim/sim_error.hpp"
#include "pats/sim/simulator.hpp"
#include "scene_truth_file.hpp"
#include "pats/executor/task_planner.hpp"
#include "pats/executor/trajectory_building.hpp"

namespace {

namespace sim = pats::sim;
namespace ex = pats::executor;
namespace trial = pats::cli::trial;
using Clock = std::chrono::steady_clock;

// As pats-sim in a trial: its default jitter, no shadows (pats-sim's default).
constexpr double kJitterM = 0.005;
constexpr double kJitterYaw = 0.1;
constexpr int kMinVisiblePixels = 50;  // trial_runner.cpp
constexpr int kPlaceTargets = 6;       // trial_runner.cpp
constexpr double kTick = 0.01;         // s of simulation between checks (the driver's ~100 Hz states)
constexpr double kGripperSettleS = 0.1;       // app/sim/sim_driver.cpp
constexpr double kMoveWidthTolerance = 0.005;  // app/sim/sim_driver.cpp
constexpr double kGripperTimeoutS = 15.0;      // ExecutorOptions::gripperTimeout
constexpr double kTrajectorySlackS = 10.0;     // ExecutorOptions::trajectorySlack
constexpr double kBetweenRequestsS = 1.0;      // holding at home between grasp and place
constexpr double kSettleS = 1.0;               // TrialOptions::settle_s
constexpr int kShelfInsetPx = 3;               // trial_runner.cpp

struct Options {
  std::vector<std::string> scenes = {"cabinet1", "cabinet2", "tabletop"};
  std::string object;
  std::uint64_t seed = 1;
  ex::TaskPlannerOptions planner;
  ex::GripperSettings gripper;
  bool verbose = false;
  bool trace = false;  ///< the held object every 50 ms of a motion
};

bool sim_grasping(const sim::Simulator& s) { return s.gripperState().grasping; }

trial::SceneTruthFile truthNow(sim::Simulator& s) {
  return trial::parseSceneTruth(sim::toJson(sim::captureSceneTruth(s)));
}

ex::CameraCloud cloudOf(const sim::RgbdFrame& frame) {
  ex::CameraCloud cloud;
  cloud.frameId = frame.info.frame_id;
  cloud.cloud.width = frame.color.width;
  cloud.cloud.height = frame.color.height;
  for (const auto& p : frame.cloud) cloud.cloud.points.emplace_back(p.x, p.y, p.z);
  return cloud;
}

Eigen::VectorXd armOf(const sim::Simulator& s) {
  const auto joints = s.jointState();
  Eigen::VectorXd q(static_cast<Eigen::Index>(sim::kArmJointCount));
  for (std::size_t i = 0; i < sim::kArmJointCount; ++i) q[static_cast<Eigen::Index>(i)] = joints.positions[i];
  return q;
}

// The executor's step list run against the simulator, as pats-executor runs it against pats-sim:
// a trajectory step ends when the arm is at its last point (the executor's arrival tolerance),
// a gripper step when the hand's command has a result (pats-sim's rule); the hand must still
// report a grasp after a step that says so. Also measures how far the object moves in the hand.
class StepRunner {
 public:
  // `target`: the object the steps grasp or place (the hand may touch it).
  StepRunner(sim::Simulator& s, std::vector<std::string> joint_names, std::string target, bool verbose, bool trace)
      : sim_(s), names_(std::move(joint_names)), verbose_(verbose), trace_(trace), target_(std::move(target)) {}

  // Empty when every step ran; else why it stopped (the executor's wording).
  std::string run(const std::vector<ex::ExecutionStep>& steps) {
    for (const auto& step : steps) {
      std::string failure =
          step.kind == ex::ExecutionStep::Kind::kTrajectory ? trajectory(step) : gripper(step);
      if (failure.empty() && step.mustStillHold && !sim_.gripperState().grasping) {
        const auto held = sim_.heldObject();
        failure = "the object slipped out of the hand during " + step.what +
                  (held ? " (the hand reports no grasp, though both pads touch " + *held + ")" : "");
      }
      noteSlip(step.what);
      if (verbose_ && !tracked_ && released_) {
        const auto o = sim_.object(*released_);
        const double tilt = std::acos(std::clamp(o.base_from_object.linear()(2, 2), -1.0, 1.0));
        const Eigen::Vector3d p = o.base_from_object.translation();
        std::printf("      after %s: released %s tilted %.1f deg, at (%.3f, %.3f, %.3f)\n", step.what.c_str(),
                    released_->c_str(), tilt * 180.0 / M_PI, p.x(), p.y(), p.z());
      }
      if (!failure.empty()) return failure;
    }
    return {};
  }

  // The object whose offset from the TCP is tracked (after the close), or none.
  void track(std::optional<std::string> object) {
    tracked_ = std::move(object);
    if (tracked_) {
      reference_ = tcpFromObject();
      if (verbose_) {
        const Eigen::Vector3d p = 1e3 * reference_.translation();
        std::printf("      closed on %s: its origin at (%.1f, %.1f, %.1f) mm in the TCP frame (z along the approach, y across the jaws)\n",
                    tracked_->c_str(), p.x(), p.y(), p.z());
      }
    }
    max_slip_ = 0.0;
    slip_where_.clear();
  }
  double maxSlip() const { return max_slip_; }
  const std::string& slipWhere() const { return slip_where_; }

 private:
  Eigen::Isometry3d tcpFromObject() const {
    return sim_.tcpPose().inverse() * sim_.object(*tracked_).base_from_object;
  }

  // What the arm touches outside itself (why a motion is blocked).
  std::string armContacts() const {
    std::string out;
    for (const auto& c : sim_.contacts()) {
      const bool arm1 = c.body1.rfind("panda_", 0) == 0;
      const bool arm2 = c.body2.rfind("panda_", 0) == 0;
      if (arm1 == arm2 || (tracked_ && (c.body1 == *tracked_ || c.body2 == *tracked_))) continue;
      const std::string pair = (arm1 ? c.body1 : c.body2) + " on " + (arm1 ? c.body2 + "/" + c.geom2 : c.body1 + "/" + c.geom1);
      if (out.find(pair) == std::string::npos) out += (out.empty() ? "" : ", ") + pair;
    }
    return out;
  }

  // The first collision (> kHitForce) of the arm with the furniture and of the held object with
  // anything but the hand, per attempt: what a slip or a blocked motion started with.
  void noteHits(const std::string& what) {
    constexpr double kHitForce = 5.0;  // N
    if (!arm_hit_.empty() && !knock_.empty() && (!tracked_ || !object_hit_.empty())) return;
    constexpr double kPushForce = 0.5;  // N, enough to topple a light object
    for (const auto& c : sim_.contacts()) {
      if (c.normal_force_n < kPushForce) continue;
      for (const auto& [self, other, other_geom] : {std::tuple{c.body1, c.body2, c.geom2}, std::tuple{c.body2, c.body1, c.geom1}}) {
        const bool self_arm = self.rfind("panda_", 0) == 0;
        const bool other_arm = other.rfind("panda_", 0) == 0;
        const bool other_fixed = other == "world" || other == "furniture";
        char text[200];
        if (self_arm && other_fixed && arm_hit_.empty() && c.normal_force_n >= kHitForce) {
          std::snprintf(text, sizeof text, "%s hit %s/%s (%.0f N) during %s", self.c_str(), other.c_str(),
                        other_geom.c_str(), c.normal_force_n, what.c_str());
          arm_hit_ = text;
        }
        // The arm on a movable object other than the one it grasps (before the release) or holds.
        const bool grasped_one = (!released_ && other == target_) || (tracked_ && other == *tracked_);
        if (self_arm && !other_arm && !other_fixed && !grasped_one && knock_.empty()) {
          std::snprintf(text, sizeof text, "%s pushed %s%s (%.0f N) during %s", self.c_str(),
                        released_ && other == *released_ ? "the released " : "", other.c_str(), c.normal_force_n,
                        what.c_str());
          knock_ = text;
        }
        if (tracked_ && self == *tracked_ && !other_arm && object_hit_.empty() && c.normal_force_n >= kHitForce &&
            !(other_geom == sim::kPlaceTableGeom && what == "the lowering")) {
          std::snprintf(text, sizeof text, "the held object hit %s/%s (%.0f N) during %s", other.c_str(),
                        other_geom.c_str(), c.normal_force_n, what.c_str());
          object_hit_ = text;
        }
      }
    }
  }

 public:
  // "; " + the collisions noted, or empty.
  std::string hits() const {
    std::string out;
    for (const auto* h : {&object_hit_, &arm_hit_, &knock_}) {
      if (!h->empty()) out += "; " + *h;
    }
    return out;
  }

 private:
  // The pads' contacts with the held object: normal and friction force (N) of each.
  std::string padForces() const {
    std::string out;
    for (const auto& c : sim_.contacts()) {
      const bool pad1 = c.geom1 == "left_pad" || c.geom1 == "right_pad";
      const bool pad2 = c.geom2 == "left_pad" || c.geom2 == "right_pad";
      if (!tracked_ || (c.body1 != *tracked_ && c.body2 != *tracked_)) continue;
      if (!pad1 && !pad2) {  // the held object touches something else
        char text[160];
        std::snprintf(text, sizeof text, " [%s %.1f N]", (c.body1 == *tracked_ ? c.body2 + "/" + c.geom2 : c.body1 + "/" + c.geom1).c_str(),
                      c.normal_force_n);
        out += text;
        continue;
      }
      char text[80];
      std::snprintf(text, sizeof text, " %s %.1f/%.1f", (pad1 ? c.geom1 : c.geom2).c_str(), c.normal_force_n,
                    c.friction_force_n);
      out += text;
    }
    return out.empty() ? " none" : out;
  }

  void noteSlip(const std::string& what) {
    if (!tracked_) return;
    const double slip = (tcpFromObject().translation() - reference_.translation()).norm();
    if (verbose_) {
      std::printf("      after %s: object %.1f mm from where the hand closed on it; width %.1f mm; pad contacts (N normal/friction):%s\n",
                  what.c_str(), 1e3 * slip, 1e3 * sim_.gripperState().width_m, padForces().c_str());
    }
    if (slip > max_slip_) {
      max_slip_ = slip;
      slip_where_ = what;
    }
  }

  std::string trajectory(const ex::ExecutionStep& step) {
    const auto& t = step.trajectory;
    if (t.positions.empty()) return {};
    sim::JointTrajectory command;
    command.joint_names = names_;
    for (std::size_t i = 0; i < t.positions.size(); ++i) {
      if (i >= t.times.size() || t.times[i] <= 0.0) continue;  // as toJointTrajectory
      sim::JointTrajectoryPoint point;
      point.positions.assign(t.positions[i].data(), t.positions[i].data() + t.positions[i].size());
      if (i < t.velocities.size()) {
        point.velocities.assign(t.velocities[i].data(), t.velocities[i].data() + t.velocities[i].size());
      }
      point.time_from_start = t.times[i];
      command.points.push_back(std::move(point));
    }
    try {
      sim_.followTrajectory(command);
    } catch (const sim::SimError& e) {
      return "the driver refused " + step.what + ": " + e.what();
    }
    const Eigen::VectorXd& goal = t.positions.back();
    const double limit = 2.0 * t.duration() + kTrajectorySlackS;
    const ex::ArrivalTolerance tolerance;
    for (double elapsed = 0.0;; elapsed += kTick) {
      const auto joints = sim_.jointState();
      ex::ArmState arm;
      arm.positions.resize(static_cast<Eigen::Index>(sim::kArmJointCount));
      arm.velocities.resize(static_cast<Eigen::Index>(sim::kArmJointCount));
      for (std::size_t i = 0; i < sim::kArmJointCount; ++i) {
        arm.positions[static_cast<Eigen::Index>(i)] = joints.positions[i];
        arm.velocities[static_cast<Eigen::Index>(i)] = joints.velocities[i];
      }
      if (ex::hasArrived(arm, goal, tolerance)) return {};
      if (trace_ && !tracked_ && released_ && std::fmod(elapsed + 1e-9, 0.05) < kTick) {
        const auto o = sim_.object(*released_);
        std::string touching;
        for (const auto& c : sim_.contacts()) {
          if (c.body1 != *released_ && c.body2 != *released_) continue;
          char text[120];
          std::snprintf(text, sizeof text, " %s/%s %.1f", (c.body1 == *released_ ? c.body2 : c.body1).c_str(),
                        (c.body1 == *released_ ? c.geom2 : c.geom1).c_str(), c.normal_force_n);
          touching += text;
        }
        std::printf("        t %5.2f  released object tilt %5.1f deg at (%.3f %.3f %.3f); touching:%s\n", elapsed,
                    std::acos(std::clamp(o.base_from_object.linear()(2, 2), -1.0, 1.0)) * 180.0 / M_PI,
                    o.base_from_object.translation().x(), o.base_from_object.translation().y(),
                    o.base_from_object.translation().z(), touching.c_str());
      }
      if (trace_ && tracked_ && std::fmod(elapsed + 1e-9, 0.05) < kTick) {
        const Eigen::Isometry3d tcp = sim_.tcpPose();
        const Eigen::Isometry3d rel = tcp.inverse() * sim_.object(*tracked_).base_from_object;
        const Eigen::Vector3d d = 1e3 * (rel.translation() - reference_.translation());
        const double turn = Eigen::AngleAxisd(rel.linear() * reference_.linear().transpose()).angle();
        std::printf("        t %5.2f  slip (%6.1f %6.1f %6.1f) mm turn %5.1f deg  width %5.1f mm  tcp z-axis (%.2f %.2f %.2f) pads:%s\n",
                    elapsed, d.x(), d.y(), d.z(), turn * 180.0 / M_PI, 1e3 * sim_.gripperState().width_m,
                    tcp.linear()(0, 2), tcp.linear()(1, 2), tcp.linear()(2, 2), padForces().c_str());
      }
      const auto result = sim_.trajectoryResult();
      if (elapsed > limit || result.status == sim::TrajectoryStatus::kAborted) {
        sim_.stop();
        char text[300];
        std::snprintf(text, sizeof text, "the arm did not reach the end of %s (a joint still %.3f rad away; driver: %s %s)",
                      step.what.c_str(), ex::maxJointDistance(arm.positions, goal), sim::toString(result.status),
                      result.message.c_str());
        const std::string touching = armContacts();
        return text + (touching.empty() ? std::string() : "; touching: " + touching);
      }
      // Collisions are looked for at every physics step: a brush that topples a light object
      // lasts a few milliseconds.
      for (double dt = 0.0; dt < kTick - 1e-9; dt += sim_.timestep()) {
        sim_.step();
        noteHits(step.what);
      }
    }
  }

  std::string gripper(const ex::ExecutionStep& step) {
    double target = 0.0;
    try {
      if (step.gripperMode == ex::GripperMode::kMove) {
        if (tracked_) released_ = tracked_;
        tracked_.reset();  // an opening hand lets go: the slip is measured while it holds
        sim_.gripperMove(step.gripperWidth, step.gripperSpeed);
        target = step.gripperWidth;
      } else if (step.gripperMode == ex::GripperMode::kGrasp) {
        sim_.gripperGrasp(step.gripperForce, step.gripperSpeed);
      } else {
        sim_.gripperStop();
        return {};
      }
    } catch (const sim::SimError&) {
      return "the hand refused the command while " + step.what;
    }
    const bool grasp = step.gripperMode == ex::GripperMode::kGrasp;
    for (double elapsed = 0.0; elapsed <= kGripperTimeoutS; elapsed += kTick) {
      sim_.advance(kTick);
      const auto state = sim_.gripperState();
      if (elapsed + kTick < kGripperSettleS || state.moving) continue;
      if (grasp) {
        if (!state.grasping) return "nothing between the fingers: the hand closed on empty space";
        track(sim_.heldObject());
      } else if (std::abs(state.width_m - target) > kMoveWidthTolerance) {
        return "the hand did not reach its opening while " + step.what;
      }
      return {};
    }
    sim_.stop();
    return "the hand did not answer while " + step.what + "; stopped";
  }

  sim::Simulator& sim_;
  std::vector<std::string> names_;
  bool verbose_;
  bool trace_;
  std::optional<std::string> tracked_;
  std::optional<std::string> released_;  // the object the last opening let go of
  Eigen::Isometry3d reference_ = Eigen::Isometry3d::Identity();
  double max_slip_ = 0.0;
  std::string slip_where_;
  std::string arm_hit_;
  std::string object_hit_;
  std::string knock_;
  std::string target_;
};

// The trial's grasp points: front face, the same face lower and higher (half-way to the mask's
// edge in the column), the interior; each inside the mask, no repeats.
std::vector<pats::grasp::Pixel> graspCandidates(const trial::TruthObject& object) {
  std::vector<cv::Point> ordered = trial::frontFacePoints(object);
  ordered.push_back(object.interior);
  std::vector<pats::grasp::Pixel> out;
  std::vector<cv::Point> seen;
  for (const cv::Point& p : ordered) {
    if (object.mask(p) == 0 || std::find(seen.begin(), seen.end(), p) != seen.end()) continue;
    seen.push_back(p);
    out.push_back({p.x, p.y});
  }
  return out;
}

struct Result {
  bool success = false;
  std::string text;
};

struct Target {
  cv::Point pixel;
  trial::Vec3 point{};
};

// Free spots of `truth` in the trial's order (operator_taps.hpp), at most `count`.
std::vector<Target> tableTargets(const trial::SceneTruthFile& truth, std::size_t count) {
  std::vector<Target> out;
  for (const auto& spot : trial::placeOrder(truth.free_spots)) {
    if (out.size() >= count) break;
    out.push_back({spot.pixel, spot.point});
  }
  return out;
}

// The table as the operator sees it before a place: objects on it and the spots in tap order (base, m).
void printTable(const trial::SceneTruthFile& truth) {
  for (const auto& o : truth.objects) {
    if (std::abs(o.position[2] - o.half_extents[2] - truth.table_height) > 0.03) continue;
    std::printf("      on the table: %-18s at (%.2f, %.2f), half extents (%.3f, %.3f, %.3f)\n", o.name.c_str(),
                o.position[0], o.position[1], o.half_extents[0], o.half_extents[1], o.half_extents[2]);
  }
  for (const auto& spot : trial::placeOrder(truth.free_spots)) {
    std::printf("      spot (%d, %d) at (%.2f, %.2f), reach %.2f m, clearance %.2f m\n", spot.pixel.x, spot.pixel.y,
                spot.point[0], spot.point[1], std::hypot(spot.point[0], spot.point[1]), spot.clearance_m);
  }
}

struct PlaceRun {
  std::optional<trial::Vec3> target;  // where the accepted place aims
  std::string error;                  // rejections or the failed step; empty when it ran
};

// The place of the held object at the first target the planner accepts, run to its end.
PlaceRun placeHeld(sim::Simulator& s, ex::TaskPlanner& planner, const Options& options, StepRunner& runner,
                   const ex::PlannedGrasp& held, const std::vector<Target>& targets, const Eigen::VectorXd& home) {
  PlaceRun out;
  if (targets.empty()) {
    out.error = "no free spot on the table";
    return out;
  }
  const sim::RgbdFrame frame = s.renderRgbd();
  const ex::CameraCloud cloud = cloudOf(frame);
  const Eigen::VectorXd start = armOf(s);
  std::string rejections;
  for (const auto& target : targets) {
    auto planned = planner.planPlace(cloud, {target.pixel.x, target.pixel.y}, frame.info.base_from_camera, held.held,
                                     start, home, held.preshape);
    if (!planned) {
      rejections += "place at (" + std::to_string(target.pixel.x) + ", " + std::to_string(target.pixel.y) +
                    ") rejected: " + planned.rejection().reason + "; ";
      continue;
    }
    out.target = target.point;
    if (std::string failure = runner.run(ex::placeSteps(planned.value(), options.gripper)); !failure.empty()) {
      out.error = "place failed: " + failure;
    }
    return out;
  }
  out.error = rejections.substr(0, rejections.size() - 2);
  return out;
}

// One object as the trial's first try: select, grasp at the trial's points, place on a free spot.
// `held`: what the executor believes the hand holds (from its grasp plan), updated here.
Result pickAndPlace(sim::Simulator& s, ex::TaskPlanner& planner, const Options& options, const std::string& name,
                    const Eigen::VectorXd& home, std::optional<ex::PlannedGrasp>& held) {
  trial::AttemptObservation obs;
  obs.object = name;
  obs.before = truthNow(s);
  const trial::TruthObject* object = obs.before.find(name);
  const auto judged = [&](std::string extra) {
    const trial::Verdict v = trial::judgeAttempt(obs);
    return Result{v.success, (v.success ? std::string("OK") : "FAIL: " + v.reason) + extra};
  };
  if (held) {
    obs.workflow_error = "grasp rejected: the hand already holds an object: place it first";
    return judged("");
  }
  if (object == nullptr || object->visible_pixels < kMinVisiblePixels) {
    obs.workflow_error = "not visible";
    return judged("");
  }
  StepRunner runner(s, planner.jointNames(), name, options.verbose, options.trace);

  // Grasp.
  const sim::RgbdFrame frame = s.renderRgbd();
  const ex::CameraCloud cloud = cloudOf(frame);
  pats::grasp::Mask mask;
  mask.width = object->mask.cols;
  mask.height = object->mask.rows;
  mask.data.assign(object->mask.begin(), object->mask.end());
  const Eigen::VectorXd start = armOf(s);
  if (options.verbose) {
    std::printf("      arm at");
    for (Eigen::Index j = 0; j < start.size(); ++j) std::printf(" %.4f", start[j]);
    std::printf("\n");
  }
  std::optional<ex::PlannedGrasp> grasp;
  std::string rejections;
  for (const auto& pixel : graspCandidates(*object)) {
    auto planned = planner.planGrasp(cloud, mask, pixel, frame.info.base_from_camera, start, home);
    if (planned) {
      grasp = std::move(planned.value());
      if (options.verbose) {
        std::printf("      grasp at (%d, %d): %s, %.1f cm wide\n", pixel.u, pixel.v,
                    pats::grasp::toString(grasp->geometry.type), 100.0 * grasp->geometry.width);
        // The held object's box (from the visible points) against the truth, in base.
        const Eigen::Isometry3d box = grasp->graspPose * grasp->held.tcpFromBox;
        const Eigen::Vector3d h = grasp->held.boxHalfExtents;
        std::printf("      held box: z %.3f .. %.3f m (truth %.3f .. %.3f), half extents %.3f %.3f %.3f (truth %.3f %.3f %.3f)\n",
                    box.translation().z() - h.z(), box.translation().z() + h.z(),
                    object->position[2] - object->half_extents[2], object->position[2] + object->half_extents[2], h.x(),
                    h.y(), h.z(), object->half_extents[0], object->half_extents[1], object->half_extents[2]);
      }
      break;
    }
    rejections += "grasp at (" + std::to_string(pixel.u) + ", " + std::to_string(pixel.v) +
                  ") rejected: " + planned.rejection().reason + "; ";
  }
  if (!grasp) {
    obs.workflow_error = rejections.empty() ? "no grasp point" : rejections.substr(0, rejections.size() - 2);
    return judged("");
  }
  char slip[160] = "";
  const auto slipText = [&] {
    if (runner.slipWhere().empty()) return runner.hits().empty() ? std::string() : " [" + runner.hits().substr(2) + "]";
    std::snprintf(slip, sizeof slip, " [%s grasp; slip in the hand up to %.1f mm, at %s",
                  pats::grasp::toString(grasp->geometry.type), 1e3 * runner.maxSlip(), runner.slipWhere().c_str());
    return std::string(slip) + runner.hits() + "]";
  };
  const std::string grasp_failure = runner.run(ex::graspSteps(*grasp, options.gripper));
  // As the executor: after the grasp steps the hand holds what the gripper says it holds.
  if (sim_grasping(s)) held = grasp;
  if (!grasp_failure.empty()) {
    obs.workflow_error = "grasp failed: " + grasp_failure;
    obs.after_grasp = truthNow(s);
    return judged(slipText());
  }
  s.advance(kBetweenRequestsS);  // the operator looks and taps the target
  obs.after_grasp = truthNow(s);

  // Place: free spots in the trial's order.
  if (options.verbose) printTable(*obs.after_grasp);
  const PlaceRun place = placeHeld(s, planner, options, runner, *grasp, tableTargets(*obs.after_grasp, kPlaceTargets), home);
  obs.target = place.target;
  obs.workflow_error = place.error;
  if (place.target && !sim_grasping(s)) held.reset();
  s.advance(kSettleS);
  obs.after_place = truthNow(s);
  return judged(slipText());
}

// After a failed try, what the hand still holds is put down as the trial does: on every free
// table spot, then back where the object first stood. Returns what happened.
std::string putDown(sim::Simulator& s, ex::TaskPlanner& planner, const Options& options,
                    const trial::SceneTruthFile& initial, const Eigen::VectorXd& home,
                    std::optional<ex::PlannedGrasp>& held) {
  const trial::SceneTruthFile truth = truthNow(s);
  std::vector<Target> targets = tableTargets(truth, truth.free_spots.size());
  if (truth.held_object) {
    if (const trial::TruthObject* was = initial.find(*truth.held_object)) {
      const int u = was->interior.x;
      int v = was->interior.y;
      while (v + 1 < was->mask.rows && was->mask(v + 1, u) != 0) ++v;
      targets.push_back({cv::Point(u, std::max(0, v - kShelfInsetPx)), was->position});
    }
  }
  StepRunner runner(s, planner.jointNames(), truth.held_object.value_or(""), options.verbose, false);
  const PlaceRun place = placeHeld(s, planner, options, runner, *held, targets, home);
  if (!sim_grasping(s)) held.reset();
  if (!place.error.empty()) return "failed: " + place.error + runner.hits();
  return (held ? "failed: the hand still holds it" : "done") + runner.hits();
}

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> const char* {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--scene") {
      o.scenes = {value()};
    } else if (arg == "--object") {
      o.object = value();
    } else if (arg == "--seed") {
      o.seed = std::strtoull(value(), nullptr, 10);
    } else if (arg == "--speed-limit-scale") {
      o.planner.speedLimitScale = std::atof(value());
    } else if (arg == "--grasp-force") {
      o.gripper.graspForce = std::atof(value());
    } else if (arg == "--verbose") {
      o.verbose = true;
    } else if (arg == "--trace") {
      o.verbose = o.trace = true;
    } else {
      std::fprintf(stderr,
                   "usage: executor_sim_pick_bench [--scene S] [--object NAME] [--seed N] "
                   "[--speed-limit-scale X] [--grasp-force N] [--verbose] [--trace]\n");
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  try {
    if (!parse(argc, argv, options)) return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "executor_sim_pick_bench: %s\n", e.what());
    return 2;
  }
  std::printf("seed %llu, speed limit scale %.2f, grasp force %.0f N\n", static_cast<unsigned long long>(options.seed),
              options.planner.speedLimitScale, options.gripper.graspForce);
  const auto model = pats::motion::ArmModel::load(pats::motion::pandaConfig(PATS_SHARED_DATA_DIR "/robots"));
  int all = 0, all_ok = 0;
  const auto t_all = Clock::now();
  for (const auto& scene : options.scenes) {
    sim::SimulatorOptions sim_options;
    sim_options.seed = options.seed;
    sim_options.object_position_jitter_m = kJitterM;
    sim_options.object_yaw_jitter_rad = kJitterYaw;
    sim_options.camera_shadows = false;
    std::unique_ptr<sim::Simulator> s;
    try {
      s = sim::Simulator::loadScene(scene, sim_options);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "executor_sim_pick_bench: %s\n", e.what());
      return 2;
    }
    ex::TaskPlannerOptions planner_options = options.planner;
    planner_options.seed = static_cast<std::uint32_t>(options.seed + 1);  // as the trial seeds the executor
    ex::TaskPlanner planner(model, planner_options);
    const Eigen::VectorXd home = armOf(*s);
    const trial::SceneTruthFile initial = truthNow(*s);
    std::optional<ex::PlannedGrasp> held;
    int count = 0, ok = 0;
    const auto t_scene = Clock::now();
    for (const auto& object : s->objects()) {
      if (!options.object.empty() && object.name != options.object) continue;
      const auto t0 = Clock::now();
      const double sim_t0 = s->time();
      Result r;
      try {
        r = pickAndPlace(*s, planner, options, object.name, home, held);
        if (held) r.text += "; put down what the hand holds: " + putDown(*s, planner, options, initial, home, held);
      } catch (const std::exception& e) {
        r = {false, std::string("FAIL: error: ") + e.what()};
      }
      ++count;
      ok += r.success ? 1 : 0;
      std::printf("%-9s %-18s %s (%.1f s, %.1f s simulated)\n", scene.c_str(), object.name.c_str(), r.text.c_str(),
                  std::chrono::duration<double>(Clock::now() - t0).count(), s->time() - sim_t0);
      std::fflush(stdout);
    }
    std::printf("%s: %d of %d picked and placed (%.0f s)\n\n", scene.c_str(), ok, count,
                std::chrono::duration<double>(Clock::now() - t_scene).count());
    all += count;
    all_ok += ok;
  }
  std::printf("overall: %d of %d picked and placed at the first try (%.0f s)\n", all_ok, all,
              std::chrono::duration<double>(Clock::now() - t_all).count());
  return 0;
}
