#include "pats/comms/reader.hpp"

#include <array>
#include <string>
#include <thread>

#include "pats/comms/dds_error.hpp"

namespace pats::comms::detail {

namespace {
constexpr std::chrono::milliseconds kMatchPollInterval{10};
constexpr int kListenerBatch = 8;

SampleMeta metaOf(const dds_sample_info_t& info) {
  SampleMeta meta;
  meta.source_timestamp = Clock::time_point{
      std::chrono::duration_cast<Clock::duration>(std::chrono::nanoseconds{info.source_timestamp})};
  meta.publication = info.publication_handle;
  return meta;
}

// Runs on a Cyclone thread: drain the reader, loaning samples (no copy), and hand each valid
// one to the C++ callback.
void onDataAvailable(dds_entity_t reader, void* arg) {
  auto* callback = static_cast<RawCallback*>(arg);
  for (;;) {
    std::array<void*, kListenerBatch> samples{};
    std::array<dds_sample_info_t, kListenerBatch> infos{};
    const dds_return_t n = dds_take(reader, samples.data(), infos.data(), kListenerBatch,
                                    kListenerBatch);
    if (n <= 0) return;
    for (dds_return_t i = 0; i < n; ++i) {
      if (infos[static_cast<std::size_t>(i)].valid_data) {
        (*callback)(samples[static_cast<std::size_t>(i)], metaOf(infos[static_cast<std::size_t>(i)]));
      }
    }
    (void)dds_return_loan(reader, samples.data(), n);
  }
}
}  // namespace

ReaderHandles createReader(const Participant& participant, dds_entity_t topic, const Qos& qos,
                           std::string_view topic_name, RawCallback* callback) {
  const std::string name(topic_name);
  dds_listener_t* listener = nullptr;
  if (callback != nullptr) {
    listener = dds_create_listener(callback);
    dds_lset_data_available(listener, &onDataAvailable);
  }
  ReaderHandles handles;
  const dds_entity_t reader = dds_create_reader(participant.handle(), topic, qos.get(), listener);
  if (listener != nullptr) dds_delete_listener(listener);
  handles.reader = Entity(reader, "dds_create_reader(" + name + ")");
  handles.read_condition = Entity(dds_create_readcondition(reader, DDS_ANY_STATE),
                                  "dds_create_readcondition(" + name + ")");
  handles.waitset =
      Entity(dds_create_waitset(participant.handle()), "dds_create_waitset(" + name + ")");
  checkDds(dds_waitset_attach(handles.waitset.handle(), handles.read_condition.handle(), 0),
           "dds_waitset_attach(" + name + ")");
  return handles;
}

bool takeInto(dds_entity_t reader, void* sample, SampleMeta& meta) {
  for (;;) {
    void* buffers[1] = {sample};
    dds_sample_info_t info{};
    const dds_return_t n = dds_take(reader, buffers, &info, 1, 1);
    checkDds(n, "dds_take");
    if (n == 0) return false;
    if (info.valid_data) {
      meta = metaOf(info);
      return true;
    }
    // An invalid sample only reports an instance state change (e.g. writer gone): skip it.
  }
}

bool waitForData(dds_entity_t waitset, std::chrono::nanoseconds timeout) {
  const dds_return_t n = dds_waitset_wait(waitset, nullptr, 0, timeout.count());
  checkDds(n, "dds_waitset_wait");
  return n > 0;
}

std::uint32_t matchedWriters(dds_entity_t reader) {
  dds_subscription_matched_status_t status{};
  checkDds(dds_get_subscription_matched_status(reader, &status),
           "dds_get_subscription_matched_status");
  return status.current_count;
}

bool waitForWriters(dds_entity_t reader, std::uint32_t count, std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (matchedWriters(reader) < count) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(kMatchPollInterval);
  }
  return true;
}

dds_liveliness_changed_status_t livelinessStatus(dds_entity_t reader) {
  dds_liveliness_changed_status_t status{};
  checkDds(dds_get_liveliness_changed_status(reader, &status),
           "dds_get_liveliness_changed_status");
  return status;
}

}  // namespace pats::comms::detail
