// Whom a participant announces itself to (SPDP), and under which RTPS participant index. With
// unicast peers and no port, both vendors send every announcement to every index of the peer
// range: discovery then grows with participants x range, and each pair of participants that
// found each other runs endpoint discovery, so a string of N stations did N^2 work whether or
// not two stations can ever hear each other (DDS-NOTES: 400 Cyclone participants 238 s, 100 Fast
// participants never). A station instead takes a fixed index and announces itself to its radio
// neighbours' indices and to the tool range; a tool announces itself to every index, so tools
// (launcher, monitor, recorder, measure, services) still discover every station.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "services/bus/network_profile.hpp"

namespace ridanet::bus {

struct DiscoveryScope {
  // Indices 0..kToolIndices-1 belong to tools; every fixed-index participant announces itself to
  // all of them. 16: a run has the launcher, up to three services (motor, capsule, navigator) and
  // a handful of tools started by hand (monitor, record, measure, command).
  static constexpr int32_t kToolIndices = 16;

  // -1: a tool (the first free index below kToolIndices, announcing to every index).
  int32_t participant_index = -1;
  // Fixed-index participants only: the indices it announces itself to besides the tool range.
  std::vector<int32_t> peer_indices;

  static DiscoveryScope tool() { return {}; }
  // A participant at `index` that announces itself to `peers` and to the tool range.
  static DiscoveryScope fixed(int32_t index, std::vector<int32_t> peers);

  bool is_tool() const { return participant_index < 0; }
  // The indices this participant sends SPDP to (sorted, unique, never its own).
  std::vector<int32_t> announce_to(const NetworkProfile& profile) const;
  // Empty when usable with `profile`, else what is wrong.
  std::string validate(const NetworkProfile& profile) const;
  // For errors and doctor: "tool" or "index 17, announces to 16 tool indices + 3 peers".
  std::string describe() const;
  bool operator==(const DiscoveryScope&) const = default;
};

// The metatraffic (discovery) unicast port of participant `index` in `domain_id`: RTPS 2.2
// 9.6.1.1, PB + DG*domain + d1 + PG*index with d1 = 10 (both vendors' default offset).
int32_t discovery_unicast_port(const NetworkProfile& profile, int32_t domain_id, int32_t index);

}  // namespace ridanet::bus
