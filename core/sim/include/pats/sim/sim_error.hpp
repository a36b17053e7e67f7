#pragma once

#include <stdexcept>

namespace pats::sim {

/// \brief Error raised by pats::sim for bad input (missing scene file, malformed trajectory,
/// unknown object name) or a failing engine call (MuJoCo compile error, no OSMesa context).
/// The message is one line meant for a person; the simulator stays usable after it.
class SimError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pats::sim
