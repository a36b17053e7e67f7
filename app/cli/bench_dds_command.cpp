#include "bench_dds_command.hpp"

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cstdio>
#include <iomanip>
#include <iostream>
#include <limits.h>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "finite_range.hpp"
#include "pats/comms/dds_bench.hpp"
#include "pats/comms/dds_environment.hpp"

namespace pats::cli {
namespace {

constexpr double kMinSeconds = 0.1;
constexpr double kMaxSeconds = 3600.0;
constexpr double kMinHz = 0.1;
constexpr double kMaxHz = 1000.0;

struct BenchDdsArgs {
  bool json = false;
  bool peer = false;
  bool reliable_sensors = false;
  bool callbacks = false;
  double seconds = 20.0;
  double ramp_seconds = 3.0;
  double image_hz = 30.0;
  double cloud_hz = 10.0;
  std::optional<int> domain;
};

std::string selfExecutable() {
  char path[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof path - 1);
  if (n <= 0) throw std::runtime_error("cannot find the running executable (/proc/self/exe)");
  return std::string(path, static_cast<std::size_t>(n));
}

void printText(const comms::DdsBenchReport& r, const comms::DdsBenchOptions& o) {
  std::cout << "bench-dds: two processes over loopback (" << r.config << "), domain "
            << o.domain << ", main phase " << o.seconds << " s, image/cloud "
            << (o.reliable_sensors ? "reliable" : "best effort") << ", subscriber "
            << (o.callbacks ? "listener callbacks" : "wait-set takes") << "\n";
  std::cout << std::left << std::setw(36) << "topic" << std::right << std::setw(19) << "QoS"
            << std::setw(10) << "bytes" << std::setw(8) << "target" << std::setw(9) << "rate"
            << std::setw(7) << "sent" << std::setw(7) << "lost" << std::setw(9) << "p50 ms"
            << std::setw(9) << "p99 ms" << std::setw(9) << "max ms" << "\n";
  std::cout << std::fixed;
  for (const auto& t : r.topics) {
    std::cout << std::left << std::setw(36) << t.name << std::right << std::setw(19)
              << t.qos << std::setw(10) << t.sample_bytes
              << std::setprecision(1) << std::setw(8) << t.target_hz << std::setw(9)
              << t.delivered_hz << std::setw(7) << t.sent << std::setw(7) << t.lost
              << std::setprecision(2) << std::setw(9) << t.p50_ms << std::setw(9) << t.p99_ms
              << std::setw(9) << t.max_ms << "\n";
  }
  std::cout << "cloud ramp (image at " << o.image_hz << " Hz alongside, " << o.ramp_step_seconds
            << " s per step):\n";
  for (const auto& s : r.ramp) {
    std::cout << "  " << std::setprecision(1) << std::setw(5) << s.target_hz << " Hz: sent "
              << std::setw(5) << s.sent_hz << " Hz, delivered " << std::setw(5) << s.delivered_hz
              << " Hz (" << s.received << "/" << s.sent << "), p50 " << std::setprecision(2)
              << s.p50_ms << " ms, p99 " << s.p99_ms << " ms" << (s.sustained ? "  sustained" : "")
              << "\n";
  }
  std::cout << std::setprecision(2) << "image_p99_ms " << r.image_p99_ms << ", reliable_lost "
            << r.reliable_lost << ", cloud_max_hz " << std::setprecision(1) << r.cloud_max_hz
            << "\n";
}

void printJson(const comms::DdsBenchReport& r, const comms::DdsBenchOptions& o) {
  nlohmann::json j;
  j["config"] = r.config;
  j["domain"] = o.domain;
  j["seconds"] = o.seconds;
  j["reliable_sensors"] = o.reliable_sensors;
  j["callbacks"] = o.callbacks;
  j["image_p99_ms"] = r.image_p99_ms;
  j["reliable_lost"] = r.reliable_lost;
  j["cloud_max_hz"] = r.cloud_max_hz;
  for (const auto& t : r.topics) {
    j["topics"].push_back({{"name", t.name},
                           {"reliable", t.reliable},
                           {"qos", t.qos},
                           {"sample_bytes", t.sample_bytes},
                           {"target_hz", t.target_hz},
                           {"delivered_hz", t.delivered_hz},
                           {"sent", t.sent},
                           {"received", t.received},
                           {"lost", t.lost},
                           {"p50_ms", t.p50_ms},
                           {"p99_ms", t.p99_ms},
                           {"max_ms", t.max_ms}});
  }
  for (const auto& s : r.ramp) {
    j["cloud_ramp"].push_back({{"target_hz", s.target_hz},
                               {"sent_hz", s.sent_hz},
                               {"delivered_hz", s.delivered_hz},
                               {"sent", s.sent},
                               {"received", s.received},
                               {"p50_ms", s.p50_ms},
                               {"p99_ms", s.p99_ms},
                               {"sustained", s.sustained}});
  }
  std::cout << j.dump(2) << "\n";
}

void run(const BenchDdsArgs& args) {
  comms::useLoopbackConfigUnlessUserSet();
  comms::DdsBenchOptions options;
  options.domain = comms::resolveDomainId(args.domain);
  if (args.seconds <= 0 || args.ramp_seconds <= 0) {
    throw std::invalid_argument("--seconds and --ramp-seconds must be positive");
  }
  options.seconds = args.seconds;
  options.reliable_sensors = args.reliable_sensors;
  options.callbacks = args.callbacks;
  if (args.image_hz < 0 || args.cloud_hz < 0) throw std::invalid_argument("rates must be >= 0");
  options.image_hz = args.image_hz;
  options.cloud_hz = args.cloud_hz;
  options.ramp_step_seconds = args.ramp_seconds;
  if (args.peer) {
    const int rc = comms::runDdsBenchPeer(options, std::cin, std::cout);
    if (rc != 0) throw std::runtime_error("bench peer failed");
    return;
  }
  std::vector<std::string> peer{selfExecutable(), "bench-dds", "--peer", "--domain",
                                std::to_string(options.domain)};
  if (options.reliable_sensors) peer.emplace_back("--reliable-sensors");
  if (options.callbacks) peer.emplace_back("--callbacks");
  const comms::DdsBenchReport report = comms::runDdsBench(options, peer);
  if (args.json) {
    printJson(report, options);
  } else {
    printText(report, options);
  }
}

}  // namespace

void addBenchDdsCommand(CLI::App& app) {
  auto args = std::make_shared<BenchDdsArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bench-dds",
      "Two-process DDS benchmark over loopback: 640x480 rgb8 at 30 Hz, organized cloud at 10 Hz, "
      "reliable requests/commands; then a cloud-rate ramp");
  cmd->add_flag("--json", args->json, "Print the results as JSON");
  cmd->add_option("--seconds", args->seconds, "Duration of the main phase (s)")
      ->capture_default_str()
      ->check(finiteRange(kMinSeconds, kMaxSeconds));
  cmd->add_option("--ramp-seconds", args->ramp_seconds, "Duration of each cloud-ramp step (s)")
      ->capture_default_str()
      ->check(finiteRange(kMinSeconds, kMaxSeconds));
  cmd->add_option("--image-hz", args->image_hz, "Image rate in the main phase and the ramp (Hz)")
      ->capture_default_str()
      ->check(finiteRange(kMinHz, kMaxHz));
  cmd->add_option("--cloud-hz", args->cloud_hz, "Cloud rate in the main phase (Hz)")
      ->capture_default_str()
      ->check(finiteRange(kMinHz, kMaxHz));
  cmd->add_flag("--reliable-sensors", args->reliable_sensors,
                "Send image and cloud reliable (keep last 1) instead of best effort");
  cmd->add_flag("--callbacks", args->callbacks,
                "The subscriber takes samples in listener callbacks on Cyclone's receive thread "
                "(as the operator station does) instead of wait-set takes on its own threads");
  cmd->add_option("--domain", args->domain, "DDS domain id (default: ROS_DOMAIN_ID, else 0)");
  cmd->add_flag("--peer", args->peer, "Run as the subscribing peer process (internal)")
      ->group("");
  cmd->callback([args] { run(*args); });
}

}  // namespace pats::cli
