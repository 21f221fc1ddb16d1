# The attention4d Python module: the same library, from Python, with numpy arrays and pandas
# DataFrames. The extension (_attention4d) and the package around it (attention4d/, conversion
# only) land in build/python/attention4d/, so PYTHONPATH=build/python finds them;
# `cmake --install` puts them into PREFIX/lib/python3.X/dist-packages (docs/python.md).
pybind11_add_module(attention4d_python MODULE
  src/module.cpp
  src/background_run.cpp
  src/json_conversion.cpp
  src/pose_conversion.cpp
  src/process_bindings.cpp
  src/recording_bindings.cpp
  src/render_bindings.cpp
  src/study_bindings.cpp
  src/truth_bindings.cpp)
set(A4D_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/attention4d)
set_target_properties(attention4d_python PROPERTIES OUTPUT_NAME _attention4d LIBRARY_OUTPUT_DIRECTORY ${A4D_PYTHON_PACKAGE_DIR})
target_link_libraries(attention4d_python PRIVATE attention4d::pipeline)

# The package's Python files, copied beside the extension whenever they change.
set(python_files attention4d/__init__.py attention4d/study.py attention4d/tables.py)
foreach(file IN LISTS python_files)
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/python/${file}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${file} ${PROJECT_BINARY_DIR}/python/${file}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  list(APPEND copied ${PROJECT_BINARY_DIR}/python/${file})
endforeach()
add_custom_target(attention4d_python_files ALL DEPENDS ${copied})
add_dependencies(attention4d_python attention4d_python_files)

set(A4D_PYTHON_INSTALL_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages/attention4d)
install(TARGETS attention4d_python LIBRARY DESTINATION ${A4D_PYTHON_INSTALL_DIR})
install(FILES ${python_files} DESTINATION ${A4D_PYTHON_INSTALL_DIR})

if(A4D_BUILD_TESTS)
  # The pytest suite (python/tests) as one ctest test, on the module just built.
  add_test(NAME Python.pytest COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(Python.pytest PROPERTIES TIMEOUT 900 COST 100  # started early, as tests/CMakeLists.txt says of LONG
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;A4D_CLI=$<TARGET_FILE:a4d>;A4D_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
