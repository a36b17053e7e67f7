#pragma once
/// \file
/// \brief RAII DDS domain participant.

#include <dds/dds.h>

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
  dds_entity_t handle() const noexcept { return entity_.handle(); }
  dds_domainid_t domainId() const noexcept { return domain_id_; }

 private:
  Entity entity_;
  dds_domainid_t domain_id_;
};

}  // namespace pats::comms
