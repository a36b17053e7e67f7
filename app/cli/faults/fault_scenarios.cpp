#include "fault_scenarios.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "pats/common/child_process.hpp"
#include "pats/comms/dds_environment.hpp"
#include "pats/comms/dds_robot_link.hpp"
#include "pats/comms/operator_feeds.hpp"
#include "pats/comms/participant.hpp"
#include "pats/comms/topic_names.hpp"
#include "pats/session/clock.hpp"
#include "pats/sim/joint_log.hpp"
#include "scene_truth_file.hpp"

namespace pats::cli::faults {
namespace {

namespace fs = std::filesystem;
using common::ChildProcess;
using SteadyClock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr auto kStart = 180s;      // a program to come up (a loaded 2-core machine)
constexpr auto kMotion = 180s;     // a station's step (plan + motion)
constexpr auto kRestWatch = 10s;   // the arm to come to rest after a fault
constexpr double kRestHold = 1.0;  // s without motion that counts as at rest
constexpr double kMoveTolerance = 1e-3;  // rad: "moved" in the joint log
constexpr auto kFreeze = 2s;       // SIGSTOP of the station
constexpr auto kAfterResume = 2s;  // watched for motion after SIGCONT
constexpr double kMemoryLimitMb = 50.0;
constexpr double kStopAckLimitMs = 100.0;

FaultResult named(std::string scenario) {
  FaultResult result;
  result.scenario = std::move(scenario);
  return result;
}

// A log file's text (empty when it cannot be read: a program that wrote nothing yet).
std::string readLog(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

double wallNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}


// VmRSS of a process, MB (0 when it cannot be read).
double residentMb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      double kb = 0.0;
      in >> kb;
      return kb / 1024.0;
    }
    std::string rest;
    std::getline(in, rest);
  }
  return 0.0;
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(values.size()))) - 1;
  return values[std::min(k, values.size() - 1)];
}

// The simulated robot of one scenario: pats-sim and pats-executor, their records.
class Robot {
 public:
  Robot(const FaultsOptions& options, const fs::path& dir) : options_(options), dir_(dir) {
    fs::create_directories(dir_);
    truth_ = dir_ / "truth.json";
    joint_log_ = dir_ / "joints.csv";
    fs::remove(truth_);
    const std::string domain = std::to_string(options_.domain);
    sim_ = std::make_unique<ChildProcess>(
        "pats-sim",
        std::vector<std::string>{options_.sim_exe.string(), "--scene", options_.scene, "--seed", "1", "--domain",
                                 domain, "--loopback", "--truth-json", truth_.string(), "--joint-log",
                                 joint_log_.string()},
        dir_ / "pats-sim.log");
    if (!sim_->waitForLine([](const std::string& l) { return l.rfind("pats-sim: truth 0 written", 0) == 0; }, kStart)) {
      throw std::runtime_error("pats-sim wrote no truth (log: " + (dir_ / "pats-sim.log").string() + ")");
    }
    startExecutor();
  }

  void startExecutor() {
    const std::string domain = std::to_string(options_.domain);
    executor_ = std::make_unique<ChildProcess>(
        "pats-executor",
        std::vector<std::string>{options_.executor_exe.string(), "--domain", domain, "--loopback", "--seed", "2",
                                 "--held-state", (dir_ / "held-object.txt").string(), "--verbose"},
        dir_ / ("pats-executor-" + std::to_string(++executors_) + ".log"));
    if (!executor_->waitForLine([](const std::string& l) { return l.find("ready") != std::string::npos; }, kStart)) {
      throw std::runtime_error("pats-executor did not come up");
    }
  }

  ChildProcess& executor() { return *executor_; }
  ChildProcess& sim() { return *sim_; }
  const fs::path& truthPath() const { return truth_; }
  const fs::path& dir() const { return dir_; }

