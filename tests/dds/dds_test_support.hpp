#pragma once
// What the dds tests share: one DDS domain of their own for the whole test binary (leased, so
// that concurrent test binaries never see each other), and participants that speak for a process.
#include <cstdint>
#include <string>

#include "swarm/dds/entity.hpp"
#include "swarm/runtime/process.hpp"

namespace swarm::dds_test {

inline const runtime::DomainLease kDomain;
inline const bool kDomainSet = (dds::set_default_domain(kDomain.domain()), true);

// A participant's options for process `identity` ("agent-3"), in a run of `agents` agents
// (0: unknown, ingress checks leave agent ids unbounded).
inline dds::ParticipantOptions as(const std::string& identity, std::uint32_t agents = 0) {
  dds::ParticipantOptions po;
  po.identity = identity;
  po.agents = agents;
  return po;
}

}  // namespace swarm::dds_test
