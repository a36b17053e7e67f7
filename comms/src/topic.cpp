#include "pats/comms/topic.hpp"

#include <array>
#include <string>

#include "pats/comms/dds_error.hpp"

namespace pats::comms::detail {

Entity createTopic(const Participant& participant, const dds_topic_descriptor_t* descriptor,
                   std::string_view dds_name) {
  const std::string name(dds_name);
  return Entity(dds_create_topic(participant.handle(), descriptor, name.c_str(), nullptr, nullptr),
                "dds_create_topic(" + name + ")");
}

std::string topicTypeName(dds_entity_t topic) {
  std::array<char, 256> buffer{};
  checkDds(dds_get_type_name(topic, buffer.data(), buffer.size()), "dds_get_type_name");
  return std::string(buffer.data());
}

}  // namespace pats::comms::detail
