#pragma once
/// \file
/// \brief `pats fault-station`: a scripted operator station in a process of its own, so that
/// `pats faults` can kill or freeze a station the way a crashed or hung one would be. It is the
/// station's real transport (comms::DdsRobotLink: its random station id, its requests,
/// commands and heartbeat) driven by a fixed script instead of taps: pick the named object
/// (its mask and tap point from pats-sim's truth file), confirm, optionally place it on the
/// table's first free spot. It beats at 20 Hz from its main thread's loop, as the GUI does
/// from its event loop, so SIGSTOP silences it.
///
/// It prints one line per step on stdout (flushed): `station <hex> ready`, `grasp <id>
/// proposed` / `rejected: …`, `confirmed: the robot picks`, `holding`, `place <id> proposed`,
/// `confirmed: the robot places`, `placed`, `failed: …`; exit 0 when the script ran, 1 when the
/// robot refused or failed it, 2 for bad arguments or a broken link.

#include <cstdint>
#include <string>

namespace pats::cli::faults {

struct FaultStationArgs {
  int domain = 0;
  std::string truth;          ///< pats-sim's --truth-json file (read once, at start)
  std::string pick;           ///< the object to pick (empty: none)
  bool place = false;         ///< then place what the hand holds on the first free spot
  bool confirm = true;        ///< false: stop after the first proposal (print it and wait)
  std::uint64_t firstRequest = 1;  ///< the request id of its first request
  double timeoutS = 120.0;    ///< for each answer and each motion
};

/// \brief Runs the script. \returns the exit code.
int runFaultStation(const FaultStationArgs& args);

}  // namespace pats::cli::faults
