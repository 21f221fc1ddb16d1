// Finding an interval in which the IMU was at rest: its mean specific force is gravity (so it
// gives the gravity direction, and on Tobii or Pupil glasses the accelerometer's scale) and its
// mean angular rate is the gyroscope bias.
#pragma once

#include <cstddef>
#include <deque>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "attention4d/core/imu_sample.hpp"

namespace a4d {

struct StillCriteria {
    double window = 0.4;       // seconds
    double accel_std = 0.3;    // m/s², spread of the accelerometer magnitude
    double gyro_std = 0.03;    // rad/s, spread of each gyro axis
    // Mean rate: a slow steady turn has a small spread too. Generous, because a gyroscope at
    // rest reads its bias, which can be a few °/s (EuRoC's ADIS16448: 0.08 rad/s).
    double gyro_mean = 0.1;    // rad/s
};

struct StillInterval {
    double start = 0, end = 0;
    Eigen::Vector3d mean_accel = Eigen::Vector3d::Zero();
    Eigen::Vector3d mean_gyro = Eigen::Vector3d::Zero();
    double accel_magnitude = 0;  // mean |a|
};

// Every stretch of the recording in which the IMU was at rest, in time order: consecutive still
// windows merged, each with its means over the whole stretch.
std::vector<StillInterval> find_still_intervals(const std::vector<ImuSample>& samples, const StillCriteria& criteria);

// The latest still window that ends at or before `until`, searching backwards over `samples`
// (sorted by time); nullopt when there is none.
std::optional<StillInterval> find_latest_still(const std::deque<ImuSample>& samples, double until, const StillCriteria& criteria);
std::optional<StillInterval> find_latest_still(const std::vector<ImuSample>& samples, double until, const StillCriteria& criteria);

}  // namespace a4d
