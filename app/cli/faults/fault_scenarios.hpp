#pragma once
/// \file
/// \brief `pats faults`: the fail-safe scenarios of docs/interfaces.md (§5, §6) on the simulated
/// robot. Each scenario starts its own pats-sim (with `--joint-log` and `--truth-json`) and
/// pats-executor on a private loopback domain, drives a station (`pats fault-station` as a
/// child, or this process's own DdsRobotLink), injects one fault into a real process (SIGKILL,
/// SIGSTOP, a flood of requests, a restart) and judges what the robot did from the simulator's
/// own records: the joint log (when the arm came to rest: the last physics step at which any
/// joint was more than 1 mrad from its final position) and the truth file (what the hand holds).
///
/// Scenarios: executor-kill, station-kill, station-freeze, burst, restart-holding,
/// restarted-station, two-stations.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace pats::cli::faults {

struct FaultsOptions {
  std::filesystem::path out;  ///< logs, joint logs and truth files, one folder per scenario
  std::filesystem::path sim_exe;
  std::filesystem::path executor_exe;
  std::filesystem::path pats_exe;  ///< this program (for `pats fault-station`)
  int domain = 0;                  ///< private DDS domain
  std::string scene = "tabletop";
  std::string object = "cup";      ///< the object the station picks
  double rest_limit_s = 1.0;       ///< verdict: at rest within this after the fault
  int burst = 2000;                ///< requests of the burst scenario
  int stops = 100;                 ///< STOPs timed in the burst scenario
  std::function<void(const std::string&)> progress;
};

/// \brief What one scenario measured and its verdict.
struct FaultResult {
  std::string scenario;
  bool passed = false;
  std::string reason;                     ///< why it failed (empty when it passed)
  std::map<std::string, double> figures;  ///< e.g. "rest_after_fault_s", "stop_ack_p99_ms"
  std::map<std::string, std::string> notes;
};

/// \brief The scenario names, in the order `pats faults` runs them.
const std::vector<std::string>& faultScenarios();

/// \brief Runs one scenario. \throws std::invalid_argument for an unknown name; a program that
/// cannot be started gives a failed result with the reason, not an exception.
FaultResult runFaultScenario(const std::string& name, const FaultsOptions& options);

}  // namespace pats::cli::faults
