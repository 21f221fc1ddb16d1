# Camera pose over time: the IMU error-state filter now; the C* NID tracker joins it (issue 3).
add_library(attention4d_localization STATIC
  src/error_state_filter.cpp
  src/still_interval.cpp
  src/visual_measurement.cpp
)
add_library(attention4d::localization ALIAS attention4d_localization)
set_target_properties(attention4d_localization PROPERTIES EXPORT_NAME localization OUTPUT_NAME attention4d_localization)
target_include_directories(attention4d_localization PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(attention4d_localization PUBLIC Eigen3::Eigen)
target_compile_features(attention4d_localization PUBLIC cxx_std_20)
install(TARGETS attention4d_localization EXPORT attention4dTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
