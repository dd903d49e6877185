# The engine's counters as the wire reports them (DDS-free: the CLI's virtual air uses it too).
add_library(ridanet_wire_stats STATIC wire_stats.cpp)
target_include_directories(ridanet_wire_stats PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ridanet_wire_stats PUBLIC ridanet_relay PRIVATE ridanet_warnings)
if(NOT RIDANET_WITH_BUS)
  return()
endif()
# ridanet-relay: the relay-station participants (thin wiring of relay/station.hpp to the bus).
add_library(ridanet_station_host STATIC station_host.cpp station_air.cpp control_packets.cpp
            synthetic_load.cpp bha_bridge.cpp surface_bridge.cpp station_discovery.cpp
            neighbour_liveliness.cpp payload_description.cpp)
target_include_directories(ridanet_station_host PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ridanet_station_host PUBLIC ridanet_bus ridanet_kit ridanet_bha ridanet_relay
                      ridanet_wire_stats fmt::fmt PRIVATE ridanet_warnings)
add_executable(ridanet-relay main.cpp)
target_link_libraries(ridanet-relay PRIVATE ridanet_station_host CLI11::CLI11 ridanet_warnings)
