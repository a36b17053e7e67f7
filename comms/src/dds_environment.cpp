#include "pats/comms/dds_environment.hpp"

#include <pthread.h>
#include <sched.h>

#include <charconv>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

namespace pats::comms {

namespace {
constexpr int kMaxDomainId = 232;
constexpr const char* kUriVariable = "CYCLONEDDS_URI";
constexpr const char* kRosDomainVariable = "ROS_DOMAIN_ID";
constexpr const char* kRealtimeVariable = "PATS_DDS_REALTIME_RECEIVE";
constexpr std::string_view kDomainEnd = "</Domain>";

void* doNothing(void*) { return nullptr; }

dds_domainid_t checkRange(long long value, std::string_view text) {
  if (value < 0 || value > kMaxDomainId) {
    throw std::invalid_argument("DDS domain id " + std::string(text) + " is outside [0, " +
                                std::to_string(kMaxDomainId) + "]");
  }
  return static_cast<dds_domainid_t>(value);
}

/// Whether CYCLONEDDS_URI holds loopbackConfig(realtime_receive) (ours, not the user's).
bool uriIsLoopback(bool realtime_receive) {
  const char* current = std::getenv(kUriVariable);
  return current != nullptr && current == loopbackConfig(realtime_receive);
}
}  // namespace

std::string loopbackConfig(bool realtime_receive) {
  std::string xml(loopbackConfigXml());
  if (!realtime_receive) return xml;
  const std::size_t end = xml.rfind(kDomainEnd);
  if (end == std::string::npos) throw std::logic_error("loopback configuration has no </Domain>");
  const std::string threads =
      "  <Threads>\n"
      "      <Thread Name=\"recv\">\n"
      "        <Scheduling><Class>realtime</Class><Priority>" +
      std::to_string(kRealtimeReceivePriority) +
      "</Priority></Scheduling>\n"
      "      </Thread>\n"
      "    </Threads>\n  ";
  xml.insert(end, threads);
  return xml;
}

bool realtimeThreadsPermitted() {
  pthread_attr_t attr;
  if (pthread_attr_init(&attr) != 0) return false;
  sched_param param{};
  param.sched_priority = kRealtimeReceivePriority;
  bool ok = pthread_attr_setinheritsched(&attr, PTHREAD_EXPLICIT_SCHED) == 0 &&
            pthread_attr_setschedpolicy(&attr, SCHED_FIFO) == 0 &&
            pthread_attr_setschedparam(&attr, &param) == 0;
  pthread_t thread;
  ok = ok && pthread_create(&thread, &attr, doNothing, nullptr) == 0;
  if (ok) pthread_join(thread, nullptr);
  pthread_attr_destroy(&attr);
  return ok;
}

DdsConfigSource useLoopbackConfigUnlessUserSet() {
  const char* current = std::getenv(kUriVariable);
  if (current != nullptr && *current != '\0') return DdsConfigSource::kUser;
  const char* realtime = std::getenv(kRealtimeVariable);
  const bool allowed = realtime == nullptr || std::string_view(realtime) != "0";
  // Cyclone accepts the XML itself as the URI value.
  const std::string xml = loopbackConfig(allowed && realtimeThreadsPermitted());
  if (setenv(kUriVariable, xml.c_str(), 1) != 0) {
    throw std::runtime_error("cannot set CYCLONEDDS_URI");
  }
  return DdsConfigSource::kLoopback;
}

std::optional<std::string> ordinaryReceiveVariant() {
  if (!uriIsLoopback(true)) return std::nullopt;
  return loopbackConfig(false);
}

std::optional<std::size_t> socketReceiveBufferLimit(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string text;
  if (!(in >> text)) return std::nullopt;
  std::size_t value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

std::optional<std::string> receiveBufferWarning(std::optional<std::size_t> limit) {
  if (!limit || *limit >= kLoopbackReceiveBufferBytes) return std::nullopt;
  const auto mb = [](std::size_t bytes) { return std::to_string((bytes + (1u << 19)) >> 20) + " MB"; };
  return "net.core.rmem_max is " + mb(*limit) + ", below the " + mb(kLoopbackReceiveBufferBytes) +
         " socket buffer the loopback configuration asks for: 9.8 MB camera clouds may be lost "
         "when this process is slow to read them (raise it as root: sysctl -w "
         "net.core.rmem_max=67108864)";
}

std::string describeDdsConfig() {
  const char* current = std::getenv(kUriVariable);
  if (current == nullptr || *current == '\0') return "Cyclone default (CYCLONEDDS_URI unset)";
  if (uriIsLoopback(false)) return "loopback";
  if (uriIsLoopback(true)) return "loopback, realtime receive thread";
  return "user CYCLONEDDS_URI";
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
