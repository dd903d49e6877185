# Bus tests. Every test that creates a participant runs inside a private network namespace
# (netns_exec.sh: unshare -n, lo up) so no DDS traffic can leave the machine; ctest runs each
# gtest case in its own namespace, which also keeps parallel cases apart.
set(NETNS ${CMAKE_CURRENT_SOURCE_DIR}/netns_exec.sh)

add_executable(bus_peer bus_peer.cpp)
target_include_directories(bus_peer PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(bus_peer PRIVATE ridanet_bus CLI11::CLI11 ridanet_warnings)
set_target_properties(bus_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

ridanet_add_test(bus_test_network_profile SOURCES test_network_profile.cpp
                 LIBS ridanet_bus fmt::fmt LABELS bus)

foreach(stem test_round_trip test_cross_vendor test_qos_events test_security)
  add_executable(bus_${stem} ${stem}.cpp)
  target_include_directories(bus_${stem} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(bus_${stem} PRIVATE RIDANET_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  target_link_libraries(bus_${stem} PRIVATE ridanet_bus GTest::gtest GTest::gtest_main
                        ridanet_warnings)
  set_target_properties(bus_${stem} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests
                        CROSSCOMPILING_EMULATOR ${NETNS})
  add_dependencies(bus_${stem} bus_peer)
  gtest_discover_tests(bus_${stem} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "bus;dds" TIMEOUT 120
                       RUN_SERIAL TRUE)
endforeach()
