#include "pats/comms/dds_environment.hpp"

#include <charconv>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace pats::comms {

namespace {
constexpr int kMaxDomainId = 232;
constexpr const char* kUriVariable = "CYCLONEDDS_URI";
constexpr const char* kRosDomainVariable = "ROS_DOMAIN_ID";

dds_domainid_t checkRange(long long value, std::string_view text) {
  if (value < 0 || value > kMaxDomainId) {
    throw std::invalid_argument("DDS domain id " + std::string(text) + " is outside [0, " +
                                std::to_string(kMaxDomainId) + "]");
  }
  return static_cast<dds_domainid_t>(value);
}
}  // namespace

DdsConfigSource useLoopbackConfigUnlessUserSet() {
  const char* current = std::getenv(kUriVariable);
  if (current != nullptr && *current != '\0') return DdsConfigSource::kUser;
  // Cyclone accepts the XML itself as the URI value.
  const std::string xml(loopbackConfigXml());
  if (setenv(kUriVariable, xml.c_str(), 1) != 0) {
    throw std::runtime_error("cannot set CYCLONEDDS_URI");
  }
  return DdsConfigSource::kLoopback;
}

dds_domainid_t parseDomainId(std::string_view text) {
  long long value = 0;
  const auto* begin = text.data();
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (text.empty() || ec != std::errc{} || ptr != end) {
    throw std::invalid_argument("DDS domain id '" + std::string(text) + "' is not an integer");
  }
  return checkRange(value, text);
}

dds_domainid_t resolveDomainId(std::optional<int> flag) {
  if (flag) return checkRange(*flag, std::to_string(*flag));
  const char* env = std::getenv(kRosDomainVariable);
  if (env != nullptr && *env != '\0') return parseDomainId(env);
  return 0;
}

}  // namespace pats::comms
