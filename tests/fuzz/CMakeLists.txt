# libFuzzer harnesses (scripts/fuzz runs each; seeds in tests/fuzz/seeds/NAME and, where the
# real data is present, small real files copied in by scripts/fuzz).
function(a4d_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

# Coverage for libFuzzer's guidance where the harnesses read: the recordings and objects
# libraries, and the engine's glTF loader and JSON reading. Only there: the same build runs the
# sanitized test suite (scripts/configure_sanitized_build), whose rendering and tracking need no
# coverage counters. The test programs link these objects too; the sanitizer runtime's no-op
# callbacks serve them.
target_compile_options(attention4d_recordings PRIVATE -fsanitize=fuzzer-no-link)
target_compile_options(attention4d_objects PRIVATE -fsanitize=fuzzer-no-link)
set_source_files_properties(${PROJECT_SOURCE_DIR}/engine/src/gltf_loader.cpp
                            TARGET_DIRECTORY attention4d_engine PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
set_source_files_properties(${PROJECT_SOURCE_DIR}/engine/core/src/json_file.cpp ${PROJECT_SOURCE_DIR}/engine/core/src/row_file.cpp
                            TARGET_DIRECTORY attention4d_core PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
set_source_files_properties(${PROJECT_SOURCE_DIR}/pipeline/src/tracking_log.cpp
                            TARGET_DIRECTORY attention4d_pipeline PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)

a4d_fuzzer(fuzz_gltf_loader attention4d::engine)
a4d_fuzzer(fuzz_tobii_gaze attention4d::recordings)
a4d_fuzzer(fuzz_tobii_imu attention4d::recordings)
a4d_fuzzer(fuzz_tobii_recording attention4d::recordings)
a4d_fuzzer(fuzz_tobii_g2_livedata attention4d::recordings)
a4d_fuzzer(fuzz_events attention4d::recordings)
a4d_fuzzer(fuzz_pupil_gaze attention4d::recordings)
a4d_fuzzer(fuzz_pupil_recording attention4d::recordings)
a4d_fuzzer(fuzz_neon_streams attention4d::recordings)
a4d_fuzzer(fuzz_pupil_player_gaze attention4d::recordings)
a4d_fuzzer(fuzz_mp4_frame_times attention4d::recordings)
a4d_fuzzer(fuzz_objects_file attention4d::objects)
a4d_fuzzer(fuzz_pose_streams attention4d::objects)
# The --resume reader of the pipeline library.
a4d_fuzzer(fuzz_tracking_log attention4d::pipeline)
