#pragma once
/// \file
/// \brief The simulator's joint log: every physics step's time (simulated and wall), the arm's
/// servo setpoint and its measured position, as CSV (`pats-sim --joint-log FILE`). Fault tests
/// read it to find when the arm came to rest after a fault, on the robot's own record rather
/// than on what any program reported.
///
/// Format: a header line `sim_time_s,wall_time_s,cmd_<joint>…,pos_<joint>…`, then one line a
/// step; wall time is seconds since the Unix epoch (CLOCK_REALTIME, so it compares with a fault
/// injected by another process), positions in rad.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pats/sim/simulator.hpp"

namespace pats::sim {

/// \brief Appends steps to a joint log. Not thread-safe: one stepping thread records.
/// The file is flushed at least every `kFlushPeriodS` of wall time, so a reader sees the steps
/// of a running simulator with at most that delay.
class JointLogWriter {
 public:
  static constexpr double kFlushPeriodS = 0.05;

  /// \brief Creates (truncates) `path` and writes the header. \throws SimError when it cannot.
  JointLogWriter(const std::filesystem::path& path, const std::vector<std::string>& joint_names);
  ~JointLogWriter();
  JointLogWriter(const JointLogWriter&) = delete;
  JointLogWriter& operator=(const JointLogWriter&) = delete;

  /// \brief One step, stamped with `wall_time_s`. A write error is remembered, not thrown (the
  /// physics thread must go on): see failed().
  void record(const StepSample& sample, double wall_time_s);
  /// \brief Whether a write failed (disk full, …); the log is incomplete from then on.
  bool failed() const { return failed_; }

 private:
  std::FILE* file_ = nullptr;
  double last_flush_wall_s_ = 0.0;
  bool failed_ = false;
};

/// \brief One line of a joint log.
struct JointLogRow {
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  std::vector<double> commanded;  ///< rad, one per joint
  std::vector<double> measured;   ///< rad, one per joint
};

/// \brief A joint log read back.
struct JointLog {
  std::vector<std::string> joint_names;
  std::vector<JointLogRow> rows;
  bool truncated_last_line = false;  ///< a last line without its newline was skipped
};

/// \brief Reads a joint log. A last line without a newline (a writer still running or killed)
/// is skipped and reported in `truncated_last_line`. \throws SimError naming the file and line
/// for anything else that is not the format above.
JointLog readJointLog(const std::filesystem::path& path);

/// \brief The wall time of the last row at which any joint's measured position differs by more
/// than `tolerance_rad` from its position in the log's last row: when the arm came to rest (for
/// good). The first row's time when it never moved; nullopt for an empty log.
std::optional<double> lastMotionWallTime(const JointLog& log, double tolerance_rad = 1e-3);

}  // namespace pats::sim
