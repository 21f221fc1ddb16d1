# The stages of `a4d process` as a library (track_frames → map_gaze → copy_events, write_outputs),
# and the ground-truth tools behind `a4d synth` and `a4d eval`. The command line, the benchmarks
# and the tests all run this code.
a4d_module(pipeline
  SOURCES
    src/attention_files.cpp
    src/inspect.cpp
    src/map_gaze.cpp
    src/mesh_file_loader.cpp
    src/neon_native_export.cpp
    src/object_tables.cpp
    src/overlay_video.cpp
    src/pose_lookup.cpp
    src/process.cpp
    src/process_arguments.cpp
    src/pupil_player_export.cpp
    src/relocalization.cpp
    src/run_record.cpp
    src/run_scene.cpp
    src/run_state.cpp
    src/scene_loading.cpp
    src/study_aggregate.cpp
    src/study_file.cpp
    src/study_job_record.cpp
    src/study_run.cpp
    src/synth_camera.cpp
    src/synth_evaluation.cpp
    src/synth_gaze_script.cpp
    src/synth_map_gap.cpp
    src/synth_photographs.cpp
    src/synth_scenarios.cpp
    src/synth_video_writer.cpp
    src/synthetic_recording.cpp
    src/top_view_plot.cpp
    src/track_frames.cpp
    src/tracking_log.cpp
    src/video_frame_times.cpp
    src/write_outputs.cpp
  COMPONENTS engine localization gaze objects recordings
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE CLI11::CLI11 assimp::assimp opencv_core opencv_imgcodecs opencv_imgproc opencv_photo opencv_videoio)
