# The stages behind `a4d bench`. Each stage is a function returning BenchRecords, so the CLI,
# CI and later work share one harness and one output format. It links the library only.
add_library(a4d_benchmarks STATIC bench_record.cpp gaze_stage.cpp imu_stage.cpp nid_stage.cpp peak_memory.cpp process_stage.cpp render_stage.cpp)
target_include_directories(a4d_benchmarks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(a4d_benchmarks PUBLIC attention4d::engine PRIVATE attention4d::localization attention4d::gaze attention4d::recordings attention4d::pipeline nlohmann_json::nlohmann_json)
