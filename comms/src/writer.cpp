#include "pats/comms/writer.hpp"

#include <string>
#include <thread>

#include "pats/comms/dds_error.hpp"

namespace pats::comms::detail {

namespace {
constexpr std::chrono::milliseconds kMatchPollInterval{10};
}

Entity createWriter(const Participant& participant, dds_entity_t topic, const Qos& qos,
                    std::string_view topic_name) {
  return Entity(dds_create_writer(participant.handle(), topic, qos.get(), nullptr),
                "dds_create_writer(" + std::string(topic_name) + ")");
}

void write(dds_entity_t writer, const void* sample, std::string_view topic_name) {
  const dds_return_t rc = dds_write(writer, sample);
  if (rc < 0) throw DdsError("dds_write(" + std::string(topic_name) + ")", rc);
}

std::uint32_t matchedReaders(dds_entity_t writer) {
  dds_publication_matched_status_t status{};
  checkDds(dds_get_publication_matched_status(writer, &status),
           "dds_get_publication_matched_status");
  return status.current_count;
}

bool waitForReaders(dds_entity_t writer, std::uint32_t count, std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (matchedReaders(writer) < count) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(kMatchPollInterval);
  }
  return true;
}

}  // namespace pats::comms::detail
