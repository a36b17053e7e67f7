#pragma once
/// \file
/// \brief RAII DDS domain participant.

#include <dds/dds.h>

#include <string>

#include "pats/comms/entity.hpp"

namespace pats::comms {

/// \brief A domain participant on `domain_id`, configured by CYCLONEDDS_URI (see
/// dds_environment.hpp to select the loopback configuration first). Deleting it deletes every
/// entity created under it, so it must outlive its topics, readers and writers.
/// Thread-safe to use from several threads (Cyclone's entities are).
class Participant {
 public:
  /// \throws DdsError if the domain cannot be created (bad config, domain id out of range).
  explicit Participant(dds_domainid_t domain_id);
  /// \brief The same with the domain made from `config_xml` (Cyclone XML; CYCLONEDDS_URI is not
  /// read) when this process has no participant on `domain_id` yet; with one, the domain keeps
  /// the configuration it was made with. The domain made here is deleted with the participant.
  /// \throws DdsError if Cyclone rejects the configuration or the domain id.
  Participant(dds_domainid_t domain_id, const std::string& config_xml);
  dds_entity_t handle() const noexcept { return entity_.handle(); }
  dds_domainid_t domainId() const noexcept { return domain_id_; }

 private:
  Entity domain_;  ///< the domain made for config_xml, or empty (declared first: deleted last)
  Entity entity_;
  dds_domainid_t domain_id_;
};

}  // namespace pats::comms
