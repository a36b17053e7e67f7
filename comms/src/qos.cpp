#include "pats/comms/qos.hpp"

#include <new>
#include <utility>

namespace pats::comms {

namespace {
dds_qos_t* createQos() {
  dds_qos_t* q = dds_create_qos();
  if (q == nullptr) throw std::bad_alloc();
  return q;
}
}  // namespace

Qos::Qos() : qos_(createQos()) {}
Qos::~Qos() {
  if (qos_ != nullptr) dds_delete_qos(qos_);
}
Qos::Qos(const Qos& other) : qos_(createQos()) { dds_copy_qos(qos_, other.qos_); }
Qos& Qos::operator=(const Qos& other) {
  if (this != &other) {
    Qos copy(other);
    std::swap(qos_, copy.qos_);
  }
  return *this;
}
Qos::Qos(Qos&& other) noexcept : qos_(std::exchange(other.qos_, nullptr)) {}
Qos& Qos::operator=(Qos&& other) noexcept {
  std::swap(qos_, other.qos_);
  return *this;
}

Qos& Qos::reliable(std::chrono::nanoseconds max_blocking) {
  dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, max_blocking.count());
  return *this;
}
Qos& Qos::bestEffort() {
  dds_qset_reliability(qos_, DDS_RELIABILITY_BEST_EFFORT, 0);
  return *this;
}
Qos& Qos::keepLast(int depth) {
  dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, depth);
  return *this;
}
Qos& Qos::keepAll() {
  dds_qset_history(qos_, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  return *this;
}
Qos& Qos::volatileDurability() {
  dds_qset_durability(qos_, DDS_DURABILITY_VOLATILE);
  return *this;
}
Qos& Qos::transientLocal() {
  dds_qset_durability(qos_, DDS_DURABILITY_TRANSIENT_LOCAL);
  return *this;
}
Qos& Qos::livelinessLease(std::chrono::nanoseconds lease) {
  dds_qset_liveliness(qos_, DDS_LIVELINESS_AUTOMATIC, lease.count());
  return *this;
}
Qos& Qos::noAutodispose() {
  dds_qset_writer_data_lifecycle(qos_, false);
  return *this;
}

Qos sensorQos(int depth) {
  Qos q;
  q.bestEffort().keepLast(depth).volatileDurability().noAutodispose();
  return q;
}
Qos reliableQos(int depth) {
  Qos q;
  q.reliable().keepLast(depth).volatileDurability().noAutodispose();
  return q;
}
Qos commandQos() {
  Qos q;
  q.reliable().keepAll().volatileDurability().noAutodispose();
  return q;
}
Qos latchedQos() {
  Qos q;
  q.reliable().keepLast(1).transientLocal().noAutodispose();
  return q;
}
Qos statusQos(std::chrono::nanoseconds lease) {
  Qos q;
  q.reliable().keepLast(1).transientLocal().livelinessLease(lease).noAutodispose();
  return q;
}

}  // namespace pats::comms
