// The EuRoC V1_01 experiment of the IMU issue: the real ADIS16448 IMU at 200 Hz, ground-truth
// poses at 20 Hz perturbed as the visual measurements, and the filter's estimate at every IMU
// sample (200 Hz) compared, causally, with the ground truth at that time.
//
// Which ground truth: ../shared/data/euroc-v1-01-imu holds two, and they are not the same
// trajectory. groundtruth_20hz.tum agrees with the IMU (its body rates match the gyro to
// 0.014° of axis rotation, 0.0064 rad/s rms; its accelerations with the accelerometer give
// |g| = 9.814 m/s²); groundtruth_200hz.tum is 4.3 cm and ~5.5° away from it in a fixed body
// offset, its rates are ~1° off the gyro axes and its accelerations imply |g| = 9.485 m/s².
// So the 20 Hz trajectory is the truth here: its poses are the measurements (perturbed) and,
// interpolated to each IMU time (< 1 mm interpolation error at these speeds), the reference.
#pragma once

#include <cstdint>
#include <string>

#include "attention4d/localization/error_state_filter.hpp"

namespace a4d::test {

struct EurocOptions {
    std::string data_dir;              // ../shared/data/euroc-v1-01-imu
    double position_sigma = 0.01;      // perturbation of the visual poses (per axis)
    double orientation_sigma_deg = 0.5;
    double cut_start = -1, cut_length = 0;  // seconds after the first pose: no visual poses in between
    double outlier_fraction = 0;       // replaced by poses `outlier_offset` away in a random direction
    double outlier_offset = 0.30;
    double latency = 0;                // visual poses arrive this late (seconds)
    std::uint32_t seed = 7;
    FilterConfig config;
};

struct EurocResult {
    std::size_t compared = 0;
    double translation_rmse = 0, rotation_rmse_deg = 0;
    double max_translation_error = 0;
    double max_translation_error_in_cut = 0;
    std::size_t outliers = 0, outliers_rejected = 0, inliers_rejected = 0;
    FilterStatistics statistics;
};

// The filter configuration the EuRoC tests use: ADIS16448 densities from sensor.yaml, white
// noise inflated for a flying MAV's rotor vibration (as VIO systems tuned on EuRoC do), z-up.
FilterConfig euroc_filter_config();

EurocResult run_euroc(const EurocOptions& options);

}  // namespace a4d::test
