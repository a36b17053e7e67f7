#pragma once
/// \file
/// \brief A DDS topic typed by a generated message descriptor.

#include <string>
#include <string_view>

#include "pats/comms/entity.hpp"
#include "pats/comms/messages.hpp"
#include "pats/comms/participant.hpp"

namespace pats::comms {

namespace detail {
/// Creates a topic; throws DdsError naming the topic.
Entity createTopic(const Participant& participant, const dds_topic_descriptor_t* descriptor,
                   std::string_view dds_name);
/// The DDS type name registered for `topic` (e.g. "sensor_msgs::msg::dds_::Image_").
std::string topicTypeName(dds_entity_t topic);
}  // namespace detail

/// \brief Topic `dds_name` (already in DDS form, e.g. "rt/pats/status"; see topic_names.hpp)
/// with the type of T. The participant must outlive it; readers and writers own their own.
template <DdsMessage T>
class Topic {
 public:
  Topic(const Participant& participant, std::string_view dds_name)
      : entity_(detail::createTopic(participant, MessageTraits<T>::descriptor(), dds_name)),
        name_(dds_name) {}

  dds_entity_t handle() const noexcept { return entity_.handle(); }
  /// \brief DDS topic name.
  const std::string& name() const noexcept { return name_; }
  /// \brief DDS type name as registered with Cyclone.
  std::string typeName() const { return detail::topicTypeName(entity_.handle()); }

 private:
  Entity entity_;
  std::string name_;
};

}  // namespace pats::comms
