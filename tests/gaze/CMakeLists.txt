find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(gaze_hit_test gaze_hit_test.cpp)
target_link_libraries(gaze_hit_test PRIVATE attention4d::gaze a4d_test_support a4d_oracles GTest::gtest_main)
gtest_discover_tests(gaze_hit_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(foveal_attention_test foveal_attention_test.cpp)
target_link_libraries(foveal_attention_test PRIVATE attention4d::gaze a4d_test_support GTest::gtest_main)
gtest_discover_tests(foveal_attention_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(aoi_labels_test aoi_labels_test.cpp)
target_link_libraries(aoi_labels_test PRIVATE attention4d::gaze a4d_test_support GTest::gtest_main opencv_core opencv_imgcodecs)
gtest_discover_tests(aoi_labels_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
