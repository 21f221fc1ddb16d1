# ctest -P script: installs the built project into a scratch prefix, then configures, builds and
# runs tests/install/consumer against it with find_package(attention4d COMPONENTS <COMPONENT>),
# the packages the component must not need forbidden.
# Inputs: BUILD_DIR, SOURCE_DIR, SCRATCH_DIR, COMPONENT, FORBIDDEN (packages, comma-separated),
# CONSUMER_LINK_FLAGS (a sanitizer build's runtimes).
file(REMOVE_RECURSE ${SCRATCH_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${SCRATCH_DIR}/prefix
                RESULT_VARIABLE result OUTPUT_QUIET)
if(result)
  message(FATAL_ERROR "cmake --install failed: ${result}")
endif()
set(forbid "")
string(REPLACE "," ";" FORBIDDEN "${FORBIDDEN}")
foreach(package IN LISTS FORBIDDEN)
  list(APPEND forbid -DCMAKE_DISABLE_FIND_PACKAGE_${package}=ON)
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/consumer -B ${SCRATCH_DIR}/build -G Ninja
                        -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${SCRATCH_DIR}/prefix -DA4D_COMPONENT=${COMPONENT} ${forbid}
                        "-DCMAKE_EXE_LINKER_FLAGS=${CONSUMER_LINK_FLAGS}"
                RESULT_VARIABLE result)
if(result)
  message(FATAL_ERROR "configuring the ${COMPONENT} consumer against the installed package failed (without: ${FORBIDDEN})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${SCRATCH_DIR}/build RESULT_VARIABLE result)
if(result)
  message(FATAL_ERROR "building the ${COMPONENT} consumer failed")
endif()
execute_process(COMMAND ${SCRATCH_DIR}/build/consumer RESULT_VARIABLE result OUTPUT_VARIABLE output)
message(STATUS "${output}")
if(result)
  message(FATAL_ERROR "the ${COMPONENT} consumer failed: ${output}")
endif()
