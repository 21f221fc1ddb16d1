# libFuzzer harnesses (scripts/fuzz runs each; seeds in tests/fuzz/seeds/NAME and, where the
# real data is present, small real files copied in by scripts/fuzz).
function(a4d_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

a4d_fuzzer(fuzz_gltf_loader attention4d::engine)
a4d_fuzzer(fuzz_tobii_gaze attention4d::recordings)
a4d_fuzzer(fuzz_tobii_imu attention4d::recordings)
a4d_fuzzer(fuzz_tobii_recording attention4d::recordings)
a4d_fuzzer(fuzz_events attention4d::recordings)
a4d_fuzzer(fuzz_pupil_gaze attention4d::recordings)
a4d_fuzzer(fuzz_pupil_recording attention4d::recordings)
a4d_fuzzer(fuzz_objects_file attention4d::objects)
a4d_fuzzer(fuzz_pose_streams attention4d::objects)
# The --resume reader, built from its source alone (the pipeline library around it is not needed).
a4d_fuzzer(fuzz_tracking_log attention4d::recordings attention4d::engine Eigen3::Eigen)
target_sources(fuzz_tracking_log PRIVATE ${PROJECT_SOURCE_DIR}/apps/tracking_log.cpp)
target_include_directories(fuzz_tracking_log PRIVATE ${PROJECT_SOURCE_DIR}/apps)
