#pragma once
/// \file
/// \brief Selecting the Cyclone configuration and the domain id for a pats program.

#include <dds/dds.h>

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace pats::comms {

/// \brief The loopback-only configuration (resources/dds/loopback.xml, compiled in): binds to
/// `lo`, no multicast, unicast discovery on 127.0.0.1, large datagrams and socket buffers.
std::string_view loopbackConfigXml();

/// \brief Where the active Cyclone configuration came from.
enum class DdsConfigSource {
  kUser,      ///< CYCLONEDDS_URI was already set (non-empty) and is left alone
  kLoopback,  ///< CYCLONEDDS_URI was set to the loopback configuration
};

/// \brief SCHED_FIFO priority of Cyclone's receive thread when it may run realtime.
inline constexpr int kRealtimeReceivePriority = 10;

/// \brief The loopback configuration as the programs use it: loopbackConfigXml(), plus, when
/// `realtime_receive`, a Threads section running Cyclone's receive thread ("recv") in the
/// realtime class (SCHED_FIFO, kRealtimeReceivePriority). Realtime, that thread preempts the
/// ordinary (e.g. compiler) load of a busy host as soon as datagrams arrive, so a 9.8 MB cloud
/// does not overflow the socket buffer and images are not delayed behind a time slice.
std::string loopbackConfig(bool realtime_receive);

/// \brief Whether this process may create a SCHED_FIFO thread at kRealtimeReceivePriority
/// (root, CAP_SYS_NICE or RLIMIT_RTPRIO ≥ 10): tried with a short-lived thread, exactly as
/// Cyclone would create its receive thread. Cyclone fails to create the domain if it cannot,
/// hence the check.
bool realtimeThreadsPermitted();

/// \brief Sets CYCLONEDDS_URI to the loopback configuration unless the user set their own:
/// loopbackConfig(true) when realtimeThreadsPermitted() and PATS_DDS_REALTIME_RECEIVE is not
/// "0", else loopbackConfig(false).
/// Call it before creating the first participant and before starting threads (it calls setenv);
/// child processes inherit the choice.
DdsConfigSource useLoopbackConfigUnlessUserSet();

/// \brief The configuration for a participant whose receive thread must stay an ordinary one
/// (the operator station: a realtime receive thread taking in clouds would preempt the GUI
/// thread): loopbackConfig(false) when CYCLONEDDS_URI holds loopbackConfig(true), else nullopt
/// (the active configuration has no realtime thread of ours, or is the user's).
std::optional<std::string> ordinaryReceiveVariant();

/// \brief The socket receive buffer the loopback configuration asks for, bytes
/// (resources/dds/loopback.xml, SocketReceiveBufferSize max): a camera cloud is 9.8 MB.
inline constexpr std::size_t kLoopbackReceiveBufferBytes = 32u << 20;

/// \brief The most a socket receive buffer may be given, bytes: Linux's net.core.rmem_max
/// (Cyclone sets SO_RCVBUF, which the kernel caps there, root or not), read from `file`;
/// nullopt when it cannot be read or is not a number.
std::optional<std::size_t> socketReceiveBufferLimit(
    const std::filesystem::path& file = "/proc/sys/net/core/rmem_max");

/// \brief One line saying that camera clouds may be lost on loopback, and the fix, when `limit`
/// (socketReceiveBufferLimit()) is below kLoopbackReceiveBufferBytes; nullopt when it is not or
/// is unknown. For the programs' start-up message when they use the loopback configuration.
std::optional<std::string> receiveBufferWarning(std::optional<std::size_t> limit);

/// \brief The active configuration in words, for reports: "loopback", "loopback, realtime
/// receive thread", "user CYCLONEDDS_URI" or "Cyclone default (CYCLONEDDS_URI unset)".
std::string describeDdsConfig();

/// \brief Domain id: `flag` if given, else ROS_DOMAIN_ID if set, else 0.
/// \throws std::invalid_argument if the value is not an integer in [0, 232] (the largest id
/// the default DDSI port mapping allows).
dds_domainid_t resolveDomainId(std::optional<int> flag);

/// \brief Parses a domain id text (e.g. ROS_DOMAIN_ID); throws std::invalid_argument.
dds_domainid_t parseDomainId(std::string_view text);

}  // namespace pats::comms
