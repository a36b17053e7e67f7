#include "fault_station.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "pats/comms/dds_environment.hpp"
#include "pats/comms/dds_robot_link.hpp"
#include "pats/comms/operator_feeds.hpp"
#include "pats/comms/participant.hpp"
#include "pats/comms/topic_names.hpp"
#include "pats/session/clock.hpp"
#include "scene_truth_file.hpp"

namespace pats::cli::faults {
namespace {

using SteadyClock = std::chrono::steady_clock;
constexpr auto kLoop = std::chrono::milliseconds(10);
constexpr auto kBeat = std::chrono::milliseconds(50);  // 20 Hz
// A tap waits this long after its frame, so the cloud of that instant has reached the executor.
constexpr auto kCloudLag = std::chrono::milliseconds(600);
constexpr session::TimeNs kTimeToLive = 60'000'000'000;

void say(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

class ScriptedStation {
 public:
  explicit ScriptedStation(const FaultStationArgs& args)
      : args_(args),
        participant_(args.domain),
        feeds_(participant_, topics_),
        link_(participant_, topics_),
        next_id_(args.firstRequest) {}

  int run() {
    const trial::SceneTruthFile truth = readTruth();
    if (!waitFor([&] { return link_.requestsMatched() && link_.executorAlive() && feeds_.latestColor(); })) {
      say("failed: no executor or camera on domain " + std::to_string(args_.domain));
      return 2;
    }
    say("station " + common::formatStationId(link_.stationId()) + " ready");
    if (!args_.pick.empty()) {
      const trial::TruthObject* object = truth.find(args_.pick);
      if (object == nullptr) {
        say("failed: no object '" + args_.pick + "' in the truth");
        return 2;
      }
      session::GraspRequest grasp;
      grasp.id = next_id_++;
      grasp.snapshotStamp = snapshot();
      grasp.expiry = clock_.now() + kTimeToLive;
      grasp.pixel = object->front_face.value_or(object->interior);
      grasp.mask = object->mask.clone();
      link_.sendGrasp(grasp);
      if (!answer(grasp.id, "grasp")) return 1;
      if (!args_.confirm) return idle();
      link_.confirm(grasp.id);
      say("confirmed: the robot picks");
      const auto result = resultOf(grasp.id);
      if (!result || result->outcome != session::Outcome::kSucceeded) return 1;
      say("holding");
    }
    if (args_.place) {
      if (truth.free_spots.empty()) {
        say("failed: no free spot on the table");
        return 2;
      }
      session::PlaceRequest place;
      place.id = next_id_++;
      place.snapshotStamp = snapshot();
      place.expiry = clock_.now() + kTimeToLive;
      place.pixel = truth.free_spots.front().pixel;
      link_.sendPlace(place);
      if (!answer(place.id, "place")) return 1;
      if (!args_.confirm) return idle();
      link_.confirm(place.id);
      say("confirmed: the robot places");
      const auto result = resultOf(place.id);
      if (!result || result->outcome != session::Outcome::kSucceeded) return 1;
      say("placed");
    }
    return 0;
  }

 private:
  trial::SceneTruthFile readTruth() const {
    return trial::parseSceneTruth(trial::readTruthText(args_.truth));
  }

  // The loop of the station's main thread: it beats, takes the link's messages, and says
  // whether `done` holds, until the timeout.
  template <class Done>
  bool waitFor(Done done) {
    const auto deadline = SteadyClock::now() + std::chrono::milliseconds(static_cast<long long>(args_.timeoutS * 1000));
    while (SteadyClock::now() < deadline) {
      beat();
      while (auto message = link_.poll()) take(std::move(*message));
      if (done()) return true;
      std::this_thread::sleep_for(kLoop);
    }
    return false;
  }

  void beat() {
    const auto now = SteadyClock::now();
    if (now - last_beat_ < kBeat) return;
    last_beat_ = now;
    link_.heartbeat();
  }

  void take(session::RobotMessage message) {
    if (auto* p = std::get_if<session::Proposal>(&message)) proposals_.push_back(*p);
    if (auto* r = std::get_if<session::RobotResult>(&message)) results_.push_back(*r);
  }

  session::TimeNs snapshot() {
    const auto frame = feeds_.latestColor();
    const session::TimeNs stamp = frame ? frame->stamp : 0;
    const auto until = SteadyClock::now() + kCloudLag;
    waitFor([&] { return SteadyClock::now() >= until; });
    return stamp;
  }

  bool answer(session::RequestId id, const char* what) {
    std::optional<session::Proposal> got;
    waitFor([&] {
      for (const auto& p : proposals_) {
        if (p.requestId == id) got = p;
      }
      return got.has_value();
    });
    if (!got) {
      say(std::string("failed: no answer to ") + what + " " + std::to_string(id));
      return false;
    }
    if (!got->feasible) {
      say(std::string(what) + " " + std::to_string(id) + " rejected: " + got->reason);
      return false;
    }
    say(std::string(what) + " " + std::to_string(id) + " proposed");
    return true;
  }

  std::optional<session::RobotResult> resultOf(session::RequestId id) {
    std::optional<session::RobotResult> got;
    waitFor([&] {
      for (const auto& r : results_) {
        if (r.requestId == id) got = r;
      }
      return got.has_value();
    });
    if (!got) {
      say("failed: request " + std::to_string(id) + " never ended");
    } else if (got->outcome != session::Outcome::kSucceeded) {
      say(std::string("failed: request ") + std::to_string(id) + " " + session::toString(got->outcome) + ": " +
          got->message);
    }
    return got;
  }

  // Keeps beating with nothing to do (a station that proposed and waits for its operator).
  int idle() {
    waitFor([] { return false; });
    return 0;
  }

  const FaultStationArgs& args_;
  session::SystemClock clock_;
  comms::TopicCatalog topics_;
  comms::Participant participant_;
  comms::OperatorFeeds feeds_;
  comms::DdsRobotLink link_;
  session::RequestId next_id_;
  SteadyClock::time_point last_beat_{};
  std::vector<session::Proposal> proposals_;
  std::vector<session::RobotResult> results_;
};

}  // namespace

int runFaultStation(const FaultStationArgs& args) {
  comms::useLoopbackConfigUnlessUserSet();
  try {
    ScriptedStation station(args);
    return station.run();
  } catch (const std::exception& error) {
    say(std::string("failed: ") + error.what());
    return 2;
  }
}

}  // namespace pats::cli::faults
