add_executable(ridanet-motor main.cpp)
target_link_libraries(ridanet-motor PRIVATE ridanet_kit ridanet_bha ridanet_nav ridanet_relay fmt::fmt
                      nlohmann_json::nlohmann_json ridanet_warnings)
