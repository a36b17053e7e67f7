#pragma once
/// \file
/// \brief The pats-executor daemon's wiring: the DDS topics of INTERFACES.md, a planning
/// thread, an execution thread and a status thread around the pieces of this folder.
///
/// Topics (robot namespace `ns`, driver topics at "/"; QoS of comms/qos.hpp):
/// - in:  /camera/depth/points (sensor), /camera/color/camera_info (latched), /joint_states
///   (sensor), /gripper/state (reliable), /tf_static (latched), <ns>/grasp_request,
///   <ns>/place_request, <ns>/command (command: reliable, keep all);
/// - out: /arm/joint_trajectory (reliable), /gripper/command (command), <ns>/plan (reliable),
///   <ns>/status (status: reliable, transient local, keep last 1, liveliness lease),
///   <ns>/cloud_preview (sensor).
///
/// Threads: DDS listeners only copy samples (clouds into the ring, requests into the planning
/// queue, states into the DriverLink) — except STOP, which sends the empty trajectory and
/// gripper MODE_STOP from the listener at once. Planning runs on the planning thread,
/// execution on the execution thread; the status thread republishes the status (~5 Hz) and the
/// cloud preview (≤ 5 Hz). Destruction stops the threads and the arm (if it was moving).

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "pats/executor/cloud_ring.hpp"
#include "pats/executor/execution_steps.hpp"
#include "pats/comms/participant.hpp"
#include "pats/comms/topic_names.hpp"
#include "pats/executor/task_planner.hpp"
#include "pats/executor/trajectory_building.hpp"

#ifndef PATS_DEFAULT_ROBOTS_DIR
#define PATS_DEFAULT_ROBOTS_DIR "/usr/share/pats/robots"
#endif

namespace pats::executor {

struct ExecutorOptions {
  std::string robot = "panda";  ///< panda | iiwa (core/motion robot_configs)
  std::string robotsDir = PATS_DEFAULT_ROBOTS_DIR;
  TaskPlannerOptions planner;
  GripperSettings gripper;
  /// base_from_camera; when set it is used instead of /tf_static.
  std::optional<Eigen::Isometry3d> cameraPose;
  /// Home configuration (model joint order); default: the first joint state received.
  std::optional<Eigen::VectorXd> home;
  CloudRingParams ring;
  int previewStride = 4;
  double previewRateHz = 5.0;
  double statusRateHz = 5.0;
  ArrivalTolerance arrival;
  double planStartTolerance = 0.05;  ///< rad: a confirm is refused if the arm moved farther
  /// Extra time allowed per trajectory beyond twice its duration before it counts as failed.
  std::chrono::milliseconds trajectorySlack{10000};
  std::chrono::milliseconds gripperTimeout{15000};
  /// Where verbose lines go (null: nowhere). Called from any thread.
  std::function<void(const std::string&)> log;
};

class Executor {
 public:
  /// \throws motion::MotionError if the robot model cannot be loaded, comms::DdsError if the
  /// DDS entities cannot be created, std::invalid_argument for an unknown robot.
  Executor(const comms::Participant& participant, const comms::TopicCatalog& topics,
           ExecutorOptions options);
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// \brief The ArmModelConfig of `robot` ("panda" or "iiwa"). \throws std::invalid_argument.
motion::ArmModelConfig robotConfig(const std::string& robot, const std::string& robots_dir);

}  // namespace pats::executor
