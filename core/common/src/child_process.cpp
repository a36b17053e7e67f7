#include "pats/common/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#ifndef CLOSE_RANGE_CLOEXEC
#define CLOSE_RANGE_CLOEXEC (1U << 2)  // linux/close_range.h, for a C library without it
#endif

extern char** environ;

namespace pats::common {
namespace {

constexpr auto kReapPoll = std::chrono::milliseconds(10);
constexpr auto kSupervisedStopGrace = std::chrono::milliseconds(5000);
constexpr std::size_t kChunk = 4096;
constexpr int kLowestPriority = 19;  // the largest nice value
constexpr int kExecFailed = 127;     // the shell's "command not found"
constexpr int kParentGone = 128 + SIGTERM;  // as if the death signal had come
// Where close_range is missing: descriptors up to this are marked close-on-exec one by one.
constexpr long kMaxDescriptorSweep = 65536;

// What the forked child needs, prepared before the fork: between fork and exec it may only make
// async-signal-safe calls (no allocation: another thread may hold the allocator's lock).
struct ExecPlan {
  const char* path = nullptr;
  char* const* argv = nullptr;
  int stdout_fd = -1;  // dup'ed onto 1 when >= 0
  int stderr_fd = -1;  // dup'ed onto 2 when >= 0
  int report_fd = -1;  // close-on-exec: gets errno when the exec fails
  int nice_increment = 0;
  long descriptor_limit = 0;
  pid_t parent = 0;  // > 0: die with this parent (PR_SET_PDEATHSIG)
};

[[noreturn]] void failInChild(int report_fd) {
  const int error = errno;
  [[maybe_unused]] const ssize_t n = ::write(report_fd, &error, sizeof error);
  ::_exit(kExecFailed);
}

[[noreturn]] void execChild(const ExecPlan& plan) {
  if (plan.parent > 0) {
    if (::prctl(PR_SET_PDEATHSIG, SIGTERM) != 0) failInChild(plan.report_fd);
    // The parent may have died before the setting took effect: then we were already re-parented.
    if (::getppid() != plan.parent) ::_exit(kParentGone);
  }
  if (plan.stdout_fd >= 0 && ::dup2(plan.stdout_fd, STDOUT_FILENO) < 0) failInChild(plan.report_fd);
  if (plan.stderr_fd >= 0 && ::dup2(plan.stderr_fd, STDERR_FILENO) < 0) failInChild(plan.report_fd);
  // Every descriptor above stderr closes at the exec (the report pipe stays open until then).
  if (::close_range(STDERR_FILENO + 1, ~0U, CLOSE_RANGE_CLOEXEC) != 0) {
    for (int fd = STDERR_FILENO + 1; fd < plan.descriptor_limit; ++fd) ::fcntl(fd, F_SETFD, FD_CLOEXEC);
  }
  if (plan.nice_increment > 0) {
    errno = 0;
    const int current = ::getpriority(PRIO_PROCESS, 0);
    if (errno == 0) {
      ::setpriority(PRIO_PROCESS, 0, std::min(current + plan.nice_increment, kLowestPriority));
    }
  }
  sigset_t none;
  ::sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  ::signal(SIGPIPE, SIG_DFL);
  ::execve(plan.path, plan.argv, environ);
  failInChild(plan.report_fd);
}

void closeIfOpen(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

}  // namespace

std::string ChildExit::describe() const {
  if (signal != 0) return "crashed (signal " + std::to_string(signal) + ")";
  return "exited with code " + std::to_string(code);
}

ChildProcess::ChildProcess(ChildOptions options) : options_(std::move(options)) { start(); }

ChildProcess::ChildProcess(std::vector<std::string> argv) {
  options_.argv = std::move(argv);
  options_.stop_grace = std::chrono::milliseconds(0);
  start();
}

ChildProcess::ChildProcess(std::string name, std::vector<std::string> argv,
                           const std::filesystem::path& log) {
  options_.name = std::move(name);
  options_.argv = std::move(argv);
  options_.log = log;
  options_.stop_grace = kSupervisedStopGrace;
  start();
}

void ChildProcess::start() {
  if (options_.argv.empty() || options_.argv.front().empty()) {
    throw ChildProcessError((options_.name.empty() ? "child" : options_.name) +
                            ": no program given");
  }
  if (options_.name.empty()) options_.name = options_.argv.front();
  const std::string& program = options_.argv.front();
  // Every descriptor of ours is opened close-on-exec, so no other child inherits it.
  if (!options_.log.empty()) {
    log_ = std::fopen(options_.log.c_str(), "ae");
    if (log_ == nullptr) {
      throw ChildProcessError(options_.name + ": cannot open log " + options_.log.string() + ": " +
                              std::strerror(errno));
    }
  }
  int out[2] = {-1, -1};
  int report[2] = {-1, -1};
  const auto cleanUp = [&] {
    closeIfOpen(out[0]);
    closeIfOpen(out[1]);
    closeIfOpen(report[0]);
    closeIfOpen(report[1]);
    closeIfOpen(wake_[0]);
    closeIfOpen(wake_[1]);
    if (log_ != nullptr) std::fclose(log_);
    log_ = nullptr;
  };
  const bool capture = options_.output == ChildOutput::kCapture;
  if ((capture && (::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(wake_, O_CLOEXEC) != 0)) ||
      ::pipe2(report, O_CLOEXEC) != 0) {
    const int error = errno;
    cleanUp();
    throw ChildProcessError(options_.name + ": pipe failed: " + std::strerror(error));
  }
  std::vector<char*> args;
  for (auto& a : options_.argv) args.push_back(a.data());
  args.push_back(nullptr);
  ExecPlan plan;
  plan.path = program.c_str();
  plan.argv = args.data();
  plan.stdout_fd = out[1];
  plan.stderr_fd = log_ != nullptr ? ::fileno(log_) : -1;
  plan.report_fd = report[1];
  plan.nice_increment = std::clamp(options_.nice_increment, 0, kLowestPriority);
  const long limit = ::sysconf(_SC_OPEN_MAX);
  plan.descriptor_limit = limit > 0 && limit < kMaxDescriptorSweep ? limit : kMaxDescriptorSweep;
  plan.parent = options_.die_with_parent ? ::getpid() : 0;

  pid_ = ::fork();
  if (pid_ == 0) execChild(plan);
  if (pid_ < 0) {
    const int error = errno;
    cleanUp();
    throw ChildProcessError(options_.name + ": fork failed: " + std::strerror(error));
  }
  closeIfOpen(out[1]);
  closeIfOpen(report[1]);
  // The report pipe closes at a successful exec (0 bytes) or carries the exec's errno.
  int error = 0;
  ssize_t n = 0;
  do {
    n = ::read(report[0], &error, sizeof error);
  } while (n < 0 && errno == EINTR);
  closeIfOpen(report[0]);
  if (n == static_cast<ssize_t>(sizeof error)) {
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
    cleanUp();
    throw ChildProcessError("cannot start " + program + ": " + std::strerror(error));
  }
  if (capture) {
    out_ = out[0];
    reader_ = std::thread([this] { readLoop(); });
  }
}

ChildProcess::~ChildProcess() {
  terminate(options_.stop_grace);
  if (reader_.joinable()) {
    // The child is gone: what it wrote is in the pipe. The reader takes that and stops, even
    // when a grandchild still holds the pipe open.
    const char stop = 1;
    [[maybe_unused]] const ssize_t n = ::write(wake_[1], &stop, 1);
    reader_.join();
  }
  closeIfOpen(out_);
  closeIfOpen(wake_[0]);
  closeIfOpen(wake_[1]);
  if (log_ != nullptr) std::fclose(log_);
}

void ChildProcess::readLoop() {
  std::string buffer;
  char chunk[kChunk];
  bool stopping = false;
  while (true) {
    pollfd fds[2] = {{out_, POLLIN, 0}, {wake_[0], POLLIN, 0}};
    // Once told to stop: only what is already in the pipe.
    const int ready = ::poll(fds, stopping ? 1 : 2, stopping ? 0 : -1);
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) break;
    if (!stopping && (fds[1].revents & POLLIN) != 0) {
      stopping = true;
      continue;
    }
    if ((fds[0].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
    const ssize_t n = ::read(out_, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    buffer.append(chunk, static_cast<std::size_t>(n));
    std::size_t nl = 0;
    while ((nl = buffer.find('\n')) != std::string::npos) {
      std::string line = buffer.substr(0, nl);
      buffer.erase(0, nl + 1);
      std::lock_guard<std::mutex> lock(mutex_);
      if (log_ != nullptr) {
        std::fprintf(log_, "%s\n", line.c_str());
        std::fflush(log_);
      }
      lines_.push_back(std::move(line));
      changed_.notify_all();
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!buffer.empty()) {  // a last line without '\n'
    if (log_ != nullptr) {
      std::fprintf(log_, "%s\n", buffer.c_str());
      std::fflush(log_);
    }
    lines_.push_back(std::move(buffer));
  }
  closed_ = true;
  changed_.notify_all();
}

std::optional<std::string> ChildProcess::readLine(std::chrono::milliseconds timeout) {
  if (options_.output != ChildOutput::kCapture) return std::nullopt;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::unique_lock<std::mutex> lock(mutex_);
  if (!changed_.wait_until(lock, deadline, [&] { return !lines_.empty() || closed_; }) ||
      lines_.empty()) {
    return std::nullopt;
  }
  std::string line = std::move(lines_.front());
  lines_.pop_front();
  return line;
}

std::optional<std::string> ChildProcess::waitForLine(
    const std::function<bool(const std::string&)>& match, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    auto line = readLine(std::max(left, std::chrono::milliseconds(0)));
    if (!line) return std::nullopt;
    if (match(*line)) return line;
  }
}

bool ChildProcess::waitForLine(const std::string& expected, std::chrono::milliseconds timeout) {
  return waitForLine([&](const std::string& line) { return line == expected; }, timeout)
      .has_value();
}

void ChildProcess::recordExit(int status) {
  ChildExit e;
  if (WIFEXITED(status)) {
    e.code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    e.signal = WTERMSIG(status);
  }
  exit_ = e;
  reaped_ = true;
}

bool ChildProcess::running() {
  if (reaped_ || pid_ <= 0) return false;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == 0) return true;
  if (r == pid_) {
    recordExit(status);
  } else {  // not ours to reap any more (SIGCHLD ignored): its status is unknown
    exit_ = ChildExit{};
    reaped_ = true;
  }
  return false;
}

bool ChildProcess::signal(int number) { return running() && ::kill(pid_, number) == 0; }

int ChildProcess::wait(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() >= deadline) return -1;
    std::this_thread::sleep_for(kReapPoll);
  }
  return exitStatus().value_or(-1);
}

int ChildProcess::terminate(std::chrono::milliseconds grace) {
  if (running() && grace.count() > 0) {
    ::kill(pid_, SIGTERM);
    wait(grace);
  }
  killNow();
  return exitStatus().value_or(-1);
}

void ChildProcess::killNow() {
  if (!running()) return;
  ::kill(pid_, SIGKILL);
  int status = 0;
  pid_t r = 0;
  do {
    r = ::waitpid(pid_, &status, 0);
  } while (r < 0 && errno == EINTR);
  if (r == pid_) {
    recordExit(status);
  } else {
    exit_ = ChildExit{};
    reaped_ = true;
  }
}

std::optional<int> ChildProcess::exitStatus() const {
  if (!exit_) return std::nullopt;
  return exit_->code;
}

}  // namespace pats::common
