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

add_executable(attention_export_test attention_export_test.cpp)
target_link_libraries(attention_export_test PRIVATE attention4d::gaze a4d_test_support GTest::gtest_main opencv_core opencv_imgcodecs)
gtest_discover_tests(attention_export_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(fixation_filter_test fixation_filter_test.cpp)
target_link_libraries(fixation_filter_test PRIVATE attention4d::gaze attention4d::recordings a4d_test_support GTest::gtest_main)
gtest_discover_tests(fixation_filter_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(aoi_metrics_test aoi_metrics_test.cpp)
target_link_libraries(aoi_metrics_test PRIVATE attention4d::gaze attention4d::recordings a4d_test_support GTest::gtest_main)
gtest_discover_tests(aoi_metrics_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(gaze_hits_writer_test gaze_hits_writer_test.cpp)
target_link_libraries(gaze_hits_writer_test PRIVATE attention4d::gaze attention4d::recordings a4d_test_support GTest::gtest_main)
gtest_discover_tests(gaze_hits_writer_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(embree_gaze_caster_test embree_gaze_caster_test.cpp)
target_link_libraries(embree_gaze_caster_test PRIVATE attention4d::gaze a4d_test_support GTest::gtest_main)
gtest_discover_tests(embree_gaze_caster_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
