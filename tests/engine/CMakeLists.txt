find_package(GTest REQUIRED)

add_library(a4d_test_support STATIC test_support.cpp)
target_link_libraries(a4d_test_support PUBLIC attention4d::engine GTest::gtest PRIVATE ZLIB::ZLIB)
target_include_directories(a4d_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(a4d_test_support PUBLIC A4D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(a4d_test_support PRIVATE A4D_NODE="${A4D_NODE}" A4D_GLTF_VALIDATOR_MODULES="${A4D_GLTF_VALIDATOR_MODULES}"
  A4D_VALIDATE_GLTF_SCRIPT="${PROJECT_SOURCE_DIR}/tests/tools/validate_gltf.js")

# One executable per test file; ctest runs each test case separately (gtest_discover_tests),
# so a failure names its test and the suite runs in parallel on CI's two cores.
function(a4d_engine_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE a4d_test_support a4d_oracles GTest::gtest_main ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/shaders/include)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

include(GoogleTest)
a4d_engine_test(analytic_render_test)
a4d_engine_test(external_device_test)
a4d_engine_test(gltf_loader_test nlohmann_json::nlohmann_json)
a4d_engine_test(engine_units_test nlohmann_json::nlohmann_json)
a4d_engine_test(fault_injection_test)
a4d_engine_test(png_encoder_test opencv_imgcodecs opencv_imgproc)
a4d_engine_test(cli_test nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE A4D_CLI="$<TARGET_FILE:a4d>")
add_dependencies(cli_test a4d)
a4d_engine_test(procedural_figure_test)
a4d_engine_test(skinned_gltf_export_test)
