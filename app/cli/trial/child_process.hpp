#pragma once
/// \file
/// \brief A supervised child program of `pats trial` (pats-sim, pats-executor): started with
/// posix_spawn, its stdout read line by line on a thread of its own (each line kept for
/// waitForLine and copied to a log file), its stderr appended to the same log file; terminated
/// (SIGTERM, then SIGKILL after a grace period) and reaped on destruction.
///
/// Threading: every member may be called from one owner thread; the reader thread only fills
/// the line queue under its mutex.

#include <sys/types.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace pats::cli::trial {

class ChildProcess {
 public:
  /// Starts `argv` (argv[0]: path of the program) with this process's environment.
  /// \throws std::runtime_error if the log cannot be opened or the program cannot be started.
  ChildProcess(std::string name, std::vector<std::string> argv, const std::filesystem::path& log);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  const std::string& name() const { return name_; }
  /// The next stdout line for which `match` holds (earlier lines are consumed), or nullopt when
  /// `timeout` passes or the program closes its stdout first.
  std::optional<std::string> waitForLine(const std::function<bool(const std::string&)>& match,
                                         std::chrono::milliseconds timeout);
  /// Sends `signal`; false when the program is no longer running.
  bool signal(int signal);
  /// True while the program has not exited (reaps it when it has).
  bool running();
  /// SIGTERM, up to `grace` for it to exit, then SIGKILL. Returns the exit status (−1 when
  /// killed by a signal or already reaped).
  int terminate(std::chrono::milliseconds grace);
  /// The exit status once the program ended on its own (nullopt while running).
  std::optional<int> exitStatus() const { return exit_status_; }

 private:
  void readLoop();

  std::string name_;
  pid_t pid_ = -1;
  int out_ = -1;
  std::FILE* log_ = nullptr;
  std::mutex mutex_;  ///< guards lines_, closed_ and writes to log_
  std::condition_variable changed_;
  std::deque<std::string> lines_;
  bool closed_ = false;
  std::optional<int> exit_status_;
  std::thread reader_;
};

}  // namespace pats::cli::trial
