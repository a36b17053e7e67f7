#include "pats/comms/participant.hpp"

#include <string>

namespace pats::comms {

Participant::Participant(dds_domainid_t domain_id)
    : entity_(dds_create_participant(domain_id, nullptr, nullptr),
              "dds_create_participant(domain " + std::to_string(domain_id) + ")"),
      domain_id_(domain_id) {}

}  // namespace pats::comms
