find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(imu_readers_test imu_readers_test.cpp)
target_link_libraries(imu_readers_test PRIVATE attention4d::recordings a4d_test_support ZLIB::ZLIB GTest::gtest_main)
gtest_discover_tests(imu_readers_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(recording_readers_test recording_readers_test.cpp)
target_link_libraries(recording_readers_test PRIVATE attention4d::recordings a4d_test_support ZLIB::ZLIB GTest::gtest_main)
gtest_discover_tests(recording_readers_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(event_readers_test event_readers_test.cpp)
target_link_libraries(event_readers_test PRIVATE attention4d::recordings a4d_test_support GTest::gtest_main)
gtest_discover_tests(event_readers_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
