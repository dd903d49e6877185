# The bus: vendor-neutral API (this folder) over two backends (cyclone/, fast/). Each backend is
# its own object library because both vendors' generated headers are named ridanet.h.
file(GLOB BUS_CYCLONE_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cyclone/*.cpp)
add_library(ridanet_bus_cyclone OBJECT ${BUS_CYCLONE_SRCS})
target_include_directories(ridanet_bus_cyclone PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/gen)
target_link_libraries(ridanet_bus_cyclone PRIVATE ridanet_types ridanet_idl_cyclone fmt::fmt
                      ridanet_warnings)
# idlc's output lands in the build folder root; make it findable as "ridanet.h".
target_include_directories(ridanet_bus_cyclone PRIVATE ${CMAKE_BINARY_DIR}/idl)

file(GLOB BUS_FAST_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fast/*.cpp)
if(NOT BUS_FAST_SRCS)
  message(FATAL_ERROR "services/bus/fast/ has no sources: the Fast DDS backend is missing")
endif()
add_library(ridanet_bus_fast OBJECT ${BUS_FAST_SRCS})
target_include_directories(ridanet_bus_fast PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/gen)
target_link_libraries(ridanet_bus_fast PRIVATE ridanet_types ridanet_idl_fast fmt::fmt
                      ridanet_warnings)

add_library(ridanet_bus STATIC participant.cpp network_profile.cpp discovery_scope.cpp bind_report.cpp
            serialized.cpp security_files.cpp security_material.cpp
            $<TARGET_OBJECTS:ridanet_bus_cyclone> $<TARGET_OBJECTS:ridanet_bus_fast>)
target_include_directories(ridanet_bus PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ridanet_bus PUBLIC ridanet_types Threads::Threads
                      PRIVATE CycloneDDS::ddsc ridanet_idl_fast tomlplusplus::tomlplusplus
                      fmt::fmt ridanet_warnings)
