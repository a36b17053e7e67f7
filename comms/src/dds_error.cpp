#include "pats/comms/dds_error.hpp"

namespace pats::comms {

namespace {
std::string describe(std::string_view what, dds_return_t code) {
  std::string text(what);
  text += " failed: ";
  text += dds_strretcode(code);
  text += " (" + std::to_string(code) + ")";
  return text;
}
}  // namespace

DdsError::DdsError(std::string_view what, dds_return_t code)
    : std::runtime_error(describe(what, code)), code_(code) {}

dds_return_t checkDds(dds_return_t result, std::string_view what) {
  if (result < 0) throw DdsError(what, result);
  return result;
}

}  // namespace pats::comms
