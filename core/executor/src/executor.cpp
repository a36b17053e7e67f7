#include "pats/executor/executor.hpp"

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <thread>
#include <utility>
#include <variant>

#include "pats/executor/driver_link.hpp"
#include "pats/comms/executor_protocol.hpp"
#include "pats/comms/point_cloud_conversion.hpp"
#include "pats/comms/pose_conversion.hpp"
#include "pats/comms/qos.hpp"
#include "pats/comms/reader.hpp"
#include "pats/comms/request_validation.hpp"
#include "pats/comms/writer.hpp"
#include "pats/motion/robot_configs.hpp"
#include "pats/executor/request_intake.hpp"
#include "pats/executor/status_board.hpp"

namespace pats::executor {

namespace protocol = comms::protocol;
using comms::Clock;
using Job = std::variant<GraspJob, PlaceJob>;

namespace {

constexpr std::uint8_t kKindGrasp = pats_msgs_msg_dds__Plan_Constants_KIND_GRASP_;
constexpr std::uint8_t kKindPlace = pats_msgs_msg_dds__Plan_Constants_KIND_PLACE_;
constexpr std::uint8_t kResultSucceeded = pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_SUCCEEDED_;
constexpr std::uint8_t kResultFailed = pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_FAILED_;
constexpr std::uint8_t kResultRejected = pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_REJECTED_;
constexpr std::uint8_t kResultCancelled = pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_CANCELLED_;
constexpr std::uint8_t kResultStopped = pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_STOPPED_;
constexpr auto kProgressTick = std::chrono::milliseconds(200);
// How long a request about a snapshot newer than every cloud held waits for that cloud.
constexpr auto kSnapshotCloudWait = std::chrono::milliseconds(500);
// The cloud intake thread re-checks its stop flag this often.
constexpr auto kCloudPoll = std::chrono::milliseconds(100);

comms::Rejection rejection(std::uint8_t code, std::string reason) {
  return comms::Rejection{code, std::move(reason)};
}

std::string formatSeconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f s", s);
  return text;
}

}  // namespace

motion::ArmModelConfig robotConfig(const std::string& robot, const std::string& robots_dir) {
  if (robot == "panda") return motion::pandaConfig(robots_dir);
  if (robot == "iiwa") return motion::iiwaConfig(robots_dir);
  throw std::invalid_argument("unknown robot '" + robot + "' (panda or iiwa)");
}

namespace {
// The planner's view of the hand: its aperture, and the finger joint only where the model has it.
TaskPlannerOptions plannerOptions(const ExecutorOptions& options) {
  TaskPlannerOptions out = options.planner;
  out.aperture = options.gripper.aperture;
  if (options.robot != "panda") out.fingerJoint.clear();
  return out;
}
}  // namespace

struct Executor::Impl {
  // A plan waiting for (or under) confirmation.
  struct Pending {
    std::string id;
    std::uint8_t kind = kKindGrasp;
    Clock::time_point expiry;
    std::variant<PlannedGrasp, PlannedPlace> plan;
  };
  enum class Abort { kNone, kStop, kCancel };

  ExecutorOptions options;
  comms::TopicCatalog topics;
  std::shared_ptr<const motion::ArmModel> model;
  TaskPlanner planner;
  DriverLink driver;
  CloudRing ring;
  comms::Writer<comms::msg::Plan> plan_writer;
  comms::Writer<comms::msg::ExecutorStatus> status_writer;
  comms::Writer<comms::msg::PointCloud2> preview_writer;
  StatusBoard board;

  // Camera pose from /tf_static: child frame → base_from_child.
  std::mutex tf_mutex;
  std::map<std::string, Eigen::Isometry3d> camera_poses;

  // Planning queue.
  std::mutex job_mutex;
  std::condition_variable job_ready;
  std::deque<Job> jobs;

  // Motion commands of an execution and the stop of an abort go through this gate: an abort
  // sets `abort` and stops the arm under it, a step sends its trajectory or gripper command under
  // it only when not aborted — so no command of the execution can follow a STOP.
  std::mutex motion_gate;

  // Request state.
  std::mutex state_mutex;
  std::condition_variable execution_ready;
  std::optional<Pending> pending;
  std::optional<Pending> confirmed;
  std::string planning_id;
  bool planning_aborted = false;
  std::string executing_id;
  std::optional<PlannedGrasp> held;  // what the hand holds (from its grasp plan)
  std::atomic<Abort> abort{Abort::kNone};

