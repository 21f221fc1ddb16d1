# Readers of eye-tracker recordings (one file per device's layout, behind recording.hpp's
# interface) and writers of outputs. Uses no Vulkan: it stands on the core alone.
a4d_module(recordings
  SOURCES
    src/camera_file.cpp
    src/csv_rows.cpp
    src/event_readers.cpp
    src/gaze_readers.cpp
    src/gzip_lines.cpp
    src/json_line_fields.cpp
    src/metadata_fields.cpp
    src/mp4_frame_times.cpp
    src/recording.cpp
    src/pupil_cloud_recording.cpp
    src/tobii_g2_recording.cpp
    src/tobii_g2_streams.cpp
    src/tobii_g2_writer.cpp
    src/neon_native_recording.cpp
    src/neon_streams.cpp
    src/pupil_player_recording.cpp
    src/tobii_g3_recording.cpp
    src/imu_readers.cpp
    src/tobii_writer.cpp
    src/trajectory_error.cpp
    src/tum_trajectory.cpp
  COMPONENTS core
  PRIVATE ZLIB::ZLIB $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
