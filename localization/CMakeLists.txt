# Camera pose over time: the IMU error-state filter now; the C* NID tracker joins it (issue 3).
a4d_module(localization
  SOURCES
    src/error_state_filter.cpp
    src/still_interval.cpp
    src/visual_measurement.cpp
  PUBLIC Eigen3::Eigen)
