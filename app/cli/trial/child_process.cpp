#include "child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace pats::cli::trial {
namespace {
constexpr auto kReapPoll = std::chrono::milliseconds(20);
constexpr std::size_t kChunk = 4096;
}  // namespace

ChildProcess::ChildProcess(std::string name, std::vector<std::string> argv,
                           const std::filesystem::path& log)
    : name_(std::move(name)) {
  if (argv.empty()) throw std::runtime_error(name_ + ": no program given");
  log_ = std::fopen(log.c_str(), "a");
  if (log_ == nullptr) throw std::runtime_error("cannot open log " + log.string());
  int fds[2];
  if (pipe(fds) != 0) {
    std::fclose(log_);
    throw std::runtime_error(name_ + ": pipe failed: " + std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fileno(log_), STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  const int rc = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    std::fclose(log_);
    throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  }
  out_ = fds[0];
  reader_ = std::thread([this] { readLoop(); });
}

ChildProcess::~ChildProcess() {
  terminate(std::chrono::seconds(5));
  if (reader_.joinable()) reader_.join();
  if (out_ >= 0) close(out_);
  if (log_ != nullptr) std::fclose(log_);
}

void ChildProcess::readLoop() {
  std::string buffer;
  char chunk[kChunk];
  while (true) {
    const ssize_t n = read(out_, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    buffer.append(chunk, static_cast<std::size_t>(n));
    std::size_t nl = 0;
    while ((nl = buffer.find('\n')) != std::string::npos) {
      std::string line = buffer.substr(0, nl);
      buffer.erase(0, nl + 1);
      std::lock_guard<std::mutex> lock(mutex_);
      std::fprintf(log_, "%s\n", line.c_str());
      std::fflush(log_);
      lines_.push_back(std::move(line));
      changed_.notify_all();
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  closed_ = true;
  changed_.notify_all();
}

std::optional<std::string> ChildProcess::waitForLine(
    const std::function<bool(const std::string&)>& match, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    while (!lines_.empty()) {
      std::string line = std::move(lines_.front());
      lines_.pop_front();
      if (match(line)) return line;
    }
    if (closed_) return std::nullopt;
    if (changed_.wait_until(lock, deadline) == std::cv_status::timeout && lines_.empty()) {
      return std::nullopt;
    }
  }
}

bool ChildProcess::signal(int signal) { return running() && kill(pid_, signal) == 0; }

bool ChildProcess::running() {
  if (pid_ <= 0) return false;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    exit_status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    pid_ = -1;
    return false;
  }
  return true;
}

int ChildProcess::terminate(std::chrono::milliseconds grace) {
  if (!running()) return exit_status_.value_or(-1);
  kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (std::chrono::steady_clock::now() < deadline) {
    if (!running()) return exit_status_.value_or(-1);
    std::this_thread::sleep_for(kReapPoll);
  }
  kill(pid_, SIGKILL);
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
  exit_status_ = -1;
  return -1;
}

}  // namespace pats::cli::trial
