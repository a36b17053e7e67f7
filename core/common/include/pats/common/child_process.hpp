#pragma once
/// \file
/// \brief One run of a child program (POSIX fork + exec, no Qt): the embedded default's
/// pats-sim and pats-executor (app/operator), `pats trial`'s (app/cli/trial), and the
/// cross-process tests' peers. Target pats::process.
///
/// What the child gets:
/// - `argv[0]` is the program's path (no PATH search); this process's environment.
/// - No file descriptor of ours but 0, 1 and 2: every other one is closed at its exec (Cyclone
///   DDS does not open its sockets close-on-exec; a child would keep this process's DDS sockets
///   bound, alive after we exit).
/// - stdout: ours (ChildOutput::kInherit), or a pipe read on this object's reader thread
///   (kCapture): line by line for readLine / waitForLine, each line also appended to the log
///   file when there is one. stderr: ours, or appended to the log file when there is one.
/// - Its nice value: the starting thread's plus `nice_increment` (at most 19), set in the forked
///   child before exec, so every thread it makes inherits it (Linux nice values are per thread).
/// - An empty signal mask and SIGPIPE at its default (handlers are reset by exec anyway).
/// - With `die_with_parent` (the default): SIGTERM when the thread that started it ends — a
///   killed station or trial takes its simulator and executor with it (Linux PR_SET_PDEATHSIG;
///   it fires when the starting *thread* exits, so start a child from a thread that outlives it,
///   as the one-owner-thread rule below already asks). A parent that died between the fork and
///   that setting is noticed in the child, which then exits before exec.
///
/// Ownership: the object owns the child (one run: a restart is a new object). Its destructor
/// ends the child as terminate(stop_grace) does, reaps it and joins the reader thread; nothing
/// outlives it. A grandchild that keeps the stdout pipe open does not hold the destructor up.
///
/// Threading: every member is called from one owner thread (the class is not thread-safe); the
/// reader thread only fills the line queue and the log, under the object's mutex.
///
/// Signals: none are installed. The child's end is found by polling waitpid(WNOHANG) in
/// running / wait / terminate; SIGCHLD must not be set to SIG_IGN in this process (the kernel
/// would reap the child and its exit status would be lost: it then reads as code −1).
/// terminate sends SIGTERM, waits up to a grace period, then SIGKILL; signal() sends any signal
/// but only while the child has not been reaped (never to a recycled pid).

#include <sys/types.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace pats::common {

/// \brief The child could not be started (no program, log not writable, exec failed); the
/// message is one line naming the program and the reason.
class ChildProcessError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// \brief Where the child's stdout goes.
enum class ChildOutput {
  kInherit,  ///< ours (a terminal, our log): readLine / waitForLine see nothing
  kCapture,  ///< a pipe read line by line by this object
};

/// \brief How a child is started and stopped.
struct ChildOptions {
  std::string name;               ///< labels messages ("pats-sim"); argv[0] when empty
  std::vector<std::string> argv;  ///< argv[0]: the program's path
  ChildOutput output = ChildOutput::kCapture;
  /// Empty: none. Otherwise opened for appending: the child's stderr, and with kCapture each
  /// stdout line as it is read. \throws ChildProcessError at the start when it cannot be opened.
  std::filesystem::path log;
  int nice_increment = 0;  ///< 0..19 (clamped) added to our nice value in the child
  /// What the destructor gives SIGTERM before SIGKILL; zero: SIGKILL at once.
  std::chrono::milliseconds stop_grace{5000};
  /// SIGTERM to the child when the starting thread ends (see the file comment).
  bool die_with_parent = true;
};

/// \brief How the child ended.
struct ChildExit {
  int code = -1;   ///< its exit code (0..255); −1 when a signal ended it (or it was not ours to reap)
  int signal = 0;  ///< the signal that ended it; 0 when it exited
  /// \brief "exited with code 3", "crashed (signal 11)".
  std::string describe() const;
};

class ChildProcess {
 public:
  /// \brief Starts the child. \throws ChildProcessError.
  explicit ChildProcess(ChildOptions options);
  /// \brief The tests' form: stdout captured, stderr ours, no log, SIGKILL at once on destruction.
  explicit ChildProcess(std::vector<std::string> argv);
  /// \brief A supervised program's form: stdout captured and copied to `log`, stderr appended
  /// to `log`, SIGTERM and up to 5 s before SIGKILL on destruction.
  ChildProcess(std::string name, std::vector<std::string> argv, const std::filesystem::path& log);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  const std::string& name() const { return options_.name; }
  /// \brief The child's process id as started (it stays the same after the child ended; use
  /// signal() rather than kill(pid()) once it may have been reaped).
  pid_t pid() const { return pid_; }

  /// \brief The next stdout line (without its '\n'; a last line without one comes at the end of
  /// the output), or nullopt when `timeout` passes or the output ended first. kInherit: nullopt.
  std::optional<std::string> readLine(std::chrono::milliseconds timeout);
  /// \brief The next stdout line for which `match` holds (earlier lines are consumed), or
  /// nullopt when `timeout` passes or the output ends first.
  std::optional<std::string> waitForLine(const std::function<bool(const std::string&)>& match,
                                         std::chrono::milliseconds timeout);
  /// \brief waitForLine of the line equal to `expected`: whether it came in time.
  bool waitForLine(const std::string& expected, std::chrono::milliseconds timeout);

  /// \brief True while the child has not ended (reaps it when it has).
  bool running();
  /// \brief Sends signal `number`; false (and nothing sent) when the child has ended.
  bool signal(int number);
  /// \brief Waits up to `timeout` for the child to end. Its exit code; −1 when a signal ended it
  /// or it still runs.
  int wait(std::chrono::milliseconds timeout);
  /// \brief SIGTERM, up to `grace` for the child to end, then SIGKILL (at once for a zero grace);
  /// returns when it is reaped. Its exit code, −1 when a signal ended it. Nothing when it ended.
  int terminate(std::chrono::milliseconds grace);
  /// \brief SIGKILL and reap (nothing when it ended).
  void killNow();
  /// \brief Its exit code once it ended (−1: a signal ended it); nullopt while it runs.
  std::optional<int> exitStatus() const;
  /// \brief How it ended; nullopt while it runs.
  const std::optional<ChildExit>& ended() const { return exit_; }

 private:
  void start();
  void readLoop();
  void recordExit(int status);

  ChildOptions options_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  std::optional<ChildExit> exit_;
  int out_ = -1;                 ///< read end of the stdout pipe (kCapture)
  int wake_[2] = {-1, -1};       ///< the destructor stops the reader through it
  std::FILE* log_ = nullptr;
  std::mutex mutex_;             ///< guards lines_, closed_ and writes to log_
  std::condition_variable changed_;
  std::deque<std::string> lines_;
  bool closed_ = false;          ///< the reader reached the end of the output
  std::thread reader_;
};

}  // namespace pats::common
