find_package(GTest REQUIRED)
include(GoogleTest)
add_library(a4d_rendered_grey STATIC rendered_grey.cpp)
target_link_libraries(a4d_rendered_grey PUBLIC attention4d::objects)
target_include_directories(a4d_rendered_grey PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(tag_test tag_test.cpp)
target_link_libraries(tag_test PRIVATE attention4d::objects a4d_rendered_grey a4d_test_support GTest::gtest_main opencv_core opencv_imgcodecs opencv_imgproc)
gtest_discover_tests(tag_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(object_scene_test object_scene_test.cpp)
target_link_libraries(object_scene_test PRIVATE attention4d::objects a4d_rendered_grey a4d_test_support GTest::gtest_main opencv_core)
gtest_discover_tests(object_scene_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(skinning_test skinning_test.cpp)
target_link_libraries(skinning_test PRIVATE attention4d::objects a4d_oracles a4d_test_support GTest::gtest_main)
target_include_directories(skinning_test PRIVATE ${PROJECT_SOURCE_DIR}/shaders/include)
gtest_discover_tests(skinning_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
