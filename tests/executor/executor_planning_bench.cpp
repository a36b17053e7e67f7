// Benchmark of the executor's planning path on the real mOSD Kinect clouds
// (../shared/data/rgbd/pcl_mosd): for every labelled object (mask from the labels, pixel = the
// mask's interior point farthest from its border) it measures
//   - the grasp geometry (pats::grasp, what the executor runs first) in ms per request on the
//     640×480 cloud (target ≤ 30 ms), and
//   - the whole TaskPlanner::planGrasp (geometry + collision scene from the cloud + IK + OMPL +
//     approach / lift + fine re-check + time parameterisation + carry home), seconds per
//     request (target median ≤ 0.5 s), with the success rate and every rejection's reason.
// A stored cloud has no robot, so the Panda base is placed as `pats grasp` does offline: on the
// dominant support plane, x along the camera's view projected on it, `--base-forward` ahead of
// and `--base-lateral` left of the point under the camera. Prints figures; asserts nothing.
//
// Usage: executor_planning_bench [--repeat N] [--base-forward M] [--base-lateral M] [--seed S]
//                                [--preshape-clearance M] [--contact-radius M] [--explain]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "pats/grasp/cloud_io.hpp"
#include "pats/grasp/grasp_planner.hpp"
#include "pats/grasp/support_plane.hpp"
#include "pats/motion/robot_configs.hpp"
#include "pats/executor/arm_self_filter.hpp"
#include "pats/motion/inverse_kinematics.hpp"
#include "pats/executor/task_planner.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const fs::path kMosdDir = fs::path(PATS_SHARED_DATA_DIR) / "rgbd" / "pcl_mosd";
const char* const kFiles[] = {"test0.pcd", "test16.pcd", "test24.pcd", "test31.pcd", "test35.pcd"};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double rank = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(rank);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (rank - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// base pose in camera_optical (same construction as `pats grasp`'s offline placement).
Eigen::Isometry3d baseInCamera(const pats::grasp::Plane& support, const Eigen::Vector3d& gravity,
                               double forward, double lateral) {
  const Eigen::Vector3d up = -gravity.normalized();
  Eigen::Vector3d ahead = Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ().dot(up) * up;
  ahead.normalize();
  const Eigen::Vector3d left = up.cross(ahead);
  const double t = -support.offset / support.normal.dot(up);
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear().col(0) = ahead;
  base.linear().col(1) = left;
  base.linear().col(2) = up;
  base.translation() = t * up + forward * ahead + lateral * left;
  return base;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3;
  double forward = 0.20;
  double lateral = 0.35;
  std::uint32_t seed = 1;
  bool explain = false;
  double clearance = pats::executor::TaskPlannerOptions{}.preshapeClearance;
  double contact = pats::executor::TaskPlannerOptions{}.targetContactRadius;
  for (int i = 1; i < argc; ++i) explain = explain || std::strcmp(argv[i], "--explain") == 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--repeat") == 0) repeat = std::max(1, std::atoi(argv[i + 1]));
    else if (std::strcmp(argv[i], "--base-forward") == 0) forward = std::atof(argv[i + 1]);
    else if (std::strcmp(argv[i], "--base-lateral") == 0) lateral = std::atof(argv[i + 1]);
    else if (std::strcmp(argv[i], "--preshape-clearance") == 0) clearance = std::atof(argv[i + 1]);
    else if (std::strcmp(argv[i], "--contact-radius") == 0) contact = std::atof(argv[i + 1]);
    else if (std::strcmp(argv[i], "--seed") == 0) seed = static_cast<std::uint32_t>(std::atoi(argv[i + 1]));
  }
  if (!fs::exists(kMosdDir)) {
    std::printf("shared data not found: %s\n", kMosdDir.c_str());
    return 0;
  }
  const auto model = pats::motion::ArmModel::load(pats::motion::pandaConfig(PATS_SHARED_DATA_DIR "/robots"));
  pats::executor::TaskPlannerOptions options;
  options.seed = seed;
  options.preshapeClearance = clearance;
  options.targetContactRadius = contact;
  pats::executor::TaskPlanner planner(model, options);
  const pats::grasp::GraspPlanner geometry;
  const auto ready = model->namedStates().find("ready");
  const Eigen::VectorXd start = ready != model->namedStates().end() ? ready->second : model->midConfiguration();

  std::vector<double> geometry_ms, plan_s, plan_ok_s;
  int objects = 0, proposals = 0, planned = 0;
  std::printf("Panda base %.2f m ahead, %.2f m left of the camera's foot point; %d planning run(s) per object\n",
              forward, lateral, repeat);
  for (const char* name : kFiles) {
    const pats::grasp::OrganizedCloud cloud = pats::grasp::loadOrganizedPcd((kMosdDir / name).string());
    const auto support = pats::grasp::findSupportPlane(cloud);
    if (!support) {
      std::printf("%s: no support plane: %s\n", name, support.rejection().reason.c_str());
      continue;
    }
    const Eigen::Isometry3d base_from_camera =
        baseInCamera(support->plane, support->gravity, forward, lateral).inverse();
    pats::executor::CameraCloud camera;
    camera.cloud = cloud;
    camera.frameId = "camera_optical";
    for (const std::uint32_t id : pats::grasp::objectIdsFromLabels(cloud)) {
      ++objects;
      const pats::grasp::Mask mask = pats::grasp::maskFromLabel(cloud, id);
      const pats::grasp::Pixel tap = pats::grasp::maskInteriorPixel(mask);
      // Geometry alone, gravity from the base frame as online.
      const Eigen::Vector3d gravity = base_from_camera.inverse().linear() * -Eigen::Vector3d::UnitZ();
      bool geometry_ok = false;
      Eigen::Vector3d grasp_in_base = Eigen::Vector3d::Zero();
      std::string kind;
      for (int r = 0; r < 5; ++r) {
        const auto t0 = Clock::now();
        const auto g = geometry.planGrasp(cloud, mask.view(), tap, gravity);
        geometry_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        geometry_ok = g.ok();
        if (g.ok()) {
          grasp_in_base = base_from_camera * g->tcpPose.translation();
          char text[64];
          std::snprintf(text, sizeof text, "%s %.1f cm", pats::grasp::toString(g->type), 100.0 * g->width);
          kind = text;
        }
      }
      if (!geometry_ok) {
        const auto g = geometry.planGrasp(cloud, mask.view(), tap, gravity);
        std::printf("%-10s object %2u: no grasp geometry: %s\n", name, id, g.rejection().reason.c_str());
        continue;
      }
      ++proposals;
      int ok_runs = 0;
      std::string last_reason;
      std::vector<double> times;
      for (int r = 0; r < repeat; ++r) {
        const auto t0 = Clock::now();
        const auto p = planner.planGrasp(camera, mask, tap, base_from_camera, start, start);
        const double s = std::chrono::duration<double>(Clock::now() - t0).count();
        times.push_back(s);
        plan_s.push_back(s);
        if (p.ok()) {
          ++ok_runs;
          plan_ok_s.push_back(s);
        } else {
          last_reason = p.rejection().reason;
        }
      }
      if (ok_runs > 0) ++planned;
      if (explain && ok_runs == 0) {
        // Which points of the cloud touch the hand at the grasp and the pre-grasp (IK from the start)?
        const auto g = geometry.planGrasp(cloud, mask.view(), tap, gravity);
        const Eigen::Isometry3d grasp_pose = base_from_camera * g->tcpPose;
        pats::motion::InverseKinematics ik(model);
        const pats::executor::ArmSelfFilter touch(model, pats::executor::ArmSelfFilterParams{0.005, 0.02, 0.0});
        for (const double back : {0.12, 0.11, 0.0, -0.015}) {
          Eigen::Isometry3d pose = grasp_pose * Eigen::Translation3d(0.0, 0.0, -std::max(back, 0.0));
          if (back < 0.0) pose.translation().z() += -back;  // lifted
          const auto q = ik.solve(pose, start);
          if (!q) continue;
          std::vector<Eigen::Vector3d> pts;
          std::vector<std::size_t> idx;
          for (std::size_t i = 0; i < cloud.points.size(); ++i) {
            if (!cloud.points[i].allFinite()) continue;
            pts.push_back(base_from_camera * cloud.points[i].cast<double>());
            idx.push_back(i);
          }
          const auto marks = touch.mark(pts, q.value());
          int on_target = 0, near_mask = 0, other = 0;
          for (std::size_t k = 0; k < pts.size(); ++k) {
            if (!marks[k]) continue;
            const std::size_t i = idx[k];
            if (mask.data[i] != 0) { ++on_target; continue; }
            const int u = static_cast<int>(i % static_cast<std::size_t>(cloud.width));
            const int v = static_cast<int>(i / static_cast<std::size_t>(cloud.width));
            bool near = false;
            for (int dv = -4; dv <= 4 && !near; ++dv)
              for (int du = -4; du <= 4 && !near; ++du) {
                const int uu = u + du, vv = v + dv;
                if (uu >= 0 && vv >= 0 && uu < cloud.width && vv < cloud.height &&
                    mask.data[static_cast<std::size_t>(vv * cloud.width + uu)] != 0) near = true;
              }
            if (near) ++near_mask; else {
              ++other;
              if (other <= 3) {
                const Eigen::Vector3d rel = pose.inverse() * pts[k];
                std::printf("      other point (%d,%d) label %u at (%.3f %.3f %.3f), in TCP frame (%.3f %.3f %.3f)\n", u, v,
                            cloud.labels.empty() ? 0U : cloud.labels[i], pts[k].x(), pts[k].y(), pts[k].z(), rel.x(), rel.y(), rel.z());
              }
            }
          }
          std::printf("    at %.3f m before the grasp: points within 2 cm of the arm: %d on the object, %d within 4 px of its mask, %d elsewhere\n",
                      back, on_target, near_mask, other);
        }
      }
      std::printf("%-10s object %2u: %s grasp at (%.2f, %.2f, %.2f) m in base, %.2f m out; planned %d/%d, "
                  "median %.3f s%s%s\n",
                  name, id, kind.c_str(), grasp_in_base.x(), grasp_in_base.y(), grasp_in_base.z(),
                  grasp_in_base.head<2>().norm(), ok_runs, repeat, percentile(times, 0.5),
                  last_reason.empty() ? "" : "; rejected: ", last_reason.c_str());
    }
  }
  std::printf("\ngrasp geometry: %zu requests, median %.1f ms, p95 %.1f ms per 640x480 cloud (target <= 30 ms)\n",
              geometry_ms.size(), percentile(geometry_ms, 0.5), percentile(geometry_ms, 0.95));
  std::printf("planning: %d labelled objects, %d with a grasp geometry, %d planned (%.0f%% of those); "
              "%zu runs, %zu succeeded (%.0f%%)\n",
              objects, proposals, planned, proposals ? 100.0 * planned / proposals : 0.0, plan_s.size(),
              plan_ok_s.size(), plan_s.empty() ? 0.0 : 100.0 * static_cast<double>(plan_ok_s.size()) / static_cast<double>(plan_s.size()));
  std::printf("planning time, all runs: median %.3f s, p95 %.3f s; successful runs: median %.3f s, p95 %.3f s "
              "(target median <= 0.5 s)\n",
              percentile(plan_s, 0.5), percentile(plan_s, 0.95), percentile(plan_ok_s, 0.5),
              percentile(plan_ok_s, 0.95));
  return 0;
}