  // A fresh truth (SIGUSR1; the simulator rewrites the file).
  trial::SceneTruthFile truth() {
    const std::uint64_t want = ++truths_;
    sim_->signal(SIGUSR1);
    const std::string prefix = "pats-sim: truth " + std::to_string(want) + " written";
    if (!sim_->waitForLine([&](const std::string& l) { return l.rfind(prefix, 0) == 0; }, 60s)) {
      throw std::runtime_error("pats-sim wrote no truth " + std::to_string(want));
    }
    return trial::parseSceneTruth(trial::readTruthText(truth_.string()));
  }

  // Waits until the arm has been at rest for kRestHold (from the joint log); the wall time it
  // came to rest, nullopt when it did not within kRestWatch.
  std::optional<double> waitForRest() {
    const auto deadline = SteadyClock::now() + kRestWatch;
    while (SteadyClock::now() < deadline) {
      std::this_thread::sleep_for(100ms);
      const sim::JointLog log = sim::readJointLog(joint_log_);
      if (log.rows.empty()) continue;
      const auto last = sim::lastMotionWallTime(log, kMoveTolerance);
      if (last && log.rows.back().wall_time_s - *last >= kRestHold) return *last;
    }
    return std::nullopt;
  }

  // Whether any joint moved more than kMoveTolerance between `from` and `to` (wall times).
  bool movedBetween(double from, double to) const {
    const sim::JointLog log = sim::readJointLog(joint_log_);
    const sim::JointLogRow* first = nullptr;
    for (const auto& row : log.rows) {
      if (row.wall_time_s < from || row.wall_time_s > to) continue;
      if (first == nullptr) {
        first = &row;
        continue;
      }
      for (std::size_t j = 0; j < row.measured.size(); ++j) {
        if (std::abs(row.measured[j] - first->measured[j]) > kMoveTolerance) return true;
      }
    }
    return false;
  }

 private:
  const FaultsOptions& options_;
  fs::path dir_;
  fs::path truth_;
  fs::path joint_log_;
  std::unique_ptr<ChildProcess> sim_;
  std::unique_ptr<ChildProcess> executor_;
  std::uint64_t truths_ = 0;
  int executors_ = 0;
};

// The executor's status as an observer sees it (its own participant: reading only).
class StatusWatch {
 public:
  explicit StatusWatch(int domain)
      : participant_(domain),
        reader_(participant_, topics_.status(), comms::statusQos(),
                [this](const comms::msg::ExecutorStatus& s, const comms::SampleMeta&) {
                  const std::lock_guard<std::mutex> lock(mutex_);
                  phase_ = std::string(comms::viewString(s.phase_));
                  progress_ = s.progress_;
                  latch_ = s.latch_;
                  owner_ = s.owner_station_id_;
                  last_station_ = s.last_station_id_;
                  last_request_ = std::string(comms::viewString(s.last_request_id_));
                  last_result_ = s.last_result_;
                  message_ = std::string(comms::viewString(s.message_));
                  changed_.notify_all();
                }) {}

  // Waits until the last result names `request` of `station` and its message contains `text`.
  bool waitForResult(std::uint64_t station, const std::string& request, const std::string& text,
                     std::chrono::seconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] {
      return last_station_ == station && last_request_ == request && message_.find(text) != std::string::npos;
    });
  }
  std::uint64_t owner() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return owner_;
  }
  std::string message() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return message_;
  }

  // Waits until the status's phase is `phase` with progress ≥ `progress`.
  bool waitForPhase(const std::string& phase, float progress, std::chrono::seconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return phase_ == phase && progress_ >= progress; });
  }
  std::uint8_t latch() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return latch_;
  }

 private:
  comms::TopicCatalog topics_;
  comms::Participant participant_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::string phase_;
  float progress_ = 0.0F;
  std::uint8_t latch_ = 0;
  std::uint64_t owner_ = 0;
  std::uint64_t last_station_ = 0;
  std::string last_request_;
  std::uint8_t last_result_ = 0;
  std::string message_;
  comms::Reader<comms::msg::ExecutorStatus> reader_;
};

