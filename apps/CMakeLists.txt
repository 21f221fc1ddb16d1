# The a4d command line: each command_*.cpp parses its options, calls the library, prints.
add_executable(a4d
  main.cpp
  command_bench.cpp
  command_demo.cpp
  command_eval.cpp
  command_info.cpp
  command_process.cpp
  command_inspect.cpp
  command_render.cpp
  command_study.cpp
  command_report.cpp
  command_synth.cpp
  command_tags.cpp
  interrupt.cpp
)
target_link_libraries(a4d PRIVATE attention4d::pipeline a4d_benchmarks CLI11::CLI11 nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc opencv_videoio)
install(TARGETS a4d RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
