#pragma once
/// \file
/// \brief The executor's side of the driver: sends trajectories and gripper commands through
/// the ExecutorPort, and keeps the latest joint and gripper states so the execution can wait on
/// them.
///
/// Threading: on*() are called from the port's threads; send/stop from any thread (a STOP
/// arrives on a port thread while the execution thread waits); the wait functions block
/// the calling thread on a condition variable that every new state and every interrupt()
/// wakes.
///
/// Stopping. The link remembers the last trajectory it sent and when it started; stopAll()
/// sends a stop tail from the state that trajectory commands at that instant (decelerating
/// within `max_deceleration`), not an empty trajectory, which would ask the arm for an
/// instant stop. With nothing in flight it sends the empty trajectory (hold where you are).
///
/// One driver: the link binds the joint states and the gripper state each to the writer it first
/// hears and ignores samples of any other writer while the bound one keeps publishing (a second
/// robot or simulator on the same network domain, e.g. two test runs on one host, would otherwise
/// interleave its arm and hand with ours); driverConflict() reports such a second writer. A
/// bound writer silent for kDriverSilence is replaced by the next one (a restarted driver).

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pats/executor/executor_port.hpp"
#include "pats/executor/trajectory_building.hpp"
#include "pats/motion/time_parameterization.hpp"

namespace pats::executor {

/// \brief A bound writer silent this long may be replaced by another (a restarted driver).
inline constexpr std::chrono::milliseconds kDriverSilence{1000};
/// \brief driverConflict() reports a second writer for this long after its last sample.
inline constexpr std::chrono::milliseconds kConflictMemory{3000};

/// \brief How a wait ended.
enum class WaitResult { kDone, kTimeout, kAborted };

class DriverLink {
 public:
  /// \param port where commands go; it outlives the link.
  /// \param joint_names the arm joints, in the order of the trajectories sent.
  /// \param max_deceleration rad/s² per joint for stop tails (empty: stops are empty
  /// trajectories).
  DriverLink(ExecutorPort& port, std::vector<std::string> joint_names,
             Eigen::VectorXd max_deceleration = {});

  // ---- inputs (the port's threads) ----
  /// \param from the writer of the sample (see the class comment); samples of a second
  /// writer are dropped and recorded for driverConflict().
  void onJointState(const JointStateReading& reading, PublisherId from = 0);
  void onGripperState(const GripperReading& reading, PublisherId from = 0);

  // ---- commands ----
  /// \brief Sends `trajectory`, its times counted from `start` (one chunk of a stream; the
  /// driver replaces what it follows by it), and remembers it for stopAll().
  void sendTrajectory(const motion::Trajectory& trajectory, Clock::time_point start);
  /// \brief A stop tail from the commanded state now (see the class comment) and
  /// GripperMode::kStop (the gripper keeps a grip it holds), the second even when the first
  /// cannot be sent. \throws std::runtime_error naming what was not sent.
  void stopAll();
  /// \brief Sends a gripper command; returns its request id. `expiry_after` from now.
  std::string sendGripper(GripperMode mode, double width, double speed, double force,
                          std::chrono::milliseconds expiry_after = std::chrono::seconds(5));

  // ---- state ----
  std::optional<ArmState> arm() const;
  /// \brief How long ago the newest joint state arrived (nullopt before the first).
  std::optional<std::chrono::milliseconds> armAge() const;
  std::optional<GripperReading> gripper() const;
  /// \brief The first arm state received (the configuration the driver started in).
  std::optional<ArmState> firstArm() const;
  /// \brief Set while a second writer of the joint or gripper states was heard within the
  /// last kConflictMemory: what was heard (the commands of this link reach that driver too).
  std::optional<std::string> driverConflict() const;
  /// \brief Whether `request_id` (e.g. GripperReading::lastRequestId) names a gripper command
  /// this link sent (ids are "executor-<pid>-<n>").
  bool sentGripperCommand(const std::string& request_id) const;

  /// \brief Waits until the arm arrives at `goal` (hasArrived), `timeout` passes, or `abort()`
  /// returns true (checked at every wake-up).
  WaitResult waitForArrival(const Eigen::VectorXd& goal, const ArrivalTolerance& tolerance,
                            std::chrono::milliseconds timeout, const std::function<bool()>& abort);
  /// \brief Waits for a gripper state reporting command `id` with a final result.
  WaitResult waitForGripper(const std::string& id, std::chrono::milliseconds timeout,
                            const std::function<bool()>& abort, GripperReading* reading);
  /// \brief Waits `duration`; true when `abort()` turned true meanwhile (checked at every
  /// wake-up, interrupt() included).
  bool waitForAbort(std::chrono::milliseconds duration, const std::function<bool()>& abort);
  /// \brief Waits for the first joint state (nullopt on timeout).
  std::optional<ArmState> waitForArm(std::chrono::milliseconds timeout);
  /// \brief Wakes every waiter (they re-check their abort predicate).
  void interrupt();

  const std::vector<std::string>& jointNames() const { return joint_names_; }

 private:
  std::vector<std::string> joint_names_;
  Eigen::VectorXd max_deceleration_;
  ExecutorPort& port_;
  std::mutex sent_mutex_;  // guards the last trajectory sent
  motion::Trajectory last_sent_;
  Clock::time_point last_sent_start_{};
  std::chrono::steady_clock::time_point arm_at_{};
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<ArmState> arm_;
  std::optional<ArmState> first_arm_;
  std::optional<GripperReading> gripper_;
  std::uint64_t next_gripper_id_ = 1;
  std::string gripper_id_prefix_;  // "executor-<pid>-"

  struct Source {
    PublisherId id = 0;
    std::chrono::steady_clock::time_point last{};
  };
  /// True when a sample of `from` may update the state bound to `bound` (mutex_ held).
  bool admit(Source& bound, PublisherId from, const char* topic);
  Source joint_source_;
  Source gripper_source_;
  std::string conflict_;
  std::chrono::steady_clock::time_point conflict_at_{};
};

}  // namespace pats::executor