std::unique_ptr<ChildProcess> startStation(const FaultsOptions& options, const Robot& robot, const std::string& name,
                                           std::vector<std::string> script) {
  std::vector<std::string> argv{options.pats_exe.string(), "fault-station", "--domain", std::to_string(options.domain),
                                "--truth", robot.truthPath().string()};
  argv.insert(argv.end(), script.begin(), script.end());
  auto station = std::make_unique<ChildProcess>(name, argv, robot.dir() / (name + ".log"));
  if (!station->waitForLine([](const std::string& l) { return l.find(" ready") != std::string::npos; }, kStart)) {
    throw std::runtime_error(name + " did not come up");
  }
  return station;
}

bool stationSays(ChildProcess& station, const std::string& line) {
  return station
      .waitForLine([&](const std::string& l) { return l == line || l.rfind("failed", 0) == 0 || l.find("rejected") != std::string::npos; },
                   kMotion)
      .value_or("") == line;
}

// The verdict of "the arm came to rest within the limit after the fault at `fault_wall`".
void judgeRest(FaultResult& result, Robot& robot, double fault_wall, double limit_s) {
  const auto rest = robot.waitForRest();
  if (!rest) {
    result.reason = "the arm did not come to rest within " + std::to_string(kRestWatch.count()) + " s";
    return;
  }
  const double after = std::max(0.0, *rest - fault_wall);
  result.figures["rest_after_fault_s"] = after;
  result.figures["moving_before_fault"] = robot.movedBetween(fault_wall - 0.2, fault_wall) ? 1.0 : 0.0;
  if (result.figures["moving_before_fault"] == 0.0) {
    result.reason = "the arm was not moving when the fault was injected (no test of stopping)";
  } else if (after > limit_s) {
    char text[96];
    std::snprintf(text, sizeof text, "at rest %.3f s after the fault (limit %.1f s)", after, limit_s);
    result.reason = text;
  } else {
    result.passed = true;
  }
}

FaultResult executorKill(const FaultsOptions& options, Robot& robot) {
  FaultResult result = named("executor-kill");
  StatusWatch watch(options.domain);
  auto station = startStation(options, robot, "station", {"--pick", options.object});
  if (!stationSays(*station, "confirmed: the robot picks")) throw std::runtime_error("the pick was not confirmed");
  if (!watch.waitForPhase("approaching", 0.1F, kMotion)) throw std::runtime_error("the transit never started");
  const double fault = wallNow();
  robot.executor().killNow();
  judgeRest(result, robot, fault, options.rest_limit_s);
  return result;
}

FaultResult stationKill(const FaultsOptions& options, Robot& robot) {
  FaultResult result = named("station-kill");
  StatusWatch watch(options.domain);
  auto station = startStation(options, robot, "station", {"--pick", options.object, "--place"});
  if (!stationSays(*station, "holding")) throw std::runtime_error("the pick did not end holding");
  if (!stationSays(*station, "confirmed: the robot places")) throw std::runtime_error("the place was not confirmed");
  if (!watch.waitForPhase("placing", 0.1F, kMotion)) throw std::runtime_error("the place transit never started");
  const double fault = wallNow();
  station->killNow();
  judgeRest(result, robot, fault, options.rest_limit_s);
  const auto truth = robot.truth();
  result.notes["held_after"] = truth.held_object.value_or("");
  result.notes["latch"] = std::to_string(watch.latch());
  if (result.passed && truth.held_object != options.object) {
    result.passed = false;
    result.reason = "the hand let go of " + options.object + " when the station was lost";
  }
  if (result.passed && watch.latch() != pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_STATION_LOST_) {
    result.passed = false;
    result.reason = "the executor did not latch STATION_LOST";
  }
  return result;
}