  std::atomic<bool> running{true};
  std::thread planning_thread, execution_thread, status_thread;
  // Camera clouds are taken (deserialised) and converted on a thread of ours, not in a
  // listener on Cyclone's receive thread: that one may run realtime (SCHED_FIFO), and a 9.8 MB
  // cloud's copies and conversion held a core for up to 118 ms there, off-limits to every
  // ordinary thread of the host (ftrace of the operator demo, 2 cores).
  std::atomic<bool> cloud_intake_running{true};
  std::thread cloud_thread;

  // Readers last: destroyed first, their callbacks use everything above.
  std::unique_ptr<comms::Reader<comms::msg::PointCloud2>> cloud_reader;
  std::unique_ptr<comms::Reader<comms::msg::CameraInfo>> info_reader;
  std::unique_ptr<comms::Reader<comms::msg::JointState>> joint_reader;
  std::unique_ptr<comms::Reader<comms::msg::GripperState>> gripper_reader;
  std::unique_ptr<comms::Reader<comms::msg::TFMessage>> tf_reader;
  std::unique_ptr<comms::Reader<comms::msg::GraspRequest>> grasp_reader;
  std::unique_ptr<comms::Reader<comms::msg::PlaceRequest>> place_reader;
  std::unique_ptr<comms::Reader<comms::msg::Command>> command_reader;

  Impl(const comms::Participant& participant, const comms::TopicCatalog& catalog, ExecutorOptions opts)
      : options(std::move(opts)),
        topics(catalog),
        model(motion::ArmModel::load(robotConfig(options.robot, options.robotsDir))),
        planner(model, plannerOptions(options)),
        driver(participant, topics, planner.jointNames()),
        ring(options.ring),
        plan_writer(participant, topics.plan(), comms::reliableQos()),
        status_writer(participant, topics.status(), comms::statusQos()),
        preview_writer(participant, topics.cloudPreview(), comms::sensorQos()),
        board([this](const StatusValue& v) { publishStatus(v); }) {
    board.note("waiting for the camera and the arm");
    using comms::SampleMeta;
    cloud_reader = std::make_unique<comms::Reader<comms::msg::PointCloud2>>(
        participant, topics.depthPoints(), comms::sensorQos());
    info_reader = std::make_unique<comms::Reader<comms::msg::CameraInfo>>(
        participant, topics.colorCameraInfo(), comms::latchedQos(),
        [](const comms::msg::CameraInfo&, const SampleMeta&) {});
    joint_reader = std::make_unique<comms::Reader<comms::msg::JointState>>(
        participant, topics.jointStates(), comms::sensorQos(),
        [this](const comms::msg::JointState& m, const SampleMeta& meta) { driver.onJointState(m, meta.publication); });
    gripper_reader = std::make_unique<comms::Reader<comms::msg::GripperState>>(
        participant, topics.gripperState(), comms::reliableQos(),
        [this](const comms::msg::GripperState& m, const SampleMeta& meta) {
          driver.onGripperState(m, meta.publication);
        });
    tf_reader = std::make_unique<comms::Reader<comms::msg::TFMessage>>(
        participant, topics.tfStatic(), comms::latchedQos(),
        [this](const comms::msg::TFMessage& m, const SampleMeta&) { onTf(m); });
    grasp_reader = std::make_unique<comms::Reader<comms::msg::GraspRequest>>(
        participant, topics.graspRequest(), comms::commandQos(),
        [this](const comms::msg::GraspRequest& m, const SampleMeta&) {
          enqueue(takeGraspRequest(m, Clock::now()));
        });
    place_reader = std::make_unique<comms::Reader<comms::msg::PlaceRequest>>(
        participant, topics.placeRequest(), comms::commandQos(),
        [this](const comms::msg::PlaceRequest& m, const SampleMeta&) {
          enqueue(takePlaceRequest(m, Clock::now()));
        });
    command_reader = std::make_unique<comms::Reader<comms::msg::Command>>(
        participant, topics.command(), comms::commandQos(),
        [this](const comms::msg::Command& m, const SampleMeta&) { onCommand(m); });
    cloud_thread = std::thread([this] { cloudIntakeLoop(); });
    planning_thread = std::thread([this] { planningLoop(); });
    execution_thread = std::thread([this] { executionLoop(); });
    status_thread = std::thread([this] { statusLoop(); });
  }

