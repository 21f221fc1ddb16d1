// Absolute trajectory error: an estimated trajectory against the truth, associated by timestamp
// (each pose paired at most once, closest pairs first, as TUM's associate.py) and aligned by
// Umeyama's method (rotation and translation, and scale with `with_scale`), then the RMSE of the
// positions. What `a4d eval --trajectory` reports, as the paper's Table I and the TUM benchmark do.
#pragma once

#include <cstddef>

#include <Eigen/Geometry>

#include "attention4d/recordings/tum_trajectory.hpp"

namespace a4d {

struct TrajectoryError {
    std::size_t pairs = 0;
    double rmse_m = 0, mean_m = 0, max_m = 0;
    double scale = 1;  // of the alignment (1 without with_scale)
    Eigen::Isometry3d truth_from_estimate = Eigen::Isometry3d::Identity();  // rotation and translation of the alignment
};

// Throws a4d::Error when fewer than three poses pair up within `max_time_difference_s`.
TrajectoryError absolute_trajectory_error(const Trajectory& estimate, const Trajectory& truth, bool with_scale,
                                          double max_time_difference_s = 0.01);

}  // namespace a4d
