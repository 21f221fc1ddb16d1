cmake_minimum_required(VERSION 3.25)
project(attention4d VERSION 0.1.0 DESCRIPTION "Spatio-temporal gaze mapping onto a changing 3D world" LANGUAGES C CXX ASM)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Sources compiled eight to a translation unit: most of a file's compile time here is parsing
# Eigen, OpenCV and Ceres headers, so a build takes a fraction of the time (the release build of
# the recordings library on 2 cores: 251 s of compiler time file by file, 81 s in unity batches).
# -DCMAKE_UNITY_BUILD=OFF builds file by file (what a sanitizer report or an IDE may prefer).
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# a4d lands at build/a4d, where the README says it is.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

option(A4D_BUILD_TESTS "Build the GoogleTest suite" ON)
# `scripts/test --sanitize`: AddressSanitizer and UndefinedBehaviorSanitizer on every target of
# the project (the Vulkan driver and other system libraries stay as Debian built them). Any UB
# report aborts the program, so that a test fails on it instead of printing and passing.
option(A4D_SANITIZE "Build with -fsanitize=address,undefined" OFF)
# `scripts/fuzz`: the libFuzzer harnesses of tests/fuzz (clang only), built with the sanitizers;
# the readers they drive carry libFuzzer's coverage instrumentation (tests/fuzz/CMakeLists.txt).
option(A4D_FUZZ "Build the libFuzzer harnesses (clang)" OFF)
# The Python module (python/): on where pybind11, Python's headers and numpy are found.
option(A4D_PYTHON "Build the Python module when pybind11 is found" ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(cmake/EmbedShaders.cmake)
include(cmake/EmbedFiles.cmake)
include(cmake/Module.cmake)

find_package(Vulkan 1.3 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(CLI11 REQUIRED)
find_library(A4D_STB_LIBRARY NAMES stb REQUIRED)
find_path(A4D_STB_INCLUDE_DIR NAMES stb_image_write.h PATH_SUFFIXES stb REQUIRED)
find_package(ZLIB REQUIRED)
# meshoptimizer: simplified copies of large maps for renders that need only an image (engine/mesh_lod)
find_package(meshoptimizer REQUIRED)
# Assimp: maps as OBJ + MTL + atlases and PLY with vertex colours (pipeline/mesh_file_loader)
find_package(assimp REQUIRED)
# Only the libraries a binary uses become its own dependencies (Debian's gcc does this by default,
# clang does not): Assimp's libdraco carries a copy of tinygltf of another version with the same
# symbols, and named directly before libtinygltf it took the engine's glTF loader over ("one or
# more FS callback not set" on every .glb). Loaded as Assimp's dependency it comes after.
add_link_options(LINKER:--as-needed)
find_package(Threads REQUIRED)
find_package(Ceres 2 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d videoio)
find_package(embree 3 REQUIRED)
find_package(TIFF REQUIRED)
find_package(apriltag 3 REQUIRED)

add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)
if(A4D_SANITIZE OR A4D_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(A4D_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "A4D_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
endif()

if(A4D_BUILD_TESTS)
  enable_testing()  # before the modules: python/ registers its pytest suite with ctest
endif()

# Modules in dependency order (each after the ones it links; the package's config file relies on it).
add_subdirectory(shaders)
add_subdirectory(engine/core)
add_subdirectory(engine)
add_subdirectory(recordings)
add_subdirectory(localization)
add_subdirectory(gaze)
add_subdirectory(objects)
add_subdirectory(pipeline)
add_subdirectory(benchmarks)
add_subdirectory(apps)
if(A4D_PYTHON)
  # Debian's interpreter, the one python3-numpy, -pandas and -pytest are installed for (a python3
  # earlier on the PATH, e.g. pyenv's, would not see them); -DPython3_EXECUTABLE=… picks another.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG)
  if(Python3_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "attention4d: no Python module (pybind11 or Python's headers not found: apt-get install python3-dev python3-pybind11)")
  endif()
endif()

if(A4D_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(A4D_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Installable package: find_package(attention4d [COMPONENTS …]) → attention4d::engine, …, one
# component per module (cmake/attention4dConfig.cmake.in).
get_property(a4d_components GLOBAL PROPERTY A4D_COMPONENTS)
set(A4D_COMPONENT_GRAPH "set(_a4d_all_components ${a4d_components})")
foreach(component IN LISTS a4d_components)
  get_property(needs GLOBAL PROPERTY A4D_COMPONENT_${component}_NEEDS)
  string(APPEND A4D_COMPONENT_GRAPH "\nset(_a4d_needs_${component} ${needs})")
endforeach()
configure_package_config_file(cmake/attention4dConfig.cmake.in ${PROJECT_BINARY_DIR}/attention4dConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/attention4d)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/attention4dConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/attention4dConfig.cmake ${PROJECT_BINARY_DIR}/attention4dConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/attention4d)
