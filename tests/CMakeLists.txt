add_subdirectory(engine)
add_subdirectory(localization)
add_subdirectory(gaze)
add_subdirectory(objects)
add_subdirectory(recordings)
add_subdirectory(apps)

# The installed CMake package works for an application outside this tree.
add_test(NAME InstalledPackage.FindPackageAndRender
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DSCRATCH_DIR=${PROJECT_BINARY_DIR}/install-test -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_and_consume.cmake)
set_tests_properties(InstalledPackage.FindPackageAndRender PROPERTIES TIMEOUT 600)
