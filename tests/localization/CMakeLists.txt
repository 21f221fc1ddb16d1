find_package(GTest REQUIRED)
include(GoogleTest)

add_library(a4d_localization_test_support STATIC synthetic_motion.cpp euroc_scenario.cpp camera_effects.cpp)
target_include_directories(a4d_localization_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(a4d_localization_test_support PUBLIC attention4d::localization attention4d::recordings a4d_test_support)

function(a4d_localization_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE a4d_localization_test_support a4d_test_support GTest::gtest_main ${ARGN})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

a4d_localization_test(error_state_filter_test)
a4d_localization_test(euroc_test)
a4d_localization_test(nid_test)
a4d_localization_test(nid_tracker_test)
a4d_localization_test(feature_localizer_test)
a4d_localization_test(live_frame_test opencv_core opencv_calib3d)