  ~Impl() {
    cloud_intake_running.store(false);
    cloud_thread.join();
    cloud_reader.reset();
    info_reader.reset();
    joint_reader.reset();
    gripper_reader.reset();
    tf_reader.reset();
    grasp_reader.reset();
    place_reader.reset();
    command_reader.reset();
    bool was_executing = false;
    {
      const std::lock_guard<std::mutex> lock(state_mutex);
      was_executing = !executing_id.empty();
    }
    running.store(false);
    if (was_executing) {
      (void)abortMotion(Abort::kStop);
    } else {
      abort.store(Abort::kStop);
    }
    job_ready.notify_all();
    execution_ready.notify_all();
    driver.interrupt();
    planning_thread.join();
    execution_thread.join();
    status_thread.join();
  }

  void log(const std::string& line) const {
    if (options.log) options.log(line);
  }

  // ---------------------------------------------------------------- inputs
  void cloudIntakeLoop() {
    comms::Message<comms::msg::PointCloud2> message;  // buffers reused from cloud to cloud
    while (cloud_intake_running.load()) {
      if (cloud_reader->takeInto(message, kCloudPoll)) onCloud(message.get());
    }
  }

  void onCloud(const comms::msg::PointCloud2& message) {
    try {
      ring.push(toCameraCloud(message));
    } catch (const std::exception& error) {
      log(std::string("cloud dropped: ") + error.what());
    }
  }

  void onTf(const comms::msg::TFMessage& message) {
    for (const auto& t : comms::viewSequence(message.transforms_)) {
      const std::string child(comms::viewString(t.child_frame_id_));
      try {
        const auto pose = cameraPoseFromTf(message, child);
        if (!pose) continue;
        const std::lock_guard<std::mutex> lock(tf_mutex);
        camera_poses[child] = *pose;
      } catch (const std::exception& error) {
        log("tf_static transform to " + child + " ignored: " + error.what());
      }
    }
  }

  std::optional<Eigen::Isometry3d> cameraPose(const std::string& frame) {
    if (options.cameraPose) return options.cameraPose;
    const std::lock_guard<std::mutex> lock(tf_mutex);
    auto it = camera_poses.find(frame);
    if (it == camera_poses.end()) it = camera_poses.find(std::string(protocol::kCameraOpticalFrame));
    if (it == camera_poses.end()) return std::nullopt;
    return it->second;
  }

  void enqueue(Job job) {
    {
      const std::lock_guard<std::mutex> lock(job_mutex);
      jobs.push_back(std::move(job));
    }
    job_ready.notify_one();
  }

  void onCommand(const comms::msg::Command& command) {
    const std::string id(comms::viewString(command.request_id_));
    if (command.action_ == pats_msgs_msg_dds__Command_Constants_ACTION_STOP_) {
      onStop(id);
      return;
    }
    if (auto bad = comms::checkCommand(command, Clock::now())) {
      board.rejected(id, (command.action_ == pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_
                              ? "confirm refused: "
                              : "command refused: ") +
                             bad->reason);
      return;
    }
    if (command.action_ == pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_) {
      onConfirm(id);
    } else {
      onCancel(id);
    }
  }

  void onStop(const std::string& id) {
    if (const auto error = abortMotion(Abort::kStop)) log("stop: " + *error);  // at once, whatever the state
    driver.interrupt();
    log("STOP");
    const std::lock_guard<std::mutex> lock(state_mutex);
    if (!planning_id.empty()) planning_aborted = true;
    const bool holding = driver.gripper() ? driver.gripper()->grasped : board.value().holding;
    if (pending) {
      board.finished(pending->id, kResultStopped, "stopped by the operator; the plan was dropped", holding);
      pending.reset();
    } else if (executing_id.empty() && !confirmed) {
      board.finished(id, kResultStopped, "stopped by the operator", holding);
    }
    // An execution in progress reports STOPPED itself.
  }

