#pragma once
/// \file
/// \brief Selecting the Cyclone configuration and the domain id for a pats program.

#include <dds/dds.h>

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

/// \brief Sets CYCLONEDDS_URI to the loopback configuration unless the user set their own.
/// Call it before creating the first participant and before starting threads (it calls setenv);
/// child processes inherit the choice.
DdsConfigSource useLoopbackConfigUnlessUserSet();

/// \brief Domain id: `flag` if given, else ROS_DOMAIN_ID if set, else 0.
/// \throws std::invalid_argument if the value is not an integer in [0, 232] (the largest id
/// the default DDSI port mapping allows).
dds_domainid_t resolveDomainId(std::optional<int> flag);

/// \brief Parses a domain id text (e.g. ROS_DOMAIN_ID); throws std::invalid_argument.
dds_domainid_t parseDomainId(std::string_view text);

}  // namespace pats::comms
