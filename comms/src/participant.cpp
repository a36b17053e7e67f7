#include "pats/comms/participant.hpp"

#include <string>

namespace pats::comms {

Participant::Participant(dds_domainid_t domain_id)
    : entity_(dds_create_participant(domain_id, nullptr, nullptr),
              "dds_create_participant(domain " + std::to_string(domain_id) + ")"),
      domain_id_(domain_id) {}

namespace {
/// The domain made from `config`, or an empty Entity when the process already has it.
Entity makeDomain(dds_domainid_t domain_id, const std::string& config) {
  const dds_entity_t domain = dds_create_domain(domain_id, config.c_str());
  if (domain == DDS_RETCODE_PRECONDITION_NOT_MET) return Entity();  // exists: keeps its config
  return Entity(domain, "dds_create_domain(domain " + std::to_string(domain_id) + ")");
}
}  // namespace

Participant::Participant(dds_domainid_t domain_id, const std::string& config_xml)
    : domain_(makeDomain(domain_id, config_xml)),
      entity_(dds_create_participant(domain_id, nullptr, nullptr),
              "dds_create_participant(domain " + std::to_string(domain_id) + ")"),
      domain_id_(domain_id) {}

}  // namespace pats::comms