  void onConfirm(const std::string& id) {
    const std::lock_guard<std::mutex> lock(state_mutex);
    if (!executing_id.empty() || confirmed) {
      const std::string& busy = executing_id.empty() ? confirmed->id : executing_id;
      if (busy == id) {
        board.note("request " + id + " is already being executed");
      } else {
        board.rejected(id, "confirm refused: the arm is executing request " + busy);
      }
      return;
    }
    if (!pending || pending->id != id) {
      board.rejected(id, "confirm refused: there is no plan for request " + id +
                             " (unknown, superseded, cancelled or already executed)");
      return;
    }
    if (Clock::now() > pending->expiry) {
      board.finished(id, kResultRejected, "confirm refused: the plan for request " + id +
                                              " has expired; nothing was done",
                     board.value().holding);
      pending.reset();
      return;
    }
    const Eigen::VectorXd& start = std::visit([](const auto& p) -> const Eigen::VectorXd& { return p.start; },
                                              pending->plan);
    const auto arm = driver.arm();
    if (!arm || maxJointDistance(arm->positions, start) > options.planStartTolerance) {
      board.finished(id, kResultRejected,
                     "confirm refused: the arm has moved since the plan was made; ask for a new plan",
                     board.value().holding);
      pending.reset();
      return;
    }
    abort.store(Abort::kNone);
    confirmed = std::move(pending);
    pending.reset();
    executing_id = id;
    board.executing(id, confirmed->kind == kKindGrasp ? protocol::kApproachingPhase : protocol::kPlacingPhase,
                    0.0F);
    execution_ready.notify_one();
  }

  void onCancel(const std::string& id) {
    const std::lock_guard<std::mutex> lock(state_mutex);
    if (pending && pending->id == id) {
      pending.reset();
      board.finished(id, kResultCancelled, "cancelled by the operator", board.value().holding);
    } else if (executing_id == id) {
      if (const auto error = abortMotion(Abort::kCancel)) log("cancel: " + *error);
      driver.interrupt();
    } else if (planning_id == id) {
      planning_aborted = true;
    } else {
      board.rejected(id, "cancel refused: there is no request " + id + " to cancel");
    }
  }

  // ---------------------------------------------------------------- planning
  void planningLoop() {
    while (running.load()) {
      Job job;
      {
        std::unique_lock<std::mutex> lock(job_mutex);
        job_ready.wait(lock, [&] { return !jobs.empty() || !running.load(); });
        if (!running.load()) return;
        job = std::move(jobs.front());
        jobs.pop_front();
      }
      try {
        if (std::holds_alternative<GraspJob>(job)) {
          handle(std::get<GraspJob>(job));
        } else {
          handle(std::get<PlaceJob>(job));
        }
      } catch (const std::exception& error) {
        // Anything unexpected: the request is answered, the daemon keeps running.
        const std::string id = std::visit([](const auto& j) { return j.id; }, job);
        const std::uint8_t kind = std::holds_alternative<GraspJob>(job) ? kKindGrasp : kKindPlace;
        finishPlanning(id, kind,
                       rejection(pats_msgs_msg_dds__Plan_Constants_REJECT_NO_PATH_,
                                 std::string("planning failed: ") + error.what()));
      }
    }
  }

  // Publishes a rejection Plan and ends the request (status REJECTED).
  void finishPlanning(const std::string& id, std::uint8_t kind, const comms::Rejection& why) {
    log("request " + id + " rejected: " + why.reason);
    try {
      plan_writer.write(*comms::makeRejection(id, kind, why, Clock::now(), protocol::kBaseFrame));
    } catch (const std::exception& error) {
      log(std::string("plan not sent: ") + error.what());
    }
    const std::lock_guard<std::mutex> lock(state_mutex);
    if (planning_id == id) {
      planning_id.clear();
      planning_aborted = false;
      board.finished(id, kResultRejected, why.reason, board.value().holding);
    } else {
      board.rejected(id, why.reason);  // never started planning: leave the status as it is
    }
  }

  // Checks common to both kinds before planning; starts the planning status on success.
  std::optional<comms::Rejection> admit(const std::string& id, std::uint8_t kind) {
    const std::lock_guard<std::mutex> lock(state_mutex);
    if (!executing_id.empty() || confirmed) {
      return rejection(pats_msgs_msg_dds__Plan_Constants_REJECT_BUSY_,
                       "the arm is executing request " +
                           (executing_id.empty() ? confirmed->id : executing_id) +
                           "; wait until it is done (or stop it)");
    }
    if (kind == kKindGrasp && held) {
      return rejection(pats_msgs_msg_dds__Plan_Constants_REJECT_BUSY_,
                       "the hand already holds an object: place it first");
    }
    if (kind == kKindPlace && !held) {
      return rejection(pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_,
                       "the hand holds nothing to place: grasp an object first");
    }
    if (pending) {
      board.finished(pending->id, kResultCancelled, "superseded by request " + id, board.value().holding);
      pending.reset();
    }
    planning_id = id;
    planning_aborted = false;
    board.planning(id);
    return std::nullopt;
  }

