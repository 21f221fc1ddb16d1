# What the commands run, as a library: `a4d bench process` and the tests drive the same code.
add_library(a4d_pipeline STATIC
  overlay_video.cpp
  process_pipeline.cpp
  run_record.cpp
  scene_loading.cpp
  synthetic_recording.cpp
  synth_camera.cpp
  synth_evaluation.cpp
  synth_gaze_script.cpp
  synth_scenarios.cpp
  top_view_plot.cpp
  tracking_log.cpp
)
target_include_directories(a4d_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(a4d_pipeline PUBLIC nlohmann_json::nlohmann_json attention4d::engine attention4d::gaze attention4d::objects attention4d::recordings attention4d::localization
  PRIVATE opencv_imgcodecs opencv_imgproc opencv_videoio)

add_executable(a4d
  main.cpp
  command_bench.cpp
  command_demo.cpp
  command_eval.cpp
  command_info.cpp
  command_process.cpp
  command_inspect.cpp
  command_render.cpp
  command_synth.cpp
  command_tags.cpp
)
target_link_libraries(a4d PRIVATE a4d_pipeline a4d_benchmarks CLI11::CLI11 nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc opencv_videoio)
install(TARGETS a4d RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
