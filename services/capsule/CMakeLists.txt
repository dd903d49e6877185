add_executable(ridanet-capsule main.cpp)
target_link_libraries(ridanet-capsule PRIVATE ridanet_kit ridanet_bha ridanet_nav ridanet_relay fmt::fmt
                      nlohmann_json::nlohmann_json ridanet_warnings)