  struct Inputs {
    std::shared_ptr<const CameraCloud> cloud;
    Eigen::Isometry3d baseFromCamera;
    Eigen::VectorXd start;
    Eigen::VectorXd home;
  };

  // Cloud, camera pose, arm state and home for a snapshot, or why not.
  std::variant<Inputs, comms::Rejection> gather(std::int64_t snapshot_ns) {
    (void)ring.waitFor(snapshot_ns, kSnapshotCloudWait);
    auto paired = pairWithCloud(snapshot_ns, ring);
    if (paired.rejection) return *paired.rejection;
    Inputs in;
    in.cloud = paired.cloud;
    const auto pose = cameraPose(in.cloud->frameId);
    if (!pose) {
      return rejection(pats_msgs_msg_dds__Plan_Constants_REJECT_NO_SNAPSHOT_,
                       "the camera pose is unknown: /tf_static has no transform base → " +
                           in.cloud->frameId + " (is the driver running? or give --camera-pose)");
    }
    in.baseFromCamera = *pose;
    const auto arm = driver.arm();
    if (!arm) {
      return rejection(pats_msgs_msg_dds__Plan_Constants_REJECT_NO_PATH_,
                       "no joint states from the arm: the executor does not know where it is");
    }
    in.start = arm->positions;
    if (options.home && options.home->size() == in.start.size()) {
      in.home = *options.home;
    } else if (const auto first = driver.firstArm()) {
      in.home = first->positions;
    }
    return in;
  }

  // After planning: expired or aborted meanwhile?
  std::optional<comms::Rejection> lateCheck(const std::string& id, Clock::time_point expiry) {
    if (auto expired = checkNotExpired(expiry, Clock::now())) return expired;
    const std::lock_guard<std::mutex> lock(state_mutex);
    if (planning_id == id && planning_aborted) {
      return rejection(pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_,
                       "cancelled or stopped by the operator while planning");
    }
    return std::nullopt;
  }

  void propose(Pending next, const ProposalContent& content, const motion::Trajectory& transit,
               const std::string& summary) {
    const std::string id = next.id;
    const auto expiry = next.expiry;
    {
      const std::lock_guard<std::mutex> lock(state_mutex);
      planning_id.clear();
      pending = std::move(next);
      board.proposed(id, summary);
    }
    log("request " + id + ": " + summary);
    plan_writer.write(*makeProposal(id, content, expiry, transit, planner.jointNames(), Clock::now()));
  }

