#pragma once
/// \file
/// \brief QoS values and the profiles of INTERFACES.md.
///
/// Profiles (ROS 2 naming in brackets):
/// - sensor: best effort, volatile, keep last N (default 1) [sensor data]
/// - reliable: reliable, volatile, keep last N (default 10) [ROS default]
/// - command: reliable, volatile, keep all — requests and commands, none may be dropped
/// - latched: reliable, transient local, keep last 1 — e.g. camera_info
/// - status: reliable, transient local, keep last 1, automatic liveliness with a lease, so a
///   late joiner gets the last status and a reader notices a dead writer within the lease.
/// All set `autodispose_unregistered_instances = false` as rmw_cyclonedds does.

#include <dds/dds.h>

#include <chrono>

namespace pats::comms {

/// \brief Owns a `dds_qos_t` (copyable, movable). Not thread-safe.
class Qos {
 public:
  Qos();
  ~Qos();
  Qos(const Qos& other);
  Qos& operator=(const Qos& other);
  Qos(Qos&& other) noexcept;
  Qos& operator=(Qos&& other) noexcept;

  Qos& reliable(std::chrono::nanoseconds max_blocking = std::chrono::seconds(1));
  Qos& bestEffort();
  Qos& keepLast(int depth);
  Qos& keepAll();
  Qos& volatileDurability();
  Qos& transientLocal();
  /// \brief Automatic liveliness with the given lease.
  Qos& livelinessLease(std::chrono::nanoseconds lease);
  Qos& noAutodispose();

  /// \brief The underlying C object, owned by this Qos.
  const dds_qos_t* get() const noexcept { return qos_; }

 private:
  dds_qos_t* qos_;
};

/// \brief Lease of the status topic's liveliness (a dead executor is noticed within it).
inline constexpr std::chrono::milliseconds kStatusLivelinessLease{1000};

Qos sensorQos(int depth = 1);
Qos reliableQos(int depth = 10);
Qos commandQos();
Qos latchedQos();
Qos statusQos(std::chrono::nanoseconds lease = kStatusLivelinessLease);

}  // namespace pats::comms
