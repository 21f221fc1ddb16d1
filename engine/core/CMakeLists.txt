# The Vulkan-free core every module stands on: errors, the camera and lens models, row files,
# JSON and table-text helpers, the Chrome trace, fault injection, the IMU sample type, and the
# small concurrency pieces (parallel_for, a bounded queue, a worker team).
a4d_module(core
  SOURCES
    src/camera.cpp
    src/chrome_trace.cpp
    src/error.cpp
    src/fault_injection.cpp
    src/json_file.cpp
    src/lens_distortion.cpp
    src/row_file.cpp
    src/table_reader.cpp
    src/table_text.cpp
    src/usable_cores.cpp
    src/worker_team.cpp
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
