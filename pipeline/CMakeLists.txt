# The stages of `a4d process` as a library (track_frames → map_gaze → copy_events, write_outputs),
# and the ground-truth tools behind `a4d synth` and `a4d eval`. The command line, the benchmarks
# and the tests all run this code.
a4d_module(pipeline
  SOURCES
    src/attention_files.cpp
    src/inspect.cpp
    src/joint_clocks.cpp
    src/joint_evaluation.cpp
    src/joint_recording.cpp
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
    src/report.cpp
    src/report_data.cpp
    src/report_libraries.cpp
    src/report_models.cpp
    src/run_record.cpp
    src/run_scene.cpp
    src/run_state.cpp
    src/scene_loading.cpp
    src/social_metrics.cpp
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
    src/synth_two_wearers.cpp
    src/video_file_writer.cpp
    src/synthetic_recording.cpp
    src/top_view_plot.cpp
    src/track_frames.cpp
    src/tracking_log.cpp
    src/video_frame_times.cpp
    src/write_outputs.cpp
  COMPONENTS engine localization gaze objects recordings
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE CLI11::CLI11 assimp::assimp meshoptimizer::meshoptimizer opencv_core opencv_imgcodecs opencv_imgproc opencv_photo opencv_videoio)

# report.html's own page and the npm libraries it runs on (scripts/setup pins them into .tools/),
# linked into the library: every report carries them inline.
set(A4D_NODE_MODULES ${PROJECT_SOURCE_DIR}/.tools/node_modules CACHE PATH "npm packages installed by scripts/setup (three, uplot)")
foreach(file three/build/three.core.js uplot/dist/uPlot.iife.min.js)
  if(NOT EXISTS ${A4D_NODE_MODULES}/${file})
    message(FATAL_ERROR "${A4D_NODE_MODULES}/${file} is missing: report.html's libraries come from npm; run scripts/setup")
  endif()
endforeach()
set(three ${A4D_NODE_MODULES}/three)
a4d_embed_files(attention4d_pipeline
  a4d_report_page_html report/report.html
  a4d_report_js report/report.js
  a4d_report_css report/report.css
  a4d_three_core_js ${three}/build/three.core.js
  a4d_three_module_js ${three}/build/three.module.js
  a4d_three_gltf_loader_js ${three}/examples/jsm/loaders/GLTFLoader.js
  a4d_three_buffer_geometry_utils_js ${three}/examples/jsm/utils/BufferGeometryUtils.js
  a4d_three_skeleton_utils_js ${three}/examples/jsm/utils/SkeletonUtils.js
  a4d_three_orbit_controls_js ${three}/examples/jsm/controls/OrbitControls.js
  a4d_three_license ${three}/LICENSE
  a4d_uplot_js ${A4D_NODE_MODULES}/uplot/dist/uPlot.iife.min.js
  a4d_uplot_css ${A4D_NODE_MODULES}/uplot/dist/uPlot.min.css
  a4d_uplot_license ${A4D_NODE_MODULES}/uplot/LICENSE)
