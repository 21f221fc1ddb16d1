# Independent oracles for the tests. The Embree scene they also use lives
# in gaze/ (attention4d/gaze/embree_scene.hpp): the feature baseline casts gaze rays with it.
add_library(a4d_oracles STATIC brute_force_ray_caster.cpp)
target_include_directories(a4d_oracles PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(a4d_oracles PUBLIC attention4d::engine attention4d::gaze)
