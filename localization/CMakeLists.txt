# Camera pose over time: the C* NID tracker against rendered key frames, the feature baseline,
# the IMU error-state filter.
a4d_module(localization
  SOURCES
    src/blank_frame.cpp
    src/error_state_filter.cpp
    src/feature_localizer.cpp
    src/gyro_bridge.cpp
    src/key_frame.cpp
    src/live_frame.cpp
    src/map_search.cpp
    src/nid.cpp
    src/nid_evaluator.cpp
    src/nid_gpu.cpp
    src/nid_native.cpp
    src/nid_tracker.cpp
    src/search_candidates.cpp
    src/still_interval.cpp
    src/visual_measurement.cpp
  COMPONENTS engine
  PUBLIC Eigen3::Eigen
  PRIVATE Threads::Threads Ceres::ceres opencv_core opencv_imgproc opencv_calib3d opencv_features2d)
a4d_embed_shaders(attention4d_localization
  ${PROJECT_SOURCE_DIR}/shaders/nid_histogram.comp
  ${PROJECT_SOURCE_DIR}/shaders/nid_chunks.comp
  ${PROJECT_SOURCE_DIR}/shaders/nid_reduce.comp
  ${PROJECT_SOURCE_DIR}/shaders/nid_gradient_chunks.comp)
