// The other process of the cross-process comms tests. Roles:
//   status-writer <domain>    publish ExecutorStatus on rt/pats/status every 100 ms until killed
//   grasp-executor <domain>   answer each GraspRequest with a Plan: a rejection when
//                             checkGraspRequest refuses it, else an (empty) proposal; exits
//                             after <count> requests
//   scripted-executor <domain>
//                             a minimal executor speaking the executor protocol: a grasp or
//                             place request is answered by a Plan to its station (a rejection
//                             when the request checks refuse it); a confirm from that station
//                             runs the phases of executor_protocol.hpp with a status per step and
//                             ends with last_result SUCCEEDED; CANCEL / STOP end a request early
//                             (prints "cancelled" / "stopped"); STOP latches (latch_station_id,
//                             latch_command_id), RESUME releases (prints "resumed"); the status
//                             names the station of its current request (owner_station_id) and of
//                             its last result (last_station_id) separately, and is republished
//                             every 100 ms
//   echo <domain> <count>     take <count> Images from rt/test/echo/image_in and PointCloud2s
//                             from rt/test/echo/cloud_in (reliable) and write each back
//                             unchanged on .../image_out and .../cloud_out
// Prints "ready" once its endpoints exist, then one line per event.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include "pats/comms/dds_environment.hpp"
#include "pats/comms/executor_protocol.hpp"
#include "pats/comms/participant.hpp"
#include "pats/comms/reader.hpp"
#include "pats/comms/request_validation.hpp"
#include "pats/comms/topic_names.hpp"
#include "pats/comms/writer.hpp"

namespace pc = pats::comms;

