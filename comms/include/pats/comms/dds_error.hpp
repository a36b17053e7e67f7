#pragma once
/// \file
/// \brief Exceptions of the comms layer.

#include <dds/dds.h>

#include <stdexcept>
#include <string>
#include <string_view>

namespace pats::comms {

/// \brief A Cyclone DDS call failed; what() holds the call and `dds_strretcode` text.
class DdsError : public std::runtime_error {
 public:
  /// \param what   the operation that failed (e.g. "dds_create_writer(rt/pats/status)")
  /// \param code   the negative DDS return code
  DdsError(std::string_view what, dds_return_t code);
  /// \brief The DDS return code (negative, `DDS_RETCODE_*`).
  dds_return_t code() const noexcept { return code_; }

 private:
  dds_return_t code_;
};

/// \brief A message does not describe valid data (wrong step, length, encoding, fields ...).
class MessageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// \brief Throws DdsError when `result` is negative; returns it otherwise (entity handles).
dds_return_t checkDds(dds_return_t result, std::string_view what);

}  // namespace pats::comms