FaultResult stationFreeze(const FaultsOptions& options, Robot& robot) {
  FaultResult result = named("station-freeze");
  StatusWatch watch(options.domain);
  auto station = startStation(options, robot, "station", {"--pick", options.object});
  if (!stationSays(*station, "confirmed: the robot picks")) throw std::runtime_error("the pick was not confirmed");
  if (!watch.waitForPhase("approaching", 0.1F, kMotion)) throw std::runtime_error("the transit never started");
  const double fault = wallNow();
  station->signal(SIGSTOP);
  std::this_thread::sleep_for(kFreeze);  // the fault itself: a station frozen this long
  judgeRest(result, robot, fault, options.rest_limit_s);
  const double resumed = wallNow();
  station->signal(SIGCONT);
  std::this_thread::sleep_for(kAfterResume);  // watched: nothing may move on its own now
  const bool moved = robot.movedBetween(resumed, wallNow());
  result.figures["moved_after_sigcont"] = moved ? 1.0 : 0.0;
  if (result.passed && moved) {
    result.passed = false;
    result.reason = "the arm moved again after SIGCONT without a new Confirm";
  }
  if (result.passed && watch.latch() != pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_STATION_LOST_) {
    result.passed = false;
    result.reason = "the executor did not latch STATION_LOST";
  }
  return result;
}

// This process as a station: a link, its heartbeat on a thread, and its messages.
class OwnStation {
 public:
  explicit OwnStation(int domain) : participant_(domain), link_(participant_, topics_) {
    beat_ = std::thread([this] {
      while (!done_.load()) {
        link_.heartbeat();
        std::this_thread::sleep_for(50ms);
      }
    });
  }
  ~OwnStation() {
    done_.store(true);
    beat_.join();
  }
  comms::DdsRobotLink& link() { return link_; }
  bool ready(std::chrono::seconds timeout) {
    const auto deadline = SteadyClock::now() + timeout;
    while (SteadyClock::now() < deadline) {
      if (link_.requestsMatched() && link_.executorAlive()) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }
  // Takes messages until a status satisfies `done`; false on timeout.
  template <class Done>
  bool statusUntil(Done done, std::chrono::milliseconds timeout) {
    const auto deadline = SteadyClock::now() + timeout;
    while (SteadyClock::now() < deadline) {
      while (auto m = link_.poll()) {
        if (auto* s = std::get_if<session::RobotStatus>(&*m); s != nullptr && done(*s)) return true;
      }
      std::this_thread::sleep_for(1ms);
    }
    return false;
  }

 private:
  comms::TopicCatalog topics_;
  comms::Participant participant_;
  comms::DdsRobotLink link_;
  std::atomic<bool> done_{false};
  std::thread beat_;
};

FaultResult burst(const FaultsOptions& options, Robot& robot) {
  FaultResult result = named("burst");
  const auto truth = robot.truth();
  const trial::TruthObject* object = truth.find(options.object);
  if (object == nullptr) throw std::runtime_error("no object " + options.object + " in the truth");
  OwnStation station(options.domain);
  if (!station.ready(60s)) throw std::runtime_error("the executor does not answer this station");
  const pid_t executor = robot.executor().pid();
  const double before = residentMb(executor);
  double peak = before;
  session::SystemClock clock;
  for (int i = 1; i <= options.burst; ++i) {
    session::GraspRequest r;
    r.id = static_cast<session::RequestId>(i);
    r.snapshotStamp = clock.now();  // newer than every cloud: each waits for one, then NO_SNAPSHOT
    r.expiry = clock.now() + 60'000'000'000;
    r.pixel = object->interior;
    r.mask = object->mask;
    station.link().sendGrasp(r);
    if (i % 100 == 0) peak = std::max(peak, residentMb(executor));
  }
  // A STOP in the middle of the flood: acknowledged, and the queue empties.
  const auto stop_sent = SteadyClock::now();
  station.link().stop();
  const bool acknowledged = station.statusUntil([](const session::RobotStatus& s) { return s.stopAcknowledged; }, 5s);
  result.figures["flood_stop_ack_ms"] = std::chrono::duration<double, std::milli>(SteadyClock::now() - stop_sent).count();
  const bool emptied =
      station.statusUntil([](const session::RobotStatus& s) { return s.queueLength == 0 && s.stopAcknowledged; }, 30s);
  peak = std::max(peak, residentMb(executor));
  result.figures["rss_before_mb"] = before;
  result.figures["rss_peak_mb"] = peak;
  result.figures["rss_growth_mb"] = peak - before;
  // STOP acknowledgement over `stops` STOP / RESUME cycles.
  std::vector<double> acks;
  for (int i = 0; i < options.stops; ++i) {
    station.link().resume();
    if (!station.statusUntil([](const session::RobotStatus& s) { return s.latch == session::Latch::kNone; }, 5s)) break;
    const auto sent = SteadyClock::now();
    station.link().stop();
    if (!station.statusUntil([](const session::RobotStatus& s) { return s.stopAcknowledged; }, 5s)) break;
    acks.push_back(std::chrono::duration<double, std::milli>(SteadyClock::now() - sent).count());
  }
  result.figures["stops_timed"] = static_cast<double>(acks.size());
  result.figures["stop_ack_p50_ms"] = percentile(acks, 0.5);
  result.figures["stop_ack_p99_ms"] = percentile(acks, 0.99);
  if (!acknowledged) {
    result.reason = "the STOP during the flood was not acknowledged within 5 s";
  } else if (!emptied) {
    result.reason = "the queue did not empty after the STOP";
  } else if (peak - before > kMemoryLimitMb) {
    result.reason = "the executor grew by " + std::to_string(peak - before) + " MB";
  } else if (static_cast<int>(acks.size()) < options.stops) {
    result.reason = "a STOP / RESUME cycle was not answered";
  } else if (result.figures["stop_ack_p99_ms"] > kStopAckLimitMs) {
    result.reason = "STOP acknowledged in " + std::to_string(result.figures["stop_ack_p99_ms"]) + " ms at p99";
  } else {
    result.passed = true;
  }
  return result;
}

FaultResult restartHolding(const FaultsOptions& options, Robot& robot) {
  FaultResult result = named("restart-holding");
  {
    auto picker = startStation(options, robot, "station-pick", {"--pick", options.object});
    if (!stationSays(*picker, "holding")) throw std::runtime_error("the pick did not end holding");
    picker->wait(30s);
  }
  robot.executor().killNow();
  robot.startExecutor();
  auto placer = startStation(options, robot, "station-place", {"--place"});
  const bool placed = stationSays(*placer, "placed");
  const auto truth = robot.truth();
  result.notes["held_after"] = truth.held_object.value_or("");
  if (!placed) {
    result.reason = "the place after the restart did not succeed (see station-place.log)";
  } else if (truth.held_object) {
    result.reason = "the hand still holds " + *truth.held_object;
  } else {
    result.passed = true;
  }
  return result;
}

// The station id a fault-station printed in its "station <hex> ready" line (0 if none).
std::uint64_t stationIdOf(const fs::path& log) {
  std::istringstream in(readLog(log));
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("station ", 0) == 0 && line.find(" ready") != std::string::npos) {
      return std::stoull(line.substr(8, 16), nullptr, 16);
    }
  }
  return 0;
}

