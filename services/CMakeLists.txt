if(RIDANET_WITH_BUS)
  add_subdirectory(bus)
  add_subdirectory(kit)
  add_subdirectory(capsule)
  add_subdirectory(motor)
  add_subdirectory(navigator)
endif()
add_subdirectory(relay_station)  # its wire-stats mapping is DDS-free; the host needs the bus
