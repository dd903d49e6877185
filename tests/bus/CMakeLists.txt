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
ridanet_add_test(bus_test_discovery_scope SOURCES test_discovery_scope.cpp LIBS ridanet_bus
                 LABELS bus)

foreach(stem test_round_trip test_cross_vendor test_qos_events test_security test_bind_report)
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

# The wire between test "hosts" (tests/support/hosts_sandbox.sh): frame counter and tampering
# bump; and the two ends of the tampering test.
add_executable(wire_tap ${CMAKE_SOURCE_DIR}/tests/support/wire_tap.cpp)
target_link_libraries(wire_tap PRIVATE CLI11::CLI11 ridanet_warnings)
set_target_properties(wire_tap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_executable(secure_peer secure_peer.cpp)
target_include_directories(secure_peer PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(secure_peer PRIVATE ridanet_kit ridanet_bus CLI11::CLI11 ridanet_warnings)
set_target_properties(secure_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
# Each case in a fresh two-host sandbox whose hosts are joined only by the bump.
add_executable(bus_test_security_tamper test_security_tamper.cpp)
target_include_directories(bus_test_security_tamper PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(bus_test_security_tamper PRIVATE
                           RIDANET_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
target_link_libraries(bus_test_security_tamper PRIVATE ridanet_bus nlohmann_json::nlohmann_json
                      GTest::gtest GTest::gtest_main ridanet_warnings)
set_target_properties(bus_test_security_tamper PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests
                      CROSSCOMPILING_EMULATOR
                      "${CMAKE_SOURCE_DIR}/tests/support/hosts_sandbox.sh;--unbridged;2")
add_dependencies(bus_test_security_tamper wire_tap secure_peer)
gtest_discover_tests(bus_test_security_tamper DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS "bus;dds;security" TIMEOUT 120 RUN_SERIAL TRUE)
