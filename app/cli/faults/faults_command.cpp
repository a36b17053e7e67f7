#include "faults_command.hpp"

#include <unistd.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "fault_scenarios.hpp"
#include "fault_station.hpp"
#include "file_io.hpp"
#include "finite_range.hpp"
#include "program_path.hpp"

namespace pats::cli {
namespace {

namespace fs = std::filesystem;
constexpr int kFirstDomain = 170;  // private fault domains 170..189, away from the trial's and the tests'
constexpr int kDomains = 20;

struct FaultsArgs {
  std::vector<std::string> scenarios;
  bool json = false;
  std::string out = "pats-faults";
  std::string scene = "tabletop";
  std::string object = "cup";
  int domain = -1;
  int burst = 2000;
  int stops = 100;
  std::string sim_exe;
  std::string executor_exe;
  bool quiet = false;
};

nlohmann::json toJson(const faults::FaultResult& r) {
  nlohmann::json j;
  j["scenario"] = r.scenario;
  j["passed"] = r.passed;
  j["reason"] = r.reason;
  j["figures"] = r.figures;
  j["notes"] = r.notes;
  return j;
}

std::string describe(const faults::FaultResult& r) {
  std::string line = r.scenario + ": " + (r.passed ? "PASS" : "FAIL");
  for (const auto& [key, value] : r.figures) {
    char text[96];
    std::snprintf(text, sizeof text, "  %s %.3f", key.c_str(), value);
    line += text;
  }
  if (!r.reason.empty()) line += "  (" + r.reason + ")";
  return line;
}

int runFaults(const FaultsArgs& a) {
  faults::FaultsOptions options;
  options.out = a.out;
  options.sim_exe = program(a.sim_exe, "pats-sim");
  options.executor_exe = program(a.executor_exe, "pats-executor");
  options.pats_exe = fs::read_symlink("/proc/self/exe");
  options.domain = a.domain >= 0 ? a.domain : kFirstDomain + static_cast<int>(getpid() % kDomains);
  options.scene = a.scene;
  options.object = a.object;
  options.burst = a.burst;
  options.stops = a.stops;
  if (!a.quiet) {
    options.progress = [](const std::string& line) {
      std::fprintf(stderr, "pats faults: %s\n", line.c_str());
      std::fflush(stderr);
    };
  }
  fs::create_directories(options.out);
  const std::vector<std::string> names = a.scenarios.empty() ? faults::faultScenarios() : a.scenarios;
  nlohmann::json all = nlohmann::json::array();
  bool passed = true;
  std::string text;
  for (const auto& name : names) {
    const faults::FaultResult r = faults::runFaultScenario(name, options);
    passed = passed && r.passed;
    all.push_back(toJson(r));
    text += describe(r) + "\n";
  }
  nlohmann::json report;
  report["scenarios"] = all;
  report["passed"] = passed;
  writeFile(options.out / "faults.json", report.dump(2) + "\n");
  if (a.json) {
    std::cout << report.dump() << "\n";
  } else {
    std::cout << text << "Logs, joint logs and truth files in " << options.out.string() << "\n";
  }
  return passed ? 0 : 1;
}

}  // namespace

void addFaultsCommands(CLI::App& app) {
  auto args = std::make_shared<FaultsArgs>();
  CLI::App* cmd = app.add_subcommand(
      "faults",
      "the fail-safe scenarios on the simulated robot: each starts pats-sim and pats-executor on a private "
      "loopback domain, injects one fault into a real process (kill -9 of the executor or the station, "
      "SIGSTOP of the station, a flood of requests, an executor restart while holding, a restarted station, "
      "a second station) and judges from the simulator's joint log and truth when the arm came to rest and what the hand holds");
  cmd->add_option("--scenario", args->scenarios,
                  "only these (executor-kill, station-kill, station-freeze, burst, restart-holding, "
                  "restarted-station, two-stations)")
      ->delimiter(',')
      ->check(CLI::IsMember(faults::faultScenarios()));
  cmd->add_flag("--json", args->json, "print {\"scenarios\": [{scenario, passed, reason, figures, notes}], \"passed\"}");
  cmd->add_option("--out", args->out, "folder for faults.json and each scenario's logs")->capture_default_str();
  cmd->add_option("--scene", args->scene, "simulated scene")->capture_default_str();
  cmd->add_option("--object", args->object, "the object the station picks")->capture_default_str();
  cmd->add_option("--domain", args->domain, "DDS domain id (default: one of 170-189 by process id)")
      ->check(CLI::Range(0, 232));
  cmd->add_option("--burst", args->burst, "requests of the burst scenario")->capture_default_str()->check(CLI::Range(1, 100000));
  cmd->add_option("--stops", args->stops, "STOPs timed in the burst scenario")->capture_default_str()->check(CLI::Range(1, 10000));
  cmd->add_option("--sim-exe", args->sim_exe, "pats-sim to run (default: next to pats, or on PATH)");
  cmd->add_option("--executor-exe", args->executor_exe, "pats-executor to run (default: next to pats, or on PATH)");
  cmd->add_flag("--quiet", args->quiet, "no progress lines on stderr");
  cmd->callback([args] {
    int rc = 0;
    try {
      rc = runFaults(*args);
    } catch (const std::exception& e) {
      std::cerr << "pats faults: " << e.what() << "\n";
      rc = 2;
    }
    if (rc != 0) throw CLI::RuntimeError(rc);
  });

  auto station = std::make_shared<faults::FaultStationArgs>();
  CLI::App* st = app.add_subcommand(
      "fault-station",
      "a scripted operator station (its real DDS link and heartbeat) for `pats faults`: picks an object "
      "named in pats-sim's truth file, confirms, optionally places it; one line per step on stdout");
  st->add_option("--domain", station->domain, "DDS domain id")->required()->check(CLI::Range(0, 232));
  st->add_option("--truth", station->truth, "pats-sim's --truth-json file")->required();
  st->add_option("--pick", station->pick, "the object to pick");
  st->add_flag("--place", station->place, "place what the hand holds on the table's first free spot");
  st->add_flag("!--no-confirm", station->confirm, "stop after the first proposal and keep beating");
  st->add_option("--first-request", station->firstRequest, "the id of its first request")->capture_default_str();
  st->add_option("--timeout", station->timeoutS, "s for each answer and each motion")
      ->capture_default_str()
      ->check(finiteRange(1.0, 3600.0));
  st->callback([station] {
    const int rc = faults::runFaultStation(*station);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace pats::cli
