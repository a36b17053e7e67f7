#pragma once
/// \file
/// \brief Two-process throughput / latency benchmark of the pats topics over loopback.
///
/// The calling process publishes; a peer process (started from `peer_command`, which must end
/// up calling runDdsBenchPeer) subscribes and measures. Streams, with the QoS of INTERFACES.md:
/// - image: 640×480 rgb8 (921.6 kB) at 30 Hz, sensor QoS (best effort, keep last 1)
/// - cloud: 640×480 organized XYZRGB, point_step 32 (9.8 MB) at 10 Hz, sensor QoS
/// - grasp_request: with a 640×480 mono8 mask (307 kB), reliable keep-all, 5 Hz
/// - command: reliable keep-all, 20 Hz
/// then a ramp phase raising the cloud rate (image still at 30 Hz) to find the highest rate
/// the link sustains. Latency is writer stamp (header.stamp, system clock, taken just before
/// dds_write) to the subscriber holding the deserialised sample; both processes share the
/// clock. Each payload carries its phase and sequence number.

#include <dds/dds.h>

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace pats::comms {

struct DdsBenchOptions {
  dds_domainid_t domain = 0;
  double seconds = 20.0;           ///< duration of the main phase
  std::uint32_t width = 640;
  std::uint32_t height = 480;
  double image_hz = 30.0;
  double cloud_hz = 10.0;
  double request_hz = 5.0;
  double command_hz = 20.0;
  std::vector<double> ramp_hz{10.0, 15.0, 20.0, 25.0, 30.0, 40.0};
  double ramp_step_seconds = 3.0;  ///< duration of each ramp step
  /// Image and cloud on reliable keep-last-1 instead of the sensor profile (best effort): lost
  /// fragments are then repaired, at the price of back-pressure on the writer.
  bool reliable_sensors = false;
  /// The peer's readers deliver through a listener callback on Cyclone's receive thread (as
  /// OperatorFeeds and DdsRobotLink do) instead of a wait-set take on a thread of their own.
  bool callbacks = false;
  /// A ramp rate counts as sustained when this fraction of clouds arrived, the writer kept
  /// 95 % of the rate and p99 latency stayed below one period.
  double sustained_fraction = 0.98;
};

/// \brief Delivery figures of one stream in the main phase.
struct DdsTopicReport {
  std::string name;          ///< DDS topic
  bool reliable = false;
  std::string qos;           ///< "best-effort/last-1", "reliable/last-1" or "reliable/keep-all"
  double target_hz = 0;
  std::size_t sample_bytes = 0;
  std::uint64_t sent = 0;
  std::uint64_t received = 0;
  std::uint64_t lost = 0;    ///< sent − received
  double delivered_hz = 0;   ///< received / phase duration
  double p50_ms = 0;
  double p99_ms = 0;
  double max_ms = 0;
};

/// \brief One ramp step (clouds only counted).
struct DdsRampStep {
  double target_hz = 0;
  double sent_hz = 0;
  double delivered_hz = 0;
  std::uint64_t sent = 0;
  std::uint64_t received = 0;
  double p50_ms = 0;
  double p99_ms = 0;
  bool sustained = false;
};

struct DdsBenchReport {
  std::vector<DdsTopicReport> topics;  ///< image, cloud, grasp_request, command
  std::vector<DdsRampStep> ramp;
  /// Highest ramp rate sustained with every lower ramp rate sustained too (0 if none).
  double cloud_max_hz = 0;
  /// Samples lost on the reliable keep-all streams (requests, commands), where every sample must
  /// arrive; includes writes refused after the QoS max blocking time. Keep-last-1 streams lose
  /// superseded samples by design and are reported per topic only.
  std::uint64_t reliable_lost = 0;
  double image_p99_ms = 0;
  std::string config;                  ///< describeDdsConfig() of the publishing process
};

/// \brief Runs the benchmark: spawns the peer with `peer_command` (argv; the peer inherits the
/// environment, hence the DDS configuration), publishes, collects the peer's measurements.
/// Blocks for about seconds + ramp steps · ramp_step_seconds + a few seconds of set-up.
/// \throws std::runtime_error if the peer fails or never matches.
DdsBenchReport runDdsBench(const DdsBenchOptions& options,
                           const std::vector<std::string>& peer_command);

/// \brief The subscribing side: creates the readers, prints "ready" on `out`, measures until
/// "report" arrives on `in`, then prints its measurements and returns 0.
int runDdsBenchPeer(const DdsBenchOptions& options, std::istream& in, std::ostream& out);

}  // namespace pats::comms
