#include "pats/session/clock.hpp"

#include <chrono>

namespace pats::session {

TimeNs SystemClock::now() const {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace pats::session