namespace {

void say(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

int statusWriter(dds_domainid_t domain) {
  pc::Participant participant(domain);
  const pc::TopicCatalog topics;
  pc::Writer<pc::msg::ExecutorStatus> writer(participant, topics.status(), pc::statusQos());
  say("ready");
  for (int i = 0;; ++i) {
    pc::Message<pc::msg::ExecutorStatus> status;
    pc::setHeader(status->header_, pc::Clock::now(), "");
    status->state_ = pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_IDLE_;
    pc::assignString(status->message_, "alive " + std::to_string(i));
    writer.write(*status);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

int graspExecutor(dds_domainid_t domain, int count) {
  pc::Participant participant(domain);
  const pc::TopicCatalog topics;
  pc::Reader<pc::msg::GraspRequest> requests(participant, topics.graspRequest(),
                                              pc::commandQos());
  pc::Writer<pc::msg::Plan> plans(participant, topics.plan(), pc::reliableQos());
  say("ready");
  for (int handled = 0; handled < count;) {
    auto request = requests.take(std::chrono::seconds(30));
    if (!request) return 2;
    const std::string id(pc::viewString((*request)->request_id_));
    const auto rejection = pc::checkGraspRequest(**request);
    if (rejection) {
      auto plan = pc::makeRejection(id, pats_msgs_msg_dds__Plan_Constants_KIND_GRASP_, *rejection,
                                    pc::Clock::now(), "base");
      plan->station_id_ = (*request)->station_id_;
      plans.write(*plan);
      say("rejected " + id + " " + rejection->reason);
    } else {
      pc::Message<pc::msg::Plan> plan;
      pc::setHeader(plan->header_, pc::Clock::now(), "base");
      pc::assignString(plan->request_id_, id);
      plan->station_id_ = (*request)->station_id_;
      plan->accepted_ = true;
      plan->pose_.orientation_.w_ = 1.0;
      plans.write(*plan);
      say("accepted " + id);
    }
    ++handled;
  }
  // Let the reliable plans reach the reader before the writer disappears.
  plans.waitForReaders(1, std::chrono::seconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  return 0;
}

class ScriptedExecutor {
 public:
  explicit ScriptedExecutor(dds_domainid_t domain)
      : participant_(domain),
        grasps_(participant_, topics_.graspRequest(), pc::commandQos()),
        places_(participant_, topics_.placeRequest(), pc::commandQos()),
        commands_(participant_, topics_.command(), pc::commandQos()),
        plans_(participant_, topics_.plan(), pc::reliableQos()),
        status_(participant_, topics_.status(), pc::statusQos()) {}

  int run() {
    publish(kIdle, "", 0, "idle");
    say("ready");
    const auto end = std::chrono::steady_clock::now() + std::chrono::minutes(5);
    auto next_status = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() < end) {
      for (auto& r : grasps_.takeAll()) {
        onRequest(r->station_id_, pc::viewString(r->request_id_), kKindGrasp,
                  pc::checkGraspRequest(*r));
      }
      for (auto& r : places_.takeAll()) {
        onRequest(r->station_id_, pc::viewString(r->request_id_), kKindPlace,
                  pc::checkPlaceRequest(*r));
      }
      for (auto& c : commands_.takeAll()) onCommand(*c);
      if (std::chrono::steady_clock::now() >= next_status) {
        republish();
        next_status += std::chrono::milliseconds(100);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return 0;
  }

 private:
  static constexpr std::uint8_t kKindGrasp = pats_msgs_msg_dds__Plan_Constants_KIND_GRASP_;
  static constexpr std::uint8_t kKindPlace = pats_msgs_msg_dds__Plan_Constants_KIND_PLACE_;
  static constexpr std::uint8_t kIdle = pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_IDLE_;
  static constexpr std::uint8_t kPlanning =
      pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_PLANNING_;
  static constexpr std::uint8_t kAwaiting =
      pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_AWAITING_CONFIRMATION_;
  static constexpr std::uint8_t kExecuting =
      pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_EXECUTING_;
  static constexpr std::uint8_t kStopped =
      pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_STOPPED_;

  void onRequest(std::uint64_t station, std::string_view id_view, std::uint8_t kind,
                 const std::optional<pc::Rejection>& rejection) {
    const std::string id(id_view);
    station_ = station;
    if (rejection) {
      auto plan = pc::makeRejection(id, kind, *rejection, pc::Clock::now(), pc::protocol::kBaseFrame);
      plan->station_id_ = station_;
      plans_.write(*plan);
      finish(id, pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_REJECTED_, rejection->reason);
      return;
    }
    publish(kPlanning, pc::protocol::kPlanningPhase, 0, "planning", id);
    pc::Message<pc::msg::Plan> plan;
    pc::setHeader(plan->header_, pc::Clock::now(), pc::protocol::kBaseFrame);
    pc::assignString(plan->request_id_, id);
    plan->station_id_ = station_;
    plan->kind_ = kind;
    plan->accepted_ = true;
    plan->confirm_within_ = pc::toDurationMsg(std::chrono::seconds(20));
    plan->pose_.position_ = {0.5, 0.0, kind == kKindGrasp ? 0.1 : 0.2};
    plan->pose_.orientation_ = {1.0, 0.0, 0.0, 0.0};  // tool z pointing down
    plan->approach_type_ = pats_msgs_msg_dds__Plan_Constants_APPROACH_TOP_;
    plan->width_ = 0.04;
    plan->approach_ = {0.0, 0.0, -1.0};
    plan->approach_distance_ = 0.1;
    plans_.write(*plan);
    pending_ = id;
    pending_kind_ = kind;
    publish(kAwaiting, pc::protocol::kPlanningPhase, 1, "awaiting confirmation", id);
  }

  void onCommand(const pc::msg::Command& c) {
    const std::string id(pc::viewString(c.request_id_));
    if (c.action_ == pats_msgs_msg_dds__Command_Constants_ACTION_RESUME_) {
      latch_ = pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_NONE_;
      latch_station_ = 0;
      latch_command_ = 0;
      say("resumed");
      republish();
      return;
    }
    if (c.action_ == pats_msgs_msg_dds__Command_Constants_ACTION_STOP_) {
      latch_ = pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_STOP_;
      latch_station_ = c.station_id_;
      latch_command_ = c.command_id_;
      say("stopped");
      const std::string current = pending_;
      pending_.clear();
      publish(kStopped, pc::protocol::kStoppedPhase, 0, "stopped by operator", "",
              current, pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_STOPPED_);
      return;
    }
    if (pc::checkCommand(c) || id != pending_ || c.station_id_ != station_) return;  // not its own
    if (c.action_ == pats_msgs_msg_dds__Command_Constants_ACTION_CANCEL_) {
      say("cancelled");
      pending_.clear();
      finish(id, pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_CANCELLED_, "cancelled");
      return;
    }
    execute(id);
  }

  // Runs the phases, watching the command topic for STOP / CANCEL between steps.
  void execute(const std::string& id) {
    const bool grasp = pending_kind_ == kKindGrasp;
    const std::string_view phases[3] = {
        grasp ? pc::protocol::kApproachingPhase : pc::protocol::kPlacingPhase,
        grasp ? pc::protocol::kGraspingPhase : pc::protocol::kReleasingPhase,
        grasp ? pc::protocol::kLiftingPhase : pc::protocol::kRetreatingPhase};
    for (const std::string_view phase : phases) {
      for (int step = 1; step <= 2; ++step) {
        publish(kExecuting, phase, 0.5f * static_cast<float>(step), "executing", id);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        for (auto& c : commands_.takeAll()) {
          onCommand(*c);
          if (pending_ != id) return;  // stopped or cancelled
        }
      }
    }
    holding_ = grasp;
    pending_.clear();
    publish(kIdle, grasp ? pc::protocol::kHoldingPhase : pc::protocol::kDonePhase, 1,
            grasp ? "holding" : "placed", "", id,
            pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_SUCCEEDED_);
  }

  void finish(const std::string& id, std::uint8_t result, const std::string& message) {
    publish(kIdle, "", 0, message, "", id, result);
  }

  void publish(std::uint8_t state, std::string_view phase, float progress,
               const std::string& message, const std::string& current = "",
               std::optional<std::string> last_id = std::nullopt,
               std::uint8_t last_result = 0) {
    state_ = state;
    phase_ = std::string(phase);
    progress_ = progress;
    message_ = message;
    current_ = current;
    owner_station_ = current.empty() ? 0 : station_;
    if (last_id) {
      last_id_ = *last_id;
      last_result_ = last_result;
      // Frozen with the result: a later request of another station does not take it over.
      last_station_ = last_id_.empty() ? 0 : station_;
    }
    republish();
  }

  void republish() {
    pc::Message<pc::msg::ExecutorStatus> s;
    pc::setHeader(s->header_, pc::Clock::now(), "");
    s->state_ = state_;
    pc::assignString(s->phase_, phase_);
    s->progress_ = progress_;
    s->owner_station_id_ = owner_station_;
    pc::assignString(s->current_request_id_, current_);
    s->holding_ = holding_;
    s->last_station_id_ = last_station_;
    s->last_result_ = last_result_;
    pc::assignString(s->last_request_id_, last_id_);
    s->latch_ = latch_;
    s->latch_station_id_ = latch_station_;
    s->latch_command_id_ = latch_command_;
    pc::assignString(s->message_, message_);
    status_.write(*s);
  }

  const pc::TopicCatalog topics_;
  pc::Participant participant_;
  pc::Reader<pc::msg::GraspRequest> grasps_;
  pc::Reader<pc::msg::PlaceRequest> places_;
  pc::Reader<pc::msg::Command> commands_;
  pc::Writer<pc::msg::Plan> plans_;
  pc::Writer<pc::msg::ExecutorStatus> status_;
  std::string pending_;
  std::uint64_t station_ = 0;        // of the request in hand (one at a time)
  std::uint64_t owner_station_ = 0;  // of current_
  std::uint64_t last_station_ = 0;   // of last_id_
  std::uint8_t latch_ = 0;
  std::uint64_t latch_station_ = 0;
  std::uint64_t latch_command_ = 0;
  std::uint8_t pending_kind_ = kKindGrasp;
  bool holding_ = false;
  std::uint8_t state_ = kIdle;
  std::string phase_;
  float progress_ = 0;
  std::string message_;
  std::string current_;
  std::string last_id_;
  std::uint8_t last_result_ = 0;
};

int echo(dds_domainid_t domain, int count) {
  pc::Participant participant(domain);
  pc::Reader<pc::msg::Image> images(participant, "rt/test/echo/image_in", pc::reliableQos());
  pc::Writer<pc::msg::Image> images_out(participant, "rt/test/echo/image_out", pc::reliableQos());
  pc::Reader<pc::msg::PointCloud2> clouds(participant, "rt/test/echo/cloud_in", pc::reliableQos());
  pc::Writer<pc::msg::PointCloud2> clouds_out(participant, "rt/test/echo/cloud_out",
                                              pc::reliableQos());
  say("ready");
  for (int i = 0; i < count; ++i) {
    auto image = images.take(std::chrono::seconds(60));
    if (!image) return 2;
    images_out.write(**image);
    auto cloud = clouds.take(std::chrono::seconds(60));
    if (!cloud) return 3;
    clouds_out.write(**cloud);
    say("echoed " + std::to_string(i));
  }
  // Reliable samples still in flight must reach the test before this writer goes away.
  std::this_thread::sleep_for(std::chrono::seconds(3));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s status-writer|grasp-executor|scripted-executor|echo <domain> [count]\n", argv[0]);
    return 64;
  }
  try {
    pc::useLoopbackConfigUnlessUserSet();
    const std::string role = argv[1];
    const dds_domainid_t domain = pc::parseDomainId(argv[2]);
    if (role == "status-writer") return statusWriter(domain);
    if (role == "scripted-executor") return ScriptedExecutor(domain).run();
    if (role == "echo") return echo(domain, argc > 3 ? std::atoi(argv[3]) : 1);
    if (role == "grasp-executor") return graspExecutor(domain, argc > 3 ? std::atoi(argv[3]) : 1);
    std::fprintf(stderr, "unknown role %s\n", role.c_str());
    return 64;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "comms_test_peer: %s\n", e.what());
    return 1;
  }
}
