# CLI tests: each test_*.cpp runs the built ridanet binary (RIDANET_BIN_DIR) as a user would.
file(GLOB TEST_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# Tests of the CLI's pure parts compile the part itself instead (rules below).
list(FILTER TEST_SRCS EXCLUDE REGEX "/test_(measure_view|sweep_plot|verify_command|nav_increments)\\.cpp$")
if(NOT RIDANET_WITH_BUS)  # `ridanet up` is built with the bus only
  list(FILTER TEST_SRCS EXCLUDE REGEX "/test_up_virtual\\.cpp$")
endif()
foreach(src ${TEST_SRCS})
  get_filename_component(stem ${src} NAME_WE)
  ridanet_add_test(tools_${stem} SOURCES ${src} LIBS nlohmann_json::nlohmann_json LABELS tools)
  add_dependencies(tools_${stem} ridanet)
endforeach()

# ridanet measure's table and summary, and ridanet sweep's CSV and SVG writers.
ridanet_add_test(tools_test_measure_view
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_measure_view.cpp
          ${CMAKE_SOURCE_DIR}/tools/ridanet/measure_view.cpp
  LIBS ridanet_types ridanet_wire_stats nlohmann_json::nlohmann_json fmt::fmt LABELS tools)
ridanet_add_test(tools_test_sweep_plot
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_plot.cpp
          ${CMAKE_SOURCE_DIR}/tools/ridanet/sweep_plot.cpp
  LIBS nlohmann_json::nlohmann_json fmt::fmt LABELS tools)

# ridanet verify, run as a user would, on logs the test writes with bha/sample_log.hpp.
ridanet_add_test(tools_test_verify_command
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_verify_command.cpp
  LIBS ridanet_bha nlohmann_json::nlohmann_json LABELS tools)
add_dependencies(tools_test_verify_command ridanet)

# `ridanet nav --format increments` against the online navigator run in the test itself.
ridanet_add_test(tools_test_nav_increments
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_nav_increments.cpp
  LIBS ridanet_nav nlohmann_json::nlohmann_json LABELS tools nav)
add_dependencies(tools_test_nav_increments ridanet)
