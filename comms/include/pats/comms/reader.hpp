#pragma once
/// \file
/// \brief Typed RAII DDS data reader: listener callbacks or wait-set based take.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "pats/comms/message.hpp"
#include "pats/comms/qos.hpp"
#include "pats/comms/time_conversion.hpp"
#include "pats/comms/topic.hpp"

namespace pats::comms {

/// \brief What DDS says about a received sample besides its data.
struct SampleMeta {
  Clock::time_point source_timestamp;      ///< writer's clock when written
  dds_instance_handle_t publication = 0;   ///< handle of the writer that sent it
};

namespace detail {
using RawCallback = std::function<void(const void* sample, const SampleMeta& meta)>;
struct ReaderHandles {
  Entity reader;
  Entity read_condition;
  Entity waitset;
};
/// Creates reader (with a data-available listener calling `callback` when non-null),
/// its read condition and wait set.
ReaderHandles createReader(const Participant& participant, dds_entity_t topic, const Qos& qos,
                           std::string_view topic_name, RawCallback* callback);
/// Takes one valid sample into `sample` (zeroed or previously filled); false if none.
bool takeInto(dds_entity_t reader, void* sample, SampleMeta& meta);
/// Blocks on the wait set until data is available or timeout; false on timeout.
bool waitForData(dds_entity_t waitset, std::chrono::nanoseconds timeout);
std::uint32_t matchedWriters(dds_entity_t reader);
bool waitForWriters(dds_entity_t reader, std::uint32_t count, std::chrono::nanoseconds timeout);
dds_liveliness_changed_status_t livelinessStatus(dds_entity_t reader);
}  // namespace detail

/// \brief Receives samples of T on one topic with one QoS.
///
/// Two ways to consume:
/// - the callback constructor: `on_sample` runs on a Cyclone thread for every valid sample
///   (the receive thread for remote writers; for a writer in the same process, synchronously on
///   the thread calling `write`); the reference is valid only during the call (copy what you keep, hand heavy
///   work to another thread, never touch GUI objects). It must not throw; an exception is
///   caught and counted in callbackErrors().
/// - `take(timeout)`: blocks the calling thread on a wait set until a sample arrives.
/// Owns its topic, reader, read condition and wait set; the participant must outlive it.
/// Destruction waits for a callback in progress to finish.
template <DdsMessage T>
class Reader {
 public:
  using Callback = std::function<void(const T& sample, const SampleMeta& meta)>;

  Reader(const Participant& participant, std::string_view dds_topic, const Qos& qos)
      : topic_(participant, dds_topic),
        handles_(detail::createReader(participant, topic_.handle(), qos, dds_topic, nullptr)) {}

  Reader(const Participant& participant, std::string_view dds_topic, const Qos& qos,
         Callback on_sample)
      : topic_(participant, dds_topic), state_(std::make_unique<CallbackState>()) {
    state_->user = std::move(on_sample);
    CallbackState* state = state_.get();
    state_->raw = [state](const void* sample, const SampleMeta& meta) {
      try {
        state->user(*static_cast<const T*>(sample), meta);
      } catch (...) {
        state->errors.fetch_add(1, std::memory_order_relaxed);
      }
    };
    handles_ = detail::createReader(participant, topic_.handle(), qos, dds_topic, &state_->raw);
  }

  ~Reader() {
    // Delete the DDS entities (waiting for a running callback) before the callback state.
    handles_.waitset.reset();
    handles_.read_condition.reset();
    handles_.reader.reset();
  }
  Reader(Reader&&) noexcept = default;
  // Assigning would drop the old callback state while its reader might still call it.
  Reader& operator=(Reader&&) = delete;

  /// \brief Takes the next valid sample, waiting up to `timeout`; nullopt on timeout.
  /// Not for callback readers (the callback takes everything first).
  std::optional<Message<T>> take(std::chrono::nanoseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      Message<T> message;
      SampleMeta meta;
      if (detail::takeInto(handles_.reader.handle(), &message.get(), meta)) {
        last_meta_ = meta;
        return message;
      }
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left <= std::chrono::nanoseconds::zero()) return std::nullopt;
      if (!detail::waitForData(handles_.waitset.handle(),
                               std::chrono::duration_cast<std::chrono::nanoseconds>(left))) {
        return std::nullopt;
      }
    }
  }

  /// \brief Like take(), but deserialises into `message`, reusing its buffers (no allocation
  /// per sample once they are large enough: the way to consume big samples at rate).
  /// Returns false on timeout (then `message` is unchanged).
  bool takeInto(Message<T>& message, std::chrono::nanoseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      SampleMeta meta;
      if (detail::takeInto(handles_.reader.handle(), &message.get(), meta)) {
        last_meta_ = meta;
        return true;
      }
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left <= std::chrono::nanoseconds::zero()) return false;
      if (!detail::waitForData(handles_.waitset.handle(),
                               std::chrono::duration_cast<std::chrono::nanoseconds>(left))) {
        return false;
      }
    }
  }

  /// \brief Takes every valid sample available now, without waiting.
  std::vector<Message<T>> takeAll() {
    std::vector<Message<T>> out;
    for (;;) {
      Message<T> message;
      SampleMeta meta;
      if (!detail::takeInto(handles_.reader.handle(), &message.get(), meta)) return out;
      last_meta_ = meta;
      out.push_back(std::move(message));
    }
  }

  /// \brief Meta data of the sample last returned by take()/takeAll().
  const SampleMeta& lastMeta() const noexcept { return last_meta_; }

  std::uint32_t matchedWriters() const { return detail::matchedWriters(handles_.reader.handle()); }
  bool waitForWriters(std::uint32_t count, std::chrono::nanoseconds timeout) const {
    return detail::waitForWriters(handles_.reader.handle(), count, timeout);
  }
  /// \brief Alive / not-alive writer counts (liveliness QoS; see statusQos()).
  dds_liveliness_changed_status_t livelinessStatus() const {
    return detail::livelinessStatus(handles_.reader.handle());
  }

  /// \brief Exceptions thrown by the callback (caught on Cyclone's thread).
  std::uint64_t callbackErrors() const noexcept {
    return state_ ? state_->errors.load(std::memory_order_relaxed) : 0;
  }

  const Topic<T>& topic() const noexcept { return topic_; }
  dds_entity_t handle() const noexcept { return handles_.reader.handle(); }

 private:
  struct CallbackState {
    Callback user;
    detail::RawCallback raw;
    std::atomic<std::uint64_t> errors{0};
  };
  Topic<T> topic_;
  std::unique_ptr<CallbackState> state_;
  detail::ReaderHandles handles_;
  SampleMeta last_meta_;
};

}  // namespace pats::comms
