#include "services/bus/discovery_scope.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace ridanet::bus {

// RTPS 2.2 9.6.1.1: the metatraffic unicast offset d1.
constexpr int32_t kOffsetD1 = 10;

DiscoveryScope DiscoveryScope::fixed(int32_t index, std::vector<int32_t> peers) {
  DiscoveryScope s;
  s.participant_index = index;
  s.peer_indices = std::move(peers);
  return s;
}

std::vector<int32_t> DiscoveryScope::announce_to(const NetworkProfile& profile) const {
  std::vector<int32_t> out;
  if (is_tool()) {
    for (int32_t i = 0; i < profile.max_participants_per_host; ++i) out.push_back(i);
    return out;
  }
  for (int32_t i = 0; i < kToolIndices; ++i) out.push_back(i);
  out.insert(out.end(), peer_indices.begin(), peer_indices.end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  out.erase(std::remove(out.begin(), out.end(), participant_index), out.end());
  return out;
}

std::string DiscoveryScope::validate(const NetworkProfile& profile) const {
  if (profile.max_participants_per_host <= kToolIndices)
    return fmt::format(
        "max_participants_per_host {} leaves no index above the {} reserved for tools",
        profile.max_participants_per_host, kToolIndices);
  if (is_tool()) return {};
  if (participant_index < kToolIndices || participant_index >= profile.max_participants_per_host)
    return fmt::format(
        "participant index {} is outside {}..{} (below {}: tools; the top from "
        "max_participants_per_host); raise max_participants_per_host for a longer string",
        participant_index, kToolIndices, profile.max_participants_per_host - 1, kToolIndices);
  for (const auto i : peer_indices)
    if (i < 0 || i >= profile.max_participants_per_host)
      return fmt::format("peer index {} is outside 0..{} (max_participants_per_host)", i,
                         profile.max_participants_per_host - 1);
  return {};
}

std::string DiscoveryScope::describe() const {
  if (is_tool())
    return fmt::format("tool (index below {}, announces to every index)", kToolIndices);
  return fmt::format("index {}, announces to {} tool indices + {} peers", participant_index,
                     kToolIndices, peer_indices.size());
}

int32_t discovery_unicast_port(const NetworkProfile& profile, int32_t domain_id, int32_t index) {
  return profile.port_base + profile.domain_gain * domain_id + kOffsetD1 +
         profile.participant_gain * index;
}

}  // namespace ridanet::bus