  void handle(const GraspJob& job) {
    if (job.invalid) return finishPlanning(job.id, kKindGrasp, *job.invalid);
    if (auto busy = admit(job.id, kKindGrasp)) return finishPlanning(job.id, kKindGrasp, *busy);
    auto gathered = gather(job.snapshotNs);
    if (auto* why = std::get_if<comms::Rejection>(&gathered)) return finishPlanning(job.id, kKindGrasp, *why);
    const Inputs& in = std::get<Inputs>(gathered);
    if (auto bad = checkAgainstCloud(job, *in.cloud)) return finishPlanning(job.id, kKindGrasp, *bad);
    const auto t0 = std::chrono::steady_clock::now();
    auto planned = planner.planGrasp(*in.cloud, job.mask, job.pixel, in.baseFromCamera, in.start, in.home);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!planned) return finishPlanning(job.id, kKindGrasp, planned.rejection());
    if (auto late = lateCheck(job.id, job.expiry)) return finishPlanning(job.id, kKindGrasp, *late);
    const PlannedGrasp& g = planned.value();
    ProposalContent content;
    content.kind = kKindGrasp;
    content.pose = g.graspPose;
    content.approachType = g.geometry.type == grasp::GraspType::Top
                               ? pats_msgs_msg_dds__Plan_Constants_APPROACH_TOP_
                               : pats_msgs_msg_dds__Plan_Constants_APPROACH_SIDE_;
    content.width = g.geometry.width;
    content.approach = g.graspPose.linear().col(2);
    content.approachDistance = planner.approachDistance();
    const std::string summary = std::string(grasp::toString(g.geometry.type)) + " grasp, " +
                                grasp::formatCentimetres(g.geometry.width) + " wide; motion " +
                                formatSeconds(g.motion.duration()) + ", planned in " +
                                formatSeconds(seconds) + "; confirm to execute";
    propose(Pending{job.id, kKindGrasp, job.expiry, g}, content, g.motion.transitTrajectory, summary);
  }

  void handle(const PlaceJob& job) {
    if (job.invalid) return finishPlanning(job.id, kKindPlace, *job.invalid);
    if (auto busy = admit(job.id, kKindPlace)) return finishPlanning(job.id, kKindPlace, *busy);
    auto gathered = gather(job.snapshotNs);
    if (auto* why = std::get_if<comms::Rejection>(&gathered)) return finishPlanning(job.id, kKindPlace, *why);
    const Inputs& in = std::get<Inputs>(gathered);
    if (auto bad = checkAgainstCloud(job, *in.cloud)) return finishPlanning(job.id, kKindPlace, *bad);
    grasp::HeldObject held_object;
    double held_width = 0.0;
    double release_opening = options.gripper.aperture;
    {
      const std::lock_guard<std::mutex> lock(state_mutex);
      if (held) {
        held_object = held->held;
        held_width = held->geometry.width;
        release_opening = held->preshape;
      }
    }
    auto planned = planner.planPlace(*in.cloud, job.pixel, in.baseFromCamera, held_object, in.start, in.home,
                                     release_opening);
    if (!planned) return finishPlanning(job.id, kKindPlace, planned.rejection());
    if (auto late = lateCheck(job.id, job.expiry)) return finishPlanning(job.id, kKindPlace, *late);
    const PlannedPlace& p = planned.value();
    ProposalContent content;
    content.kind = kKindPlace;
    content.pose = p.releasePose;
    content.approachType = pats_msgs_msg_dds__Plan_Constants_APPROACH_TOP_;
    content.width = held_width;
    content.approach = p.lowerDirection;
    content.approachDistance = p.lowerDistance;
    const double duration = p.transit.duration() + p.lower.duration() + p.retreat.duration() + p.home.duration();
    const std::string summary = "place on the surface under the tap; motion " + formatSeconds(duration) +
                                "; confirm to execute";
    propose(Pending{job.id, kKindPlace, job.expiry, p}, content, p.transit, summary);
  }

  // ---------------------------------------------------------------- execution
  struct StepFailure {
    std::uint8_t result = kResultFailed;
    std::string message;
  };

  bool aborted() const { return abort.load() != Abort::kNone; }

  // Sets the abort and stops the arm (and a moving hand) under the motion gate. Returns the
  // driver's error, if any (the abort stands either way).
  std::optional<std::string> abortMotion(Abort why) {
    const std::lock_guard<std::mutex> gate(motion_gate);
    abort.store(why);
    try {
      driver.stopAll();
    } catch (const std::exception& error) {
      return std::string(error.what());
    }
    return std::nullopt;
  }

  std::optional<StepFailure> abortFailure(const std::string& what) const {
    if (abort.load() == Abort::kStop) return StepFailure{kResultStopped, "stopped by the operator during " + what};
    if (abort.load() == Abort::kCancel) {
      return StepFailure{kResultCancelled, "cancelled by the operator during " + what};
    }
    return std::nullopt;
  }

  std::optional<StepFailure> runTrajectory(const std::string& id, const std::vector<ExecutionStep>& steps,
                                           std::size_t index) {
    const ExecutionStep& step = steps[index];
    const motion::Trajectory& t = step.trajectory;
    if (t.positions.empty()) return std::nullopt;
    {
      const std::lock_guard<std::mutex> gate(motion_gate);
      if (aborted()) return abortFailure(step.what);
      driver.sendTrajectory(t);
    }
    const Eigen::VectorXd& goal = t.positions.back();
    const auto started = std::chrono::steady_clock::now();
    const auto limit = std::chrono::duration_cast<std::chrono::milliseconds>(
                           std::chrono::duration<double>(2.0 * t.duration())) +
                       options.trajectorySlack;
    for (;;) {
      const WaitResult r = driver.waitForArrival(goal, options.arrival, kProgressTick, [this] { return aborted(); });
      if (r == WaitResult::kDone) return std::nullopt;
      if (r == WaitResult::kAborted) return abortFailure(step.what);
      const auto elapsed = std::chrono::steady_clock::now() - started;
      if (elapsed > limit) {
        driver.stopAll();
        const auto arm = driver.arm();
        const double off = arm ? maxJointDistance(arm->positions, goal) : 0.0;
        char text[200];
        std::snprintf(text, sizeof text, " within %.1f s (a joint still %.3f rad away); stopped",
                      std::chrono::duration<double>(limit).count(), off);
        return StepFailure{kResultFailed, "the arm did not reach the end of " + step.what + text};
      }
      const double fraction = t.duration() > 0.0 ? std::chrono::duration<double>(elapsed).count() / t.duration() : 1.0;
      board.progress(id, progressAt(steps, index, std::min(fraction, 0.99)));
    }
  }

  // A second driver on the domain follows our commands too and its states are not ours to
  // judge by: the execution stops rather than move two robots.
  std::optional<StepFailure> driverConflictFailure(const std::string& what) {
    const auto conflict = driver.driverConflict();
    if (!conflict) return std::nullopt;
    driver.stopAll();
    log("driver conflict: " + *conflict);
    return StepFailure{kResultFailed, *conflict + "; stopped during " + what};
  }

  std::optional<StepFailure> runGripper(const ExecutionStep& step) {
    std::string command;
    {
      const std::lock_guard<std::mutex> gate(motion_gate);
      if (aborted()) return abortFailure(step.what);
      command = driver.sendGripper(step.gripperMode, step.gripperWidth, step.gripperSpeed, step.gripperForce);
    }
    GripperReading reading;
    const WaitResult r = driver.waitForGripper(command, options.gripperTimeout, [this] { return aborted(); }, &reading);
    if (r == WaitResult::kAborted) return abortFailure(step.what);
    if (r == WaitResult::kTimeout) {
      driver.stopAll();
      return StepFailure{kResultFailed, "the hand did not answer while " + step.what + "; stopped"};
    }
    if (reading.lastResult == pats_msgs_msg_dds__GripperState_Constants_RESULT_REJECTED_) {
      return StepFailure{kResultFailed, "the hand refused the command while " + step.what};
    }
    if (step.mustGrasp && !reading.grasped) {
      return StepFailure{kResultFailed, "nothing between the fingers: the hand closed on empty space"};
    }
    if (!step.mustGrasp && reading.lastResult == pats_msgs_msg_dds__GripperState_Constants_RESULT_FAILED_) {
      return StepFailure{kResultFailed, "the hand did not reach its opening while " + step.what};
    }
    return std::nullopt;
  }

  void execute(const Pending& job) {
    const std::vector<ExecutionStep> steps =
        job.kind == kKindGrasp ? graspSteps(std::get<PlannedGrasp>(job.plan), options.gripper)
                               : placeSteps(std::get<PlannedPlace>(job.plan), options.gripper);
    std::optional<StepFailure> failure;
    bool sent_gripper = false;
    for (std::size_t i = 0; i < steps.size() && !failure; ++i) {
      const ExecutionStep& step = steps[i];
      if ((failure = abortFailure(step.what))) break;
      if ((failure = driverConflictFailure(step.what))) break;
      board.executing(job.id, step.phase, progressAt(steps, i, 0.0));
      log("request " + job.id + ": " + std::string(step.phase) + " (" + step.what + ")");
      failure = step.kind == ExecutionStep::Kind::kTrajectory ? runTrajectory(job.id, steps, i) : runGripper(step);
      sent_gripper = sent_gripper || step.kind == ExecutionStep::Kind::kGripper;
      if (!failure) failure = driverConflictFailure(step.what);
      if (!failure && step.mustStillHold) {
        const auto hand = driver.gripper();
        // After a gripper command of this job the hand must still report one of ours (a
        // restarted executor may carry on with a hand a predecessor closed: not judged then).
        if (hand && sent_gripper && !driver.sentGripperCommand(hand->lastRequestId)) {
          // The hand's last command is not the one we sent: someone else commands it.
          driver.stopAll();
          failure = StepFailure{kResultFailed, "the hand took a gripper command that is not ours (" +
                                                   hand->lastRequestId + ") during " + step.what +
                                                   ": another client commands this robot; stopped"};
        } else if (!hand || !hand->grasped) {
          failure = StepFailure{kResultFailed, "the object slipped out of the hand during " + step.what};
        }
      }
    }
    const auto hand = driver.gripper();
    const bool grasped = hand && hand->grasped;
    const std::lock_guard<std::mutex> lock(state_mutex);
    executing_id.clear();
    if (!failure) {
      if (job.kind == kKindGrasp) {
        held = std::get<PlannedGrasp>(job.plan);
        board.finished(job.id, kResultSucceeded, "holding the object; tap where to put it", true);
      } else {
        held.reset();
        board.finished(job.id, kResultSucceeded, "object placed; the arm is back home", false);
      }
      log("request " + job.id + " succeeded");
      return;
    }
    // After a failure the hand holds whatever the gripper says it holds.
    if (!grasped) {
      held.reset();
    } else if (job.kind == kKindGrasp) {
      held = std::get<PlannedGrasp>(job.plan);
    }
    board.finished(job.id, failure->result, failure->message, grasped);
    log("request " + job.id + " ended: " + failure->message);
  }

  void executionLoop() {
    while (running.load()) {
      Pending job;
      {
        std::unique_lock<std::mutex> lock(state_mutex);
        execution_ready.wait(lock, [&] { return confirmed.has_value() || !running.load(); });
        if (!running.load()) return;
        job = std::move(*confirmed);
        confirmed.reset();
      }
      try {
        execute(job);
      } catch (const std::exception& error) {
        try {
          driver.stopAll();
        } catch (const std::exception&) {
        }
        const std::lock_guard<std::mutex> lock(state_mutex);
        executing_id.clear();
        board.finished(job.id, kResultFailed, std::string("execution failed: ") + error.what(),
                       driver.gripper() && driver.gripper()->grasped);
      }
    }
  }

  // ---------------------------------------------------------------- status and preview
  void publishStatus(const StatusValue& v) {
    comms::Message<comms::msg::ExecutorStatus> message;
    comms::setHeader(message->header_, Clock::now(), protocol::kBaseFrame);
    message->state_ = v.state;
    comms::assignString(message->phase_, v.phase);
    message->progress_ = v.progress;
    comms::assignString(message->current_request_id_, v.currentRequestId);
    message->holding_ = v.holding;
    message->last_result_ = v.lastResult;
    comms::assignString(message->last_request_id_, v.lastRequestId);
    comms::assignString(message->message_, v.message);
    try {
      status_writer.write(*message);
    } catch (const std::exception& error) {
      log(std::string("status not sent: ") + error.what());
    }
  }

  void publishPreview(std::int64_t& last_stamp) {
    const auto cloud = ring.latest();
    if (!cloud || cloud->stampNs == last_stamp) return;
    const auto pose = cameraPose(cloud->frameId);
    if (!pose) return;
    last_stamp = cloud->stampNs;
    const comms::OrganizedCloud preview = makePreview(cloud->cloud, *pose, options.previewStride);
    const auto stamp = Clock::time_point(std::chrono::duration_cast<Clock::duration>(
        std::chrono::nanoseconds(cloud->stampNs)));
    preview_writer.write(*comms::toPointCloud2(preview.view(), stamp, protocol::kBaseFrame));
  }

  void statusLoop() {
    const auto status_period = std::chrono::duration_cast<std::chrono::milliseconds>(
        std::chrono::duration<double>(1.0 / std::max(options.statusRateHz, 0.1)));
    const auto preview_period = std::chrono::duration_cast<std::chrono::milliseconds>(
        std::chrono::duration<double>(1.0 / std::max(options.previewRateHz, 0.1)));
    auto next_status = std::chrono::steady_clock::now();
    auto next_preview = next_status;
    std::int64_t last_preview = 0;
    bool announced = false;
    while (running.load()) {
      const auto now = std::chrono::steady_clock::now();
      if (now >= next_status) {
        if (!announced && driver.arm() && ring.latest() && cameraPose(ring.latest()->frameId)) {
          board.note("ready");
          announced = true;
        }
        board.republish();
        next_status = now + status_period;
      }
      if (now >= next_preview) {
        try {
          publishPreview(last_preview);
        } catch (const std::exception& error) {
          log(std::string("preview not sent: ") + error.what());
        }
        next_preview = now + preview_period;
      }
      std::this_thread::sleep_for(std::min(status_period, preview_period) / 4);
    }
  }
};

Executor::Executor(const comms::Participant& participant, const comms::TopicCatalog& topics,
                   ExecutorOptions options)
    : impl_(std::make_unique<Impl>(participant, topics, std::move(options))) {}

Executor::~Executor() = default;

}  // namespace pats::executor
