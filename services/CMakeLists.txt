if(RIDANET_WITH_BUS)
  add_subdirectory(bus)
endif()
add_subdirectory(relay_station)  # its wire-stats mapping is DDS-free; the host needs the bus