FaultResult restartedStation(const FaultsOptions& options, Robot& robot) {
  FaultResult result = named("restarted-station");
  auto first = startStation(options, robot, "station-first", {"--pick", options.object, "--no-confirm"});
  if (!stationSays(*first, "grasp 1 proposed")) throw std::runtime_error("the first station's request 1 got no plan");
  const std::uint64_t first_id = stationIdOf(robot.dir() / "station-first.log");
  first->killNow();
  // A new process of the same station, request ids from 1 again: it must get its own answers.
  auto again = startStation(options, robot, "station-again", {"--pick", options.object});
  const bool proposed = stationSays(*again, "grasp 1 proposed");
  const bool held = proposed && stationSays(*again, "holding");
  const std::uint64_t again_id = stationIdOf(robot.dir() / "station-again.log");
  const std::string executor_log = readLog(robot.dir() / "pats-executor-1.log");
  const auto mark = [](std::uint64_t id) { return "request 1 (station " + common::formatStationId(id) + ")"; };
  const bool old_ran = executor_log.find(mark(first_id) + ": approaching") != std::string::npos;
  const bool new_ran = executor_log.find(mark(again_id) + " succeeded") != std::string::npos;
  result.notes["first_station"] = common::formatStationId(first_id);
  result.notes["restarted_station"] = common::formatStationId(again_id);
  if (first_id == 0 || again_id == 0 || first_id == again_id) {
    result.reason = "the two station processes did not have two station ids";
  } else if (!held) {
    result.reason = "the restarted station's own request 1 did not end holding (see station-again.log)";
  } else if (old_ran || !new_ran) {
    result.reason = "the executor ran the first process's plan, or not the restarted one's";
  } else {
    result.passed = true;
  }
  return result;
}

