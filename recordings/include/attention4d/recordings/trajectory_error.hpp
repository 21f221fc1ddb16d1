// Absolute trajectory error: an estimated trajectory against the truth, associated by timestamp
// (each pose paired at most once, closest pairs first, as TUM's associate.py) and aligned by
// Umeyama's method (rotation and translation, and scale with `with_scale`), then the RMSE of the
// positions. What `a4d eval --trajectory` reports, as the paper's Table I and the TUM benchmark do.
#pragma once

#include <cstddef>
#include <vector>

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

// The same alignment for points already paired (estimate[k] ↔ truth[k]): the paper's ATE of gaze
// points. Throws a4d::Error for fewer than three pairs or lists of different lengths.
TrajectoryError aligned_point_error(const std::vector<Eigen::Vector3d>& estimate, const std::vector<Eigen::Vector3d>& truth, bool with_scale);

// Relative pose error (Sturm et al. 2012): the drift of the estimated motion over `delta_s`
// against the true motion over the same interval, for every estimated pose with a partner
// `delta_s` later (within max_time_difference_s), both ends paired with the truth. No alignment
// is needed: relative motions do not see the world frame.
struct RelativePoseError {
    std::size_t pairs = 0;
    double delta_s = 0;
    double translation_rmse_m = 0, rotation_rmse_deg = 0;
};
// Throws a4d::Error when no interval pairs up.
RelativePoseError relative_pose_error(const Trajectory& estimate, const Trajectory& truth, double delta_s,
                                      double max_time_difference_s = 0.01);

}  // namespace a4d
