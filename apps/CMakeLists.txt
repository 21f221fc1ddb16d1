add_executable(a4d
  main.cpp
  command_bench.cpp
  command_demo.cpp
  command_info.cpp
  command_process.cpp
  overlay_video.cpp
  process_pipeline.cpp
  command_inspect.cpp
  command_render.cpp
  command_tags.cpp
  scene_loading.cpp
)
target_link_libraries(a4d PRIVATE attention4d::engine attention4d::gaze attention4d::objects attention4d::recordings attention4d::localization a4d_benchmarks CLI11::CLI11 nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc opencv_videoio)
install(TARGETS a4d RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
