#pragma once
// The CPU priority of one thread (Linux keeps a nice value per thread, inherited by the threads
// it starts). Lowering needs no privileges; raising does, so nothing here raises.

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

namespace pats::common {

/// The lowest CPU priority (highest nice value) Linux allows.
inline constexpr int kLowestNice = 19;

/// \brief The calling thread's nice value; 0 when it cannot be read.
inline int currentThreadNice() {
  errno = 0;
  const int nice = ::getpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()));
  return errno == 0 ? nice : 0;
}

/// \brief Makes the calling thread at least `nice` (capped at kLowestNice); a thread that is
/// already nicer keeps its value. Returns the thread's nice value afterwards. Threads the
/// calling thread starts later inherit it.
inline int lowerCurrentThreadTo(int nice) {
  const int target = std::min(nice, kLowestNice);
  if (currentThreadNice() < target) ::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), target);
  return currentThreadNice();
}

}  // namespace pats::common
