# Readers of eye-tracker recordings and writers of outputs. Uses no Vulkan: it links the engine
# for a4d::Error only, and localization for the sensor sample types it converts into.
add_library(attention4d_recordings STATIC
  src/gzip_lines.cpp
  src/imu_readers.cpp
  src/tum_trajectory.cpp
)
add_library(attention4d::recordings ALIAS attention4d_recordings)
set_target_properties(attention4d_recordings PROPERTIES EXPORT_NAME recordings OUTPUT_NAME attention4d_recordings)
target_include_directories(attention4d_recordings PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(attention4d_recordings
  PUBLIC attention4d::localization attention4d::engine
  PRIVATE ZLIB::ZLIB $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_compile_features(attention4d_recordings PUBLIC cxx_std_20)
install(TARGETS attention4d_recordings EXPORT attention4dTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
