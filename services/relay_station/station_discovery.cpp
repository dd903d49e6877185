#include "services/relay_station/station_discovery.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

namespace ridanet::station {

int32_t station_participant_index(int station_index) {
  return bus::DiscoveryScope::kToolIndices + station_index;
}

bus::DiscoveryScope station_scope(const relay::StationConfig& station) {
  std::vector<int32_t> peers;
  for (const auto& n : station.neighbours) peers.push_back(station_participant_index(n.index));
  return bus::DiscoveryScope::fixed(station_participant_index(station.index), std::move(peers));
}

bus::DiscoveryScope process_scope(const std::vector<relay::StationConfig>& hosted) {
  if (hosted.empty()) throw std::invalid_argument("process_scope: no hosted stations");
  std::set<int> here;
  for (const auto& s : hosted) here.insert(s.index);
  std::set<int32_t> peers;
  for (const auto& s : hosted)
    for (const auto& n : s.neighbours)
      if (here.count(n.index) == 0) peers.insert(station_participant_index(n.index));
  return bus::DiscoveryScope::fixed(station_participant_index(*here.begin()),
                                    std::vector<int32_t>(peers.begin(), peers.end()));
}

}  // namespace ridanet::station
