# The Khronos glTF-Validator (npm), installed by scripts/setup into .tools/, checks every .glb the
# tests write (test::validate_gltf).
find_program(A4D_NODE node REQUIRED)
set(A4D_GLTF_VALIDATOR_MODULES "${PROJECT_SOURCE_DIR}/.tools/node_modules" CACHE PATH "node_modules holding gltf-validator")

add_subdirectory(engine)
add_subdirectory(localization)
add_subdirectory(gaze)
add_subdirectory(objects)
add_subdirectory(recordings)
add_subdirectory(apps)

# The installed CMake package works for an application outside this tree.
# A sanitizer build's libraries need the sanitizers' runtimes in the consumer's link too.
set(consumer_link_flags "")
if(A4D_SANITIZE)
  set(consumer_link_flags "-fsanitize=address,undefined")
endif()
add_test(NAME InstalledPackage.FindPackageAndRender
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DSCRATCH_DIR=${PROJECT_BINARY_DIR}/install-test -DCONSUMER_LINK_FLAGS=${consumer_link_flags}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_and_consume.cmake)
set_tests_properties(InstalledPackage.FindPackageAndRender PROPERTIES TIMEOUT 600)
