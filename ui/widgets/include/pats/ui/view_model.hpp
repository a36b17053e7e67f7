#pragma once
/// \file
/// \brief Plain values the widgets show, filled by the application from its transport (the ui
/// layer includes no comms header). Copyable; no threading of their own — hand them to the
/// widgets on the GUI thread.

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "pats/session/snapshot.hpp"

namespace pats::ui {

/// One colour frame of the robot camera.
struct LiveFrame {
  session::TimeNs stamp = 0;  ///< header stamp (robot clock, ns)
  std::string frameId;        ///< camera frame name
  /// CV_8UC3, BGR. Shared, not copied: the producer must not write into it afterwards.
  cv::Mat image;
};

/// Health of one inbound topic as the status strip shows it.
struct TopicHealthView {
  std::string name;         ///< short label ("camera", "cloud", "joints", "status")
  double rateHz = 0;        ///< recent receive rate
  double ageSeconds = -1;   ///< since the last sample; < 0: never received
  bool stale = true;        ///< too old to trust: drawn greyed out
};

/// A child process of the embedded default (pats-sim, pats-executor) that is not running.
struct ChildProblem {
  std::string name;     ///< program name
  std::string message;  ///< "exited with code 3", "crashed (signal 11)"
};

/// Everything the status strip shows about the link.
struct LinkHealth {
  bool executorAlive = false;             ///< the executor's status writer is alive
  bool everConnected = false;             ///< it was alive once: "reconnecting" rather than "connecting"
  std::optional<double> roundTripMs;      ///< last command round trip
  bool simulatedRobot = false;            ///< the embedded simulator, not a real robot
  std::vector<TopicHealthView> topics;
  std::vector<ChildProblem> children;     ///< empty while every child runs
};

}  // namespace pats::ui
