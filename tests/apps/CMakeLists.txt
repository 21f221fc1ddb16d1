find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(process_test process_test.cpp)
target_link_libraries(process_test PRIVATE a4d_pipeline attention4d::recordings a4d_test_support GTest::gtest_main ZLIB::ZLIB nlohmann_json::nlohmann_json
  opencv_core opencv_imgproc opencv_videoio)
target_compile_definitions(process_test PRIVATE A4D_CLI="$<TARGET_FILE:a4d>")
add_dependencies(process_test a4d)
gtest_discover_tests(process_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
