# bha/: capsule and motor logic at the bottom-hole assembly, DDS-free (the capsule's record log,
# the stepper controller, authenticated motor commands). One concept per file; every .cpp here
# is part of the library.
find_package(OpenSSL REQUIRED)
file(GLOB BHA_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ridanet_bha STATIC ${BHA_SRCS})
target_include_directories(ridanet_bha PUBLIC ${CMAKE_SOURCE_DIR})
# ridanet_relay for its CRC-32 (ISO-HDLC), ridanet_nav for the stepper and encoder constants.
target_link_libraries(ridanet_bha PUBLIC ridanet_types ridanet_relay ridanet_nav fmt::fmt
                      PRIVATE OpenSSL::Crypto ridanet_warnings)
