# The service kit: what every ridanet process uses instead of its own copy (run control and the
# model clock, stop signals, catalogued endpoints, latest-by-key views).
add_library(ridanet_kit STATIC drilling_plan_options.cpp run_follower.cpp service_run.cpp network_options.cpp)
target_include_directories(ridanet_kit PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ridanet_kit PUBLIC ridanet_bus ridanet_nav CLI11::CLI11 Threads::Threads PRIVATE ridanet_warnings)
