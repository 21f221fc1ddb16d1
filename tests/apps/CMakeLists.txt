find_package(GTest REQUIRED)
include(GoogleTest)
add_library(a4d_cli_runner STATIC cli_runner.cpp)
target_include_directories(a4d_cli_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(a4d_cli_runner PRIVATE A4D_CLI="$<TARGET_FILE:a4d>")
add_dependencies(a4d_cli_runner a4d)

add_executable(process_test process_test.cpp)
target_link_libraries(process_test PRIVATE a4d_pipeline attention4d::recordings a4d_cli_runner a4d_test_support GTest::gtest_main ZLIB::ZLIB nlohmann_json::nlohmann_json
  opencv_core opencv_imgproc opencv_videoio)
target_compile_definitions(process_test PRIVATE A4D_CLI="$<TARGET_FILE:a4d>")
add_dependencies(process_test a4d)
gtest_discover_tests(process_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

add_executable(synth_test synth_test.cpp)
target_link_libraries(synth_test PRIVATE a4d_pipeline attention4d::recordings a4d_cli_runner a4d_test_support GTest::gtest_main nlohmann_json::nlohmann_json)
gtest_discover_tests(synth_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