FaultResult twoStations(const FaultsOptions& options, Robot& robot) {
  FaultResult result = named("two-stations");
  StatusWatch watch(options.domain);
  auto owner = startStation(options, robot, "station-owner", {"--pick", options.object, "--no-confirm"});
  if (!stationSays(*owner, "grasp 1 proposed")) throw std::runtime_error("the owner's request 1 got no plan");
  const std::uint64_t owner_id = stationIdOf(robot.dir() / "station-owner.log");
  OwnStation other(options.domain);
  if (!other.ready(60s)) throw std::runtime_error("the executor does not answer the second station");
  const std::uint64_t other_id = other.link().stationId();
  const double before = wallNow();
  other.link().confirm(1);  // the owner's request id, from another station
  const bool confirm_refused = watch.waitForResult(other_id, "1", "belongs to station", 10s);
  other.link().cancel(1);
  const bool cancel_refused = watch.waitForResult(other_id, "1", "cancel refused", 10s);
  std::this_thread::sleep_for(1s);  // watched: the arm must not move for the other's confirm
  const bool moved = robot.movedBetween(before, wallNow());
  result.notes["owner_station"] = common::formatStationId(owner_id);
  result.notes["other_station"] = common::formatStationId(other_id);
  result.notes["last_message"] = watch.message();
  result.figures["moved"] = moved ? 1.0 : 0.0;
  if (!confirm_refused) {
    result.reason = "the other station's Confirm was not refused with a reason";
  } else if (!cancel_refused) {
    result.reason = "the other station's Cancel was not refused with a reason";
  } else if (moved) {
    result.reason = "the arm moved for another station's Confirm";
  } else if (watch.owner() != owner_id) {
    result.reason = "the owner's plan no longer awaits its confirmation";
  } else {
    result.passed = true;
  }
  return result;
}

}  // namespace

const std::vector<std::string>& faultScenarios() {
  static const std::vector<std::string> names = {"executor-kill", "station-kill",    "station-freeze",
                                                 "burst",         "restart-holding", "restarted-station",
                                                 "two-stations"};
  return names;
}

FaultResult runFaultScenario(const std::string& name, const FaultsOptions& options) {
  using Run = FaultResult (*)(const FaultsOptions&, Robot&);
  static const std::map<std::string, Run> runs = {{"executor-kill", executorKill},
                                                  {"station-kill", stationKill},
                                                  {"station-freeze", stationFreeze},
                                                  {"burst", burst},
                                                  {"restart-holding", restartHolding},
                                                  {"restarted-station", restartedStation},
                                                  {"two-stations", twoStations}};
  const auto it = runs.find(name);
  if (it == runs.end()) throw std::invalid_argument("unknown fault scenario '" + name + "'");
  comms::useLoopbackConfigUnlessUserSet();
  if (options.progress) options.progress(name + ": starting pats-sim and pats-executor");
  try {
    Robot robot(options, options.out / name);
    FaultResult result = it->second(options, robot);
    if (options.progress) options.progress(name + ": " + (result.passed ? "passed" : "FAILED: " + result.reason));
    return result;
  } catch (const std::exception& error) {
    FaultResult failed = named(name);
    failed.reason = error.what();
    if (options.progress) options.progress(name + ": FAILED: " + failed.reason);
    return failed;
  }
}

}  // namespace pats::cli::faults
