# The Khronos glTF-Validator (npm), installed by scripts/setup into .tools/, checks every .glb the
# tests write (test::validate_gltf).
find_program(A4D_NODE node REQUIRED)
set(A4D_GLTF_VALIDATOR_MODULES "${PROJECT_SOURCE_DIR}/.tools/node_modules" CACHE PATH "node_modules holding gltf-validator")

find_package(GTest REQUIRED)
include(GoogleTest)

# a4d_test(<name> [LIBS <target>...] [TIMEOUT <s>]): one executable per test file, <name>.cpp,
# linked with the shared test support (validation on, the real data's location) and GoogleTest;
# ctest runs each test case on its own (gtest_discover_tests), so a failure names its test and the
# suite runs in parallel on CI's two cores.
# LONG: the executable's tests include end-to-end runs of a minute or more. CTest starts those
# first (COST) even in a fresh build without its timing history, as CI's is, so that the suite
# does not end on one long test with the other core idle.
function(a4d_test name)
  cmake_parse_arguments(ARG "LONG" "TIMEOUT" "LIBS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  set(cost 0)
  if(ARG_LONG)
    set(cost 100)
  endif()
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE a4d_test_support GTest::gtest_main ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/shaders/include)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT} COST ${cost})
endfunction()

add_subdirectory(oracles)
add_subdirectory(engine)
add_subdirectory(localization)
add_subdirectory(gaze)
add_subdirectory(objects)
add_subdirectory(recordings)
add_subdirectory(pipeline)
add_subdirectory(apps)

# The installed CMake package works for an application outside this tree, one component at a
# time, each without the packages it must not need. A sanitizer build's libraries need the
# sanitizers' runtimes in the consumer's link too.
set(consumer_link_flags "")
if(A4D_SANITIZE)
  set(consumer_link_flags "-fsanitize=address,undefined")
endif()
set(heavy_packages Ceres OpenCV embree apriltag TIFF)
set(forbidden_core Vulkan TinyGLTF ZLIB ${heavy_packages})
set(forbidden_engine ${heavy_packages})
set(forbidden_recordings Vulkan TinyGLTF ${heavy_packages})
set(forbidden_pipeline "")
foreach(component core engine recordings pipeline)
  string(REPLACE ";" "," forbidden "${forbidden_${component}}")
  add_test(NAME InstalledPackage.Component_${component}
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DSCRATCH_DIR=${PROJECT_BINARY_DIR}/install-test-${component} -DCOMPONENT=${component} "-DFORBIDDEN=${forbidden}"
                   -DCONSUMER_LINK_FLAGS=${consumer_link_flags} -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_and_consume.cmake)
  set_tests_properties(InstalledPackage.Component_${component} PROPERTIES TIMEOUT 600)
endforeach()
