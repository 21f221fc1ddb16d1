# An application outside the attention4d tree that uses the installed package, as a user would:
# one program per component, each finding only the component it uses (A4D_COMPONENT). The
# install test forbids the packages a component must not need (CMAKE_DISABLE_FIND_PACKAGE_*), so
# a component that loads more than its own dependencies fails to configure here.
cmake_minimum_required(VERSION 3.25)
project(attention4d_consumer LANGUAGES CXX)
set(A4D_COMPONENT "engine" CACHE STRING "the component this consumer uses")
find_package(attention4d REQUIRED COMPONENTS ${A4D_COMPONENT})
add_executable(consumer ${A4D_COMPONENT}.cpp)
target_link_libraries(consumer PRIVATE attention4d::${A4D_COMPONENT})
