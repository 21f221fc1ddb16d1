# Independent oracles shared by the tests and the benchmarks.
find_package(embree 3 REQUIRED)
add_library(a4d_oracles STATIC embree_scene.cpp brute_force_ray_caster.cpp)
target_include_directories(a4d_oracles PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(a4d_oracles PUBLIC attention4d::engine PRIVATE embree)
