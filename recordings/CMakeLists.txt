# Readers of eye-tracker recordings and writers of outputs. Uses no Vulkan: it links the engine
# for a4d::Error only, and localization for the sensor sample types it converts into.
a4d_module(recordings
  SOURCES
    src/csv_rows.cpp
    src/event_readers.cpp
    src/gaze_readers.cpp
    src/gzip_lines.cpp
    src/recording_folder.cpp
    src/imu_readers.cpp
    src/tobii_writer.cpp
    src/trajectory_error.cpp
    src/tum_trajectory.cpp
  PUBLIC attention4d::localization attention4d::engine
  PRIVATE ZLIB::ZLIB $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
