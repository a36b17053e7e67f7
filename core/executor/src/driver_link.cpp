#include "pats/executor/driver_link.hpp"

#include <unistd.h>

#include <stdexcept>

#include "pats/executor/motion_stream.hpp"

namespace pats::executor {

DriverLink::DriverLink(ExecutorPort& port, std::vector<std::string> joint_names,
                       Eigen::VectorXd max_deceleration)
    : joint_names_(std::move(joint_names)),
      max_deceleration_(std::move(max_deceleration)),
      port_(port),
      gripper_id_prefix_("executor-" + std::to_string(getpid()) + "-") {}

bool DriverLink::admit(Source& bound, PublisherId from, const char* topic) {
  if (from == 0) return true;
  const auto now = std::chrono::steady_clock::now();
  if (bound.id == 0 || bound.id == from || now - bound.last > kDriverSilence) {
    bound.id = from;
    bound.last = now;
    return true;
  }
  conflict_ = std::string("a second driver publishes ") + topic +
              " on this DDS domain (another robot or simulator answers our commands too)";
  conflict_at_ = now;
  return false;
}

void DriverLink::onJointState(const JointStateReading& reading, PublisherId from) {
  auto state = armStateFromJointState(reading, joint_names_);
  if (!state) return;  // another arm's joints, or a malformed sample
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!admit(joint_source_, from, "/joint_states")) return;
    if (!first_arm_) first_arm_ = *state;
    arm_ = std::move(state);
    arm_at_ = std::chrono::steady_clock::now();
  }
  changed_.notify_all();
}

void DriverLink::onGripperState(const GripperReading& reading, PublisherId from) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!admit(gripper_source_, from, "/gripper/state")) return;
    gripper_ = reading;
  }
  changed_.notify_all();
}

void DriverLink::sendTrajectory(const motion::Trajectory& trajectory, Clock::time_point start) {
  const std::lock_guard<std::mutex> lock(sent_mutex_);
  port_.sendTrajectory(trajectory, joint_names_, start);
  last_sent_ = trajectory;
  last_sent_start_ = start;
}

void DriverLink::stopAll() {
  // The hand is told to stop even when the arm's stop could not be sent; the first failure is
  // reported after both were tried.
  std::string failed;
  try {
    const std::lock_guard<std::mutex> lock(sent_mutex_);
    const auto now = Clock::now();
    const double t = std::chrono::duration<double>(now - last_sent_start_).count();
    motion::Trajectory stop;  // empty: hold where you are
    if (!last_sent_.positions.empty() && max_deceleration_.size() == static_cast<Eigen::Index>(joint_names_.size()) &&
        t < last_sent_.duration()) {
      const MotionSample state = sampleMotion(last_sent_, std::max(t, 0.0));
      stop = stopTail(state.position, state.velocity, max_deceleration_);
    }
    port_.sendTrajectory(stop, joint_names_, now);
    last_sent_ = stop;
    last_sent_start_ = now;
  } catch (const std::exception& error) {
    failed = std::string("arm stop not sent: ") + error.what();
  }
  try {
    sendGripper(GripperMode::kStop, 0.0, 0.0, 0.0);
  } catch (const std::exception& error) {
    failed += (failed.empty() ? "" : "; ") + std::string("gripper stop not sent: ") + error.what();
  }
  if (!failed.empty()) throw std::runtime_error(failed);
}

std::string DriverLink::sendGripper(GripperMode mode, double width, double speed, double force,
                                    std::chrono::milliseconds expiry_after) {
  std::string id;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    id = gripper_id_prefix_ + std::to_string(next_gripper_id_++);
  }
  GripperCommand command;
  command.requestId = id;
  command.expiry = Clock::now() + expiry_after;
  command.mode = mode;
  command.width = width;
  command.speed = speed;
  command.force = force;
  port_.sendGripperCommand(command);
  return id;
}

std::optional<ArmState> DriverLink::arm() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return arm_;
}

std::optional<std::chrono::milliseconds> DriverLink::armAge() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!arm_) return std::nullopt;
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - arm_at_);
}

std::optional<GripperReading> DriverLink::gripper() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return gripper_;
}

std::optional<ArmState> DriverLink::firstArm() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return first_arm_;
}

std::optional<std::string> DriverLink::driverConflict() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (conflict_.empty() || std::chrono::steady_clock::now() - conflict_at_ > kConflictMemory) return std::nullopt;
  return conflict_;
}

bool DriverLink::sentGripperCommand(const std::string& request_id) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (request_id.size() <= gripper_id_prefix_.size() || request_id.compare(0, gripper_id_prefix_.size(), gripper_id_prefix_) != 0)
    return false;
  const std::string number = request_id.substr(gripper_id_prefix_.size());
  if (number.size() > 18 || number.find_first_not_of("0123456789") != std::string::npos) return false;
  return std::stoull(number) < next_gripper_id_;
}

WaitResult DriverLink::waitForArrival(const Eigen::VectorXd& goal, const ArrivalTolerance& tolerance,
                                      std::chrono::milliseconds timeout,
                                      const std::function<bool()>& abort) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    if (abort && abort()) return WaitResult::kAborted;
    if (arm_ && hasArrived(*arm_, goal, tolerance)) return WaitResult::kDone;
    if (changed_.wait_until(lock, deadline) == std::cv_status::timeout) {
      if (arm_ && hasArrived(*arm_, goal, tolerance)) return WaitResult::kDone;
      return WaitResult::kTimeout;
    }
  }
}

WaitResult DriverLink::waitForGripper(const std::string& id, std::chrono::milliseconds timeout,
                                      const std::function<bool()>& abort, GripperReading* reading) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    if (abort && abort()) return WaitResult::kAborted;
    if (gripper_ && gripper_->lastRequestId == id &&
        gripper_->lastResult != GripperResult::kNone) {
      if (reading != nullptr) *reading = *gripper_;
      return WaitResult::kDone;
    }
    if (changed_.wait_until(lock, deadline) == std::cv_status::timeout) return WaitResult::kTimeout;
  }
}

bool DriverLink::waitForAbort(std::chrono::milliseconds duration, const std::function<bool()>& abort) {
  const auto deadline = std::chrono::steady_clock::now() + duration;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    if (abort && abort()) return true;
    if (changed_.wait_until(lock, deadline) == std::cv_status::timeout) return abort && abort();
  }
}

std::optional<ArmState> DriverLink::waitForArm(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return arm_.has_value(); });
  return arm_;
}

void DriverLink::interrupt() {
  { const std::lock_guard<std::mutex> lock(mutex_); }
  changed_.notify_all();
}

}  // namespace pats::executor
