# A Vulkan application outside the attention4d tree that uses the installed package, as a user would.
cmake_minimum_required(VERSION 3.25)
project(attention4d_consumer LANGUAGES CXX)
find_package(attention4d REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE attention4d::engine attention4d::localization attention4d::recordings)
