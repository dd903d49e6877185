# One gtest program per test_*.cpp.
file(GLOB TEST_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${TEST_SRCS})
  get_filename_component(stem ${src} NAME_WE)
  ridanet_add_test(bha_${stem} SOURCES ${src} LIBS ridanet_bha LABELS bha)
endforeach()
