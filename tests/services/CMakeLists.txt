# Service-level tests: whole strings launched with `ridanet up`, each gtest case inside its own
# private network namespace (tests/bus/netns_exec.sh). They run in real time, so they run alone
# (RUN_SERIAL): a starved station answers late and the model counts it as a lost ACK.
foreach(name drill_string drilling goodput_against_hops whole_system string_scale faults motor)
  set(t services_test_${name})
  add_executable(${t} test_${name}.cpp)
  target_include_directories(${t} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(${t} PRIVATE RIDANET_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                                          RIDANET_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(${t} PRIVATE ridanet_bus ridanet_kit nlohmann_json::nlohmann_json GTest::gtest
                                     GTest::gtest_main ridanet_warnings)
  set_target_properties(${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests
                                        CROSSCOMPILING_EMULATOR
                                        ${CMAKE_SOURCE_DIR}/tests/bus/netns_exec.sh)
  add_dependencies(${t} ridanet ridanet-relay ridanet-capsule ridanet-motor ridanet-navigator)
  gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "services;dds" TIMEOUT 300 RUN_SERIAL TRUE)
endforeach()

target_link_libraries(services_test_motor PRIVATE ridanet_bha)  # signs its commands

# A string across three "hosts" (network namespaces on a bridge) inside the test's own sandbox
# (tests/support/hosts_sandbox.sh 3): each gtest case gets a fresh one.
set(t services_test_hosts_string)
add_executable(${t} test_hosts_string.cpp)
target_include_directories(${t} PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(${t} PRIVATE RIDANET_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                                        RIDANET_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(${t} PRIVATE ridanet_bus ridanet_kit nlohmann_json::nlohmann_json GTest::gtest
                                   GTest::gtest_main ridanet_warnings)
set_target_properties(${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests
                                      CROSSCOMPILING_EMULATOR
                                      "${CMAKE_SOURCE_DIR}/tests/support/hosts_sandbox.sh;3")
add_dependencies(${t} ridanet ridanet-relay wire_tap)
gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS "services;dds;hosts" TIMEOUT 150 RUN_SERIAL TRUE)

# The BHA's live packets at their own model time: DDS-free, header-only.
add_executable(services_test_timed_packets test_timed_packets.cpp)
target_include_directories(services_test_timed_packets PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(services_test_timed_packets PRIVATE ridanet_relay GTest::gtest GTest::gtest_main
                      ridanet_warnings)
set_target_properties(services_test_timed_packets PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                             ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(services_test_timed_packets PROPERTIES LABELS "services")

# DDS-free pieces of the relay host, built from their own sources (or header-only): a
# neighbour's liveliness against its samples, pace real in steps.
function(ridanet_services_unit_test stem)
  add_executable(services_test_${stem} test_${stem}.cpp ${ARGN})
  target_include_directories(services_test_${stem} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(services_test_${stem} PRIVATE GTest::gtest GTest::gtest_main
                        ridanet_warnings)
  set_target_properties(services_test_${stem} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                         ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(services_test_${stem} PROPERTIES LABELS "services")
endfunction()
ridanet_services_unit_test(neighbour_liveliness
                           ${CMAKE_SOURCE_DIR}/services/relay_station/neighbour_liveliness.cpp)
ridanet_services_unit_test(pace_step)

# The radio's control packets and the relay's words for a dropped payload: DDS-free, but
# compiled into the relay host.
foreach(stem control_packets payload_description)
  add_executable(services_test_${stem} test_${stem}.cpp)
  target_include_directories(services_test_${stem} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(services_test_${stem} PRIVATE ridanet_station_host GTest::gtest
                        GTest::gtest_main ridanet_warnings)
  set_target_properties(services_test_${stem} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                         ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(services_test_${stem} PROPERTIES LABELS "services")
endforeach()
