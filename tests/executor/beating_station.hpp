#pragma once
// The test as a station: a thread that sends this station's heartbeat every 50 ms (well inside
// the executor's 250 ms lease) until paused or destroyed, as the station's GUI thread does.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

#include "pats/comms/message.hpp"
#include "pats/comms/participant.hpp"
#include "pats/comms/qos.hpp"
#include "pats/comms/time_conversion.hpp"
#include "pats/comms/topic_names.hpp"
#include "pats/comms/writer.hpp"

namespace pats::executor::testing {

class BeatingStation {
 public:
  BeatingStation(const comms::Participant& participant, const comms::TopicCatalog& topics, std::uint64_t station)
      : station_(station), writer_(participant, topics.heartbeat(), comms::sensorQos(1)) {
    thread_ = std::thread([this] { run(); });
  }
  ~BeatingStation() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  BeatingStation(const BeatingStation&) = delete;
  BeatingStation& operator=(const BeatingStation&) = delete;

  /// Stops / restarts the beats (a frozen or recovered station).
  void setBeating(bool beating) { beating_.store(beating); }
  std::uint64_t station() const { return station_; }

 private:
  void run() {
    std::uint64_t sequence = 0;
    std::unique_lock<std::mutex> lock(mutex_);
    while (!done_) {
      if (beating_.load()) {
        comms::Message<comms::msg::StationHeartbeat> beat;
        comms::setHeader(beat->header_, comms::Clock::now(), "");
        beat->station_id_ = station_;
        beat->sequence_ = ++sequence;
        comms::assignString(beat->station_name_, "test station");
        writer_.write(*beat);
      }
      wake_.wait_for(lock, std::chrono::milliseconds(50), [&] { return done_; });
    }
  }

  const std::uint64_t station_;
  comms::Writer<comms::msg::StationHeartbeat> writer_;
  std::atomic<bool> beating_{true};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::thread thread_;
};

}  // namespace pats::executor::testing
