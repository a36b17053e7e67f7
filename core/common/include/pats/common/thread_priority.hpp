#pragma once
// The CPU priority of one thread (Linux keeps a nice value per thread, inherited by the threads
// it starts), and this process's threads by name. Lowering needs no privileges; raising does, so
// nothing here raises. Linux only.

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace pats::common {

/// The lowest CPU priority (highest nice value) Linux allows.
inline constexpr int kLowestNice = 19;

/// \brief The nice value of thread `tid` (of any process); nullopt when it is gone.
inline std::optional<int> threadNice(pid_t tid) {
  errno = 0;
  const int nice = ::getpriority(PRIO_PROCESS, static_cast<id_t>(tid));
  if (errno != 0) return std::nullopt;
  return nice;
}

/// \brief The calling thread's nice value; 0 when it cannot be read.
inline int currentThreadNice() { return threadNice(::gettid()).value_or(0); }

/// \brief Makes thread `tid` at least `nice` (capped at kLowestNice); a thread already nicer,
/// gone, or not ours to change is left as it is.
inline void lowerThreadTo(pid_t tid, int nice) {
  const int target = std::min(nice, kLowestNice);
  const std::optional<int> current = threadNice(tid);
  if (current && *current < target) ::setpriority(PRIO_PROCESS, static_cast<id_t>(tid), target);
}

/// One thread of this process as /proc/self/task shows it.
struct ThreadInfo {
  pid_t tid = 0;
  std::string name;  ///< the kernel's thread name (comm, at most 15 characters)
  int nice = 0;
};

/// \brief This process's threads at the moment of the call; a thread that ends while the list
/// is read is left out. Reads /proc: for setup and tests, not for a per-frame path.
inline std::vector<ThreadInfo> processThreads() {
  std::vector<ThreadInfo> out;
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    char* end = nullptr;
    const long tid = std::strtol(task.path().filename().c_str(), &end, 10);
    if (end == nullptr || *end != '\0' || tid <= 0) continue;
    std::ifstream comm(task.path() / "comm");
    ThreadInfo info;
    info.tid = static_cast<pid_t>(tid);
    const std::optional<int> nice = threadNice(info.tid);
    if (!std::getline(comm, info.name) || !nice) continue;
    info.nice = *nice;
    out.push_back(std::move(info));
  }
  return out;
}

/// \brief Makes the calling thread at least `nice` (capped at kLowestNice); a thread that is
/// already nicer keeps its value. Returns the thread's nice value afterwards. Threads the
/// calling thread starts later inherit it.
inline int lowerCurrentThreadTo(int nice) {
  lowerThreadTo(::gettid(), nice);
  return currentThreadNice();
}

}  // namespace pats::common
