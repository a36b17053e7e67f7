#include "pats/comms/dds_bench.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <functional>
#include <istream>
#include <map>
#include <mutex>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "pats/comms/dds_environment.hpp"
#include "pats/comms/dds_error.hpp"
#include "pats/comms/participant.hpp"
#include "pats/comms/point_cloud_conversion.hpp"
#include "pats/comms/reader.hpp"
#include "pats/comms/topic_names.hpp"
#include "pats/comms/writer.hpp"

extern char** environ;

namespace pats::comms {

namespace {

using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

constexpr std::string_view kBenchNamespace = "/pats_bench";
constexpr auto kDrainTime = 500ms;          // after a phase, for the last samples to arrive
constexpr auto kMatchTimeout = 30s;
constexpr auto kPeerReplyTimeout = 30s;
constexpr auto kPollPeriod = 100ms;         // peer threads re-check the stop flag this often
constexpr double kWriterKeptPace = 0.95;    // fraction of the target rate the writer must reach

enum Stream : int { kImage = 0, kCloud = 1, kRequest = 2, kCommand = 3, kStreamCount = 4 };
constexpr const char* kStreamNames[kStreamCount] = {"image", "cloud", "grasp_request", "command"};

struct Topics {
  TopicCatalog catalog{kBenchNamespace, kBenchNamespace};
  std::string name(int stream) const {
    switch (stream) {
      case kImage: return catalog.colorImage();
      case kCloud: return catalog.depthPoints();
      case kRequest: return catalog.graspRequest();
      default: return catalog.command();
    }
  }
};

// Phase and sequence number ride in the first bytes of the payload (or the request id).
void stampPayload(std::uint8_t* data, std::uint32_t phase, std::uint64_t seq) {
  std::memcpy(data, &seq, sizeof seq);
  std::memcpy(data + sizeof seq, &phase, sizeof phase);
}
std::uint32_t payloadPhase(const std::uint8_t* data, std::size_t size) {
  std::uint32_t phase = 0;
  if (size >= 12) std::memcpy(&phase, data + 8, sizeof phase);
  return phase;
}

double percentile(std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0;
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

// ---------------------------------------------------------------------------------------------
// Publisher side

template <class T, class Mark>
std::uint64_t publishFor(Writer<T>& writer, Message<T>& message, double hz,
                         std::chrono::duration<double> duration, std::uint32_t phase, Mark mark) {
  if (hz <= 0) return 0;
  const auto period = std::chrono::duration_cast<SteadyClock::duration>(
      std::chrono::duration<double>(1.0 / hz));
  const auto start = SteadyClock::now();
  const auto end = start + std::chrono::duration_cast<SteadyClock::duration>(duration);
  auto next = start;
  std::uint64_t seq = 0;
  while (next < end) {
    std::this_thread::sleep_until(next);
    mark(*message, phase, seq);
    message->header_.stamp_ = toTimeMsg(Clock::now());
    try {
      writer.write(*message);
    } catch (const DdsError& e) {
      // A reliable keep-all writer whose reader lags past the QoS max blocking time: the sample
      // was not accepted, so it counts as sent-and-lost rather than ending the benchmark.
      if (e.code() != DDS_RETCODE_TIMEOUT) throw;
    }
    ++seq;
    next += period;
  }
  return seq;
}

class PeerProcess {
 public:
  explicit PeerProcess(const std::vector<std::string>& argv) {
    if (argv.empty()) throw std::invalid_argument("bench peer command is empty");
    int to_child[2];
    int from_child[2];
    if (pipe(to_child) != 0 || pipe(from_child) != 0) throw std::runtime_error("pipe failed");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, to_child[0], STDIN_FILENO);
    posix_spawn_file_actions_adddup2(&actions, from_child[1], STDOUT_FILENO);
    for (int fd : {to_child[0], to_child[1], from_child[0], from_child[1]}) {
      posix_spawn_file_actions_addclose(&actions, fd);
    }
    // Nor any other descriptor: this process's DDS sockets are not close-on-exec.
    posix_spawn_file_actions_addclosefrom_np(&actions, STDERR_FILENO + 1);
    std::vector<std::string> args = argv;
    std::vector<char*> cargs;
    for (auto& a : args) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    const int rc = posix_spawn(&pid_, cargs[0], &actions, nullptr, cargs.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(to_child[0]);
    close(from_child[1]);
    in_ = to_child[1];
    out_ = from_child[0];
    if (rc != 0) {
      pid_ = -1;
      throw std::runtime_error("cannot start bench peer " + argv[0] + ": " + std::strerror(rc));
    }
  }
  ~PeerProcess() {
    if (in_ >= 0) close(in_);
    if (pid_ > 0) {
      // Give it a moment to exit by itself (stdin closed), then insist.
      for (int i = 0; i < 50 && waitpid(pid_, nullptr, WNOHANG) == 0; ++i) usleep(20000);
      if (kill(pid_, 0) == 0) {
        kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
      }
    }
    if (out_ >= 0) close(out_);
  }
  PeerProcess(const PeerProcess&) = delete;
  PeerProcess& operator=(const PeerProcess&) = delete;

  void send(const std::string& line) {
    const std::string text = line + "\n";
    if (write(in_, text.data(), text.size()) != static_cast<ssize_t>(text.size())) {
      throw std::runtime_error("bench peer is not listening");
    }
  }

  std::optional<std::string> readLine(std::chrono::milliseconds timeout) {
    const auto deadline = SteadyClock::now() + timeout;
    for (;;) {
      const auto nl = buffer_.find('\n');
      if (nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - SteadyClock::now());
      if (left.count() <= 0) return std::nullopt;
      pollfd p{out_, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(left.count())) <= 0) return std::nullopt;
      char chunk[4096];
      const ssize_t n = read(out_, chunk, sizeof chunk);
      if (n <= 0) return std::nullopt;
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }

 private:
  pid_t pid_ = -1;
  int in_ = -1;
  int out_ = -1;
  std::string buffer_;
};

struct PeerStat {
  std::uint64_t received = 0;
  double p50 = 0, p99 = 0, max = 0;
};

Message<msg::Image> benchImage(const DdsBenchOptions& o, std::string_view enc, std::uint32_t bpp) {
  Message<msg::Image> image;
  setHeader(image->header_, Clock::now(), "camera_color_optical_frame");
  image->width_ = o.width;
  image->height_ = o.height;
  assignString(image->encoding_, enc);
  image->step_ = o.width * bpp;
  resizeSequence(image->data_, static_cast<std::size_t>(image->step_) * o.height);
  for (std::uint32_t i = 0; i < image->data_._length; ++i) {
    image->data_._buffer[i] = static_cast<std::uint8_t>(i * 31);
  }
  return image;
}

Message<msg::PointCloud2> benchCloud(const DdsBenchOptions& o) {
  OrganizedCloud cloud;
  cloud.width = o.width;
  cloud.height = o.height;
  const std::size_t n = static_cast<std::size_t>(o.width) * o.height;
  cloud.xyz.resize(3 * n);
  cloud.rgb.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float u = static_cast<float>(i % o.width);
    const float v = static_cast<float>(i / o.width);
    cloud.xyz[3 * i + 0] = (u - 320.0f) / 600.0f;
    cloud.xyz[3 * i + 1] = (v - 240.0f) / 600.0f;
    cloud.xyz[3 * i + 2] = 1.0f;
    cloud.rgb[i] = static_cast<std::uint32_t>(i * 2654435761u) & 0x00ffffffu;
  }
  return toPointCloud2(cloud.view(), Clock::now(), "camera_depth_optical_frame");
}

// ---------------------------------------------------------------------------------------------
// Subscriber side

class Recorder {
 public:
  void add(std::uint32_t phase, double latency_ms) {
    std::lock_guard lock(mutex_);
    latencies_[phase].push_back(latency_ms);
  }
  std::map<std::uint32_t, std::vector<double>> take() {
    std::lock_guard lock(mutex_);
    return std::move(latencies_);
  }

