# The ridanet CLI: one file per sub-command (tools/ridanet/*_command.cpp), wired in main.cpp.
file(GLOB RIDANET_CLI_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ridanet/*.cpp)
if(NOT RIDANET_WITH_BUS)
  list(FILTER RIDANET_CLI_SRCS EXCLUDE REGEX "((doctor|up|measure|sweep|command)_command|run_watch|run_summary).cpp$")
endif()
add_executable(ridanet ${RIDANET_CLI_SRCS})
target_include_directories(ridanet PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(ridanet PRIVATE ridanet_relay ridanet_nav ridanet_bha ridanet_wire_stats
                      CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt ridanet_warnings)
if(RIDANET_WITH_BUS)
  target_link_libraries(ridanet PRIVATE ridanet_bus)
  target_compile_definitions(ridanet PRIVATE RIDANET_WITH_BUS=1)
  add_dependencies(ridanet ridanet-relay)  # `ridanet up` starts it
endif()
