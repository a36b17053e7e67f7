#pragma once
/// \file
/// \brief Typed RAII DDS data writer.

#include <chrono>
#include <cstdint>
#include <string_view>

#include "pats/comms/qos.hpp"
#include "pats/comms/topic.hpp"

namespace pats::comms {

namespace detail {
Entity createWriter(const Participant& participant, dds_entity_t topic, const Qos& qos,
                    std::string_view topic_name);
void write(dds_entity_t writer, const void* sample, std::string_view topic_name);
std::uint32_t matchedReaders(dds_entity_t writer);
bool waitForReaders(dds_entity_t writer, std::uint32_t count, std::chrono::nanoseconds timeout);
}  // namespace detail

/// \brief Publishes samples of T on one topic with one QoS.
///
/// Owns its topic and writer (deleted in that order's reverse); the participant must outlive
/// it. `write` may be called from any thread. With a reliable keep-all QoS, `write` blocks for
/// at most the QoS's max blocking time when readers lag, then throws DdsError (TIMEOUT).
template <DdsMessage T>
class Writer {
 public:
  Writer(const Participant& participant, std::string_view dds_topic, const Qos& qos)
      : topic_(participant, dds_topic),
        writer_(detail::createWriter(participant, topic_.handle(), qos, dds_topic)) {}

  Writer(Writer&&) noexcept = default;
  // Assigning would delete the old topic while its writer still exists.
  Writer& operator=(Writer&&) = delete;

  /// \brief Serialises and sends `sample` (the caller keeps ownership of it).
  void write(const T& sample) { detail::write(writer_.handle(), &sample, topic_.name()); }

  /// \brief Number of currently matched readers.
  std::uint32_t matchedReaders() const { return detail::matchedReaders(writer_.handle()); }
  /// \brief Polls until at least `count` readers matched or `timeout` passed.
  bool waitForReaders(std::uint32_t count, std::chrono::nanoseconds timeout) const {
    return detail::waitForReaders(writer_.handle(), count, timeout);
  }

  const Topic<T>& topic() const noexcept { return topic_; }
  dds_entity_t handle() const noexcept { return writer_.handle(); }

 private:
  Topic<T> topic_;
  Entity writer_;
};

}  // namespace pats::comms
