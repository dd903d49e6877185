// Where a participant's DDS traffic may go. The bus turns this into each vendor's network
// configuration in code and never lets a vendor fall back to its defaults (which multicast on
// every interface here: ../shared/DDS-NOTES.md, "Discovery and the network").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "services/bus/security_files.hpp"

namespace ridanet::bus {

struct NetworkProfile {
  std::string name = "loopback";
  // The one interface DDS may use, by IPv4 address.
  std::string interface_address = "127.0.0.1";
  // Unicast discovery peers (no multicast anywhere).
  std::vector<std::string> peers = {"127.0.0.1"};
  // Participants expected per host: sizes Cyclone's MaxAutoParticipantIndex and Fast's
  // maxInitialPeersRange (defaults 9 and 4 lose participants: DDS-NOTES).
  int32_t max_participants_per_host = 512;
  // Port mapping shared by both vendors (RTPS 9.6.1.1: PB + DG*domain + d0/d1 + PG*index).
  // DG is raised from the default 250 so 512 participant indices of one domain never reach the
  // next domain's ports; with PB 7400 this leaves domain ids 0..28.
  int32_t port_base = 7400;
  int32_t domain_gain = 2000;
  int32_t participant_gain = 2;
  // Participant lease: how long a killed process stays "alive" to the others.
  double participant_lease_s = 10.0;
  // DDS Security (Fast DDS only; off by default). Not read from the profile file: the launcher
  // generates it per run (tools/ridanet/security_material.hpp).
  SecurityFiles security;

  // The default: loopback only, sized for >= 500 participants.
  static NetworkProfile loopback();
  // A multi-host profile from deploy/profiles/*.toml. Throws std::runtime_error naming
  // file:line and the key when the file is wrong.
  static NetworkProfile from_file(const std::string& path);

  // The highest domain id whose ports stay below 65535 with this mapping.
  int32_t max_domain_id() const;
  // True when the profile can only ever reach loopback addresses.
  bool loopback_only() const;
  // Empty when usable, else what is wrong (checked before any participant is created).
  std::string validate() const;
};

}  // namespace ridanet::bus