 private:
  std::mutex mutex_;
  std::map<std::uint32_t, std::vector<double>> latencies_;
};

template <class T, class PhaseOf>
std::thread consume(Reader<T>& reader, Recorder& recorder, const std::atomic<bool>& stop,
                    PhaseOf phase_of) {
  return std::thread([&reader, &recorder, &stop, phase_of] {
    Message<T> message;
    while (!stop.load()) {
      if (!reader.takeInto(message, kPollPeriod)) continue;
      const auto now = Clock::now();
      const double ms = std::chrono::duration<double, std::milli>(
                            now - toTimePoint(message->header_.stamp_))
                            .count();
      recorder.add(phase_of(*message), ms);
    }
  });
}

/// The latency of `message` as the subscriber holds it, ms.
template <class T>
double latencyMs(const T& message) {
  return std::chrono::duration<double, std::milli>(Clock::now() -
                                                   toTimePoint(message.header_.stamp_))
      .count();
}

/// A reader that records each sample's latency from its listener callback (Cyclone's thread).
template <class T, class PhaseOf>
Reader<T> recordingReader(const Participant& participant, const std::string& topic,
                          const Qos& qos, Recorder& recorder, PhaseOf phase_of) {
  return Reader<T>(participant, topic, qos, [&recorder, phase_of](const T& m, const SampleMeta&) {
    recorder.add(phase_of(m), latencyMs(m));
  });
}

std::uint32_t imagePhase(const msg::Image& m) { return payloadPhase(m.data_._buffer, m.data_._length); }
std::uint32_t cloudPhase(const msg::PointCloud2& m) {
  return payloadPhase(m.data_._buffer, m.data_._length);
}
std::uint32_t requestPhase(const msg::GraspRequest& m) {
  return payloadPhase(m.mask_.data_._buffer, m.mask_.data_._length);
}
std::uint32_t commandPhase(const msg::Command& m) {
  return static_cast<std::uint32_t>(std::strtoul(m.request_id_ ? m.request_id_ : "0", nullptr, 10));
}

/// Returns once "report" (or the end of input) arrives on `in`.
void waitForReportRequest(std::istream& in) {
  std::string line;
  while (std::getline(in, line) && line != "report") {
  }
}

/// Prints the recorders' statistics on `out` (one "stat" line per stream and phase, then "end").
void printStats(Recorder (&recorders)[kStreamCount], std::ostream& out) {
  for (int s = 0; s < kStreamCount; ++s) {
    for (auto& [phase, lat] : recorders[s].take()) {
      std::sort(lat.begin(), lat.end());
      out << "stat " << kStreamNames[s] << ' ' << phase << ' ' << lat.size() << ' '
          << percentile(lat, 0.50) << ' ' << percentile(lat, 0.99) << ' ' << lat.back() << '\n';
    }
  }
  out << "end" << std::endl;
}

int runCallbackPeer(const DdsBenchOptions& options, std::istream& in, std::ostream& out) {
  Participant participant(options.domain);
  const Topics topics;
  const Qos sensor = options.reliable_sensors ? reliableQos(1) : sensorQos();
  Recorder recorders[kStreamCount];
  {
    auto images = recordingReader<msg::Image>(participant, topics.name(kImage), sensor,
                                              recorders[kImage], imagePhase);
    auto clouds = recordingReader<msg::PointCloud2>(participant, topics.name(kCloud), sensor,
                                                    recorders[kCloud], cloudPhase);
    auto requests = recordingReader<msg::GraspRequest>(
        participant, topics.name(kRequest), commandQos(), recorders[kRequest], requestPhase);
    auto commands = recordingReader<msg::Command>(participant, topics.name(kCommand),
                                                  commandQos(), recorders[kCommand], commandPhase);
    out << "ready" << std::endl;
    waitForReportRequest(in);
  }  // the readers are gone: no callback runs any more
  printStats(recorders, out);
  return 0;
}

}  // namespace

int runDdsBenchPeer(const DdsBenchOptions& options, std::istream& in, std::ostream& out) {
  if (options.callbacks) return runCallbackPeer(options, in, out);
  Participant participant(options.domain);
  const Topics topics;
  const Qos sensor = options.reliable_sensors ? reliableQos(1) : sensorQos();
  Reader<msg::Image> images(participant, topics.name(kImage), sensor);
  Reader<msg::PointCloud2> clouds(participant, topics.name(kCloud), sensor);
  Reader<msg::GraspRequest> requests(participant, topics.name(kRequest), commandQos());
  Reader<msg::Command> commands(participant, topics.name(kCommand), commandQos());
  Recorder recorders[kStreamCount];
  std::atomic<bool> stop{false};
  std::vector<std::thread> threads;
  threads.push_back(consume(images, recorders[kImage], stop, imagePhase));
  threads.push_back(consume(clouds, recorders[kCloud], stop, cloudPhase));
  threads.push_back(consume(requests, recorders[kRequest], stop, requestPhase));
  threads.push_back(consume(commands, recorders[kCommand], stop, commandPhase));
  out << "ready" << std::endl;
  waitForReportRequest(in);
  stop = true;
  for (auto& t : threads) t.join();
  printStats(recorders, out);
  return 0;
}

DdsBenchReport runDdsBench(const DdsBenchOptions& options,
                           const std::vector<std::string>& peer_command) {
  DdsBenchReport report;
  report.config = describeDdsConfig();
  Participant participant(options.domain);
  const Topics topics;
  const Qos sensor = options.reliable_sensors ? reliableQos(1) : sensorQos();
  Writer<msg::Image> image_writer(participant, topics.name(kImage), sensor);
  Writer<msg::PointCloud2> cloud_writer(participant, topics.name(kCloud), sensor);
  Writer<msg::GraspRequest> request_writer(participant, topics.name(kRequest), commandQos());
  Writer<msg::Command> command_writer(participant, topics.name(kCommand), commandQos());

  PeerProcess peer(peer_command);
  const auto ready = peer.readLine(std::chrono::duration_cast<std::chrono::milliseconds>(
      kMatchTimeout));
  if (!ready || *ready != "ready") throw std::runtime_error("bench peer did not start");
  if (!image_writer.waitForReaders(1, kMatchTimeout) ||
      !cloud_writer.waitForReaders(1, kMatchTimeout) ||
      !request_writer.waitForReaders(1, kMatchTimeout) ||
      !command_writer.waitForReaders(1, kMatchTimeout)) {
    throw std::runtime_error("bench peer did not match within 30 s (discovery over loopback?)");
  }
  // Discovery of the peer's readers is complete for the writers; give the reverse direction
  // (peer sees writers) the same chance before counting.
  std::this_thread::sleep_for(kDrainTime);

  auto image = benchImage(options, "rgb8", 3);
  auto cloud = benchCloud(options);
  Message<msg::GraspRequest> request;
  assignString(request->request_id_, "bench");
  request->mask_ = msg::Image{};
  {
    auto mask = benchImage(options, "mono8", 1);
    std::swap(request->mask_, *mask);  // the request now owns the mask's buffers
  }
  Message<msg::Command> command;
  command->action_ = pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_;

  auto mark_image = [](msg::Image& m, std::uint32_t phase, std::uint64_t seq) {
    stampPayload(m.data_._buffer, phase, seq);
  };
  auto mark_cloud = [](msg::PointCloud2& m, std::uint32_t phase, std::uint64_t seq) {
    stampPayload(m.data_._buffer, phase, seq);
  };
  auto mark_request = [](msg::GraspRequest& m, std::uint32_t phase, std::uint64_t seq) {
    stampPayload(m.mask_.data_._buffer, phase, seq);
    assignString(m.request_id_, "bench-" + std::to_string(seq));
  };
  auto mark_command = [](msg::Command& m, std::uint32_t phase, std::uint64_t) {
    assignString(m.request_id_, std::to_string(phase));
  };

  // sent[stream][phase]
  std::map<std::uint32_t, std::uint64_t> sent[kStreamCount];
  std::string failure;
  std::mutex failure_mutex;
  auto run = [&](auto& writer, auto& message, double hz, std::chrono::duration<double> d,
                 std::uint32_t phase, auto mark, int stream) {
    return std::thread([&, hz, d, phase, mark, stream] {
      try {
        sent[stream][phase] = publishFor(writer, message, hz, d, phase, mark);
      } catch (const std::exception& e) {
        std::lock_guard lock(failure_mutex);
        failure = std::string(kStreamNames[stream]) + ": " + e.what();
      }
    });
  };
  auto phase_sleep = [] { std::this_thread::sleep_for(kDrainTime); };

  const std::chrono::duration<double> main_duration(options.seconds);
  {
    std::vector<std::thread> threads;
    threads.push_back(run(image_writer, image, options.image_hz, main_duration, 0, mark_image,
                          kImage));
    threads.push_back(run(cloud_writer, cloud, options.cloud_hz, main_duration, 0, mark_cloud,
                          kCloud));
    threads.push_back(run(request_writer, request, options.request_hz, main_duration, 0,
                          mark_request, kRequest));
    threads.push_back(run(command_writer, command, options.command_hz, main_duration, 0,
                          mark_command, kCommand));
    for (auto& t : threads) t.join();
    phase_sleep();
  }
  const std::chrono::duration<double> step_duration(options.ramp_step_seconds);
  for (std::size_t i = 0; i < options.ramp_hz.size() && failure.empty(); ++i) {
    const auto phase = static_cast<std::uint32_t>(i + 1);
    std::vector<std::thread> threads;
    threads.push_back(run(image_writer, image, options.image_hz, step_duration, phase,
                          mark_image, kImage));
    threads.push_back(run(cloud_writer, cloud, options.ramp_hz[i], step_duration, phase,
                          mark_cloud, kCloud));
    for (auto& t : threads) t.join();
    phase_sleep();
  }
  if (!failure.empty()) throw std::runtime_error("bench publisher failed: " + failure);

  peer.send("report");
  std::map<std::pair<std::string, std::uint32_t>, PeerStat> stats;
  for (;;) {
    auto line = peer.readLine(std::chrono::duration_cast<std::chrono::milliseconds>(
        kPeerReplyTimeout));
    if (!line) throw std::runtime_error("bench peer did not report");
    if (*line == "end") break;
    std::istringstream is(*line);
    std::string tag, stream;
    std::uint32_t phase = 0;
    PeerStat s;
    if (is >> tag >> stream >> phase >> s.received >> s.p50 >> s.p99 >> s.max && tag == "stat") {
      stats[{stream, phase}] = s;
    }
  }

  const double hz[kStreamCount] = {options.image_hz, options.cloud_hz, options.request_hz,
                                   options.command_hz};
  const std::size_t bytes[kStreamCount] = {
      image->data_._length, cloud->data_._length, request->mask_.data_._length, 0};
  for (int s = 0; s < kStreamCount; ++s) {
    DdsTopicReport t;
    t.name = topics.name(s);
    const bool keep_all = s == kRequest || s == kCommand;
    t.reliable = keep_all || options.reliable_sensors;
    t.qos = keep_all ? "reliable/keep-all"
                     : (options.reliable_sensors ? "reliable/last-1" : "best-effort/last-1");
    t.target_hz = hz[s];
    t.sample_bytes = bytes[s];
    t.sent = sent[s][0];
    const PeerStat st = stats[{kStreamNames[s], 0}];
    t.received = st.received;
    t.lost = t.sent > t.received ? t.sent - t.received : 0;
    t.delivered_hz = static_cast<double>(t.received) / options.seconds;
    t.p50_ms = st.p50;
    t.p99_ms = st.p99;
    t.max_ms = st.max;
    if (keep_all) report.reliable_lost += t.lost;
    if (s == kImage) report.image_p99_ms = t.p99_ms;
    report.topics.push_back(t);
  }
  bool ramp_unbroken = true;
  for (std::size_t i = 0; i < options.ramp_hz.size(); ++i) {
    const auto phase = static_cast<std::uint32_t>(i + 1);
    DdsRampStep step;
    step.target_hz = options.ramp_hz[i];
    step.sent = sent[kCloud][phase];
    const PeerStat st = stats[{kStreamNames[kCloud], phase}];
    step.received = st.received;
    step.sent_hz = static_cast<double>(step.sent) / options.ramp_step_seconds;
    step.delivered_hz = static_cast<double>(step.received) / options.ramp_step_seconds;
    step.p50_ms = st.p50;
    step.p99_ms = st.p99;
    const double period_ms = 1000.0 / step.target_hz;
    step.sustained = step.sent > 0 &&
                     static_cast<double>(step.received) >=
                         options.sustained_fraction * static_cast<double>(step.sent) &&
                     step.sent_hz >= kWriterKeptPace * step.target_hz && step.p99_ms < period_ms;
    // Conservative: a rate counts only if every lower ramp rate was sustained too, so one
    // lucky quiet moment on a busy machine does not report a rate the link cannot hold.
    if (step.sustained && ramp_unbroken) {
      report.cloud_max_hz = std::max(report.cloud_max_hz, step.target_hz);
    } else {
      ramp_unbroken = false;
    }
    report.ramp.push_back(step);
  }
  return report;
}

}  // namespace pats::comms
