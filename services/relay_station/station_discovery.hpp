// The discovery scope of a relay process's stations (services/bus/discovery_scope.hpp): a
// station is at participant index kToolIndices + its string position and announces itself to
// its radio neighbours' indices (and, always, the tools'). What one participant per station
// then costs grows with the neighbours, not with the string.
#pragma once

#include <vector>

#include "relay/station_config.hpp"
#include "services/bus/discovery_scope.hpp"

namespace ridanet::station {

// The index of station `station_index`'s participant.
int32_t station_participant_index(int station_index);

// One station's own participant: its index, its neighbours' indices.
bus::DiscoveryScope station_scope(const relay::StationConfig& station);

// One participant (or one Cyclone domain) for all of `hosted`: the index of the first hosted
// station, announcing to every neighbour of a hosted station that is not hosted here. A Cyclone
// process's participants share one domain and so one index and one peer list; a neighbour that
// is not at one of the listed indices still finds it by its own announcements, which are
// answered.
bus::DiscoveryScope process_scope(const std::vector<relay::StationConfig>& hosted);

}  // namespace ridanet::station
