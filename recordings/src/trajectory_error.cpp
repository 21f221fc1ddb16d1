#include "attention4d/recordings/trajectory_error.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include <Eigen/Geometry>

#include "attention4d/core/error.hpp"

namespace a4d {

TrajectoryError absolute_trajectory_error(const Trajectory& estimate, const Trajectory& truth, bool with_scale, double max_time_difference_s) {
    // Candidate pairs within the time window, closest first; each pose used once.
    std::vector<std::tuple<double, std::size_t, std::size_t>> candidates;
    for (std::size_t i = 0; i < estimate.size(); ++i) {
        const double t = estimate[i].time;
        auto j = std::lower_bound(truth.begin(), truth.end(), t - max_time_difference_s,
                                  [](const StampedPose& p, double x) { return p.time < x; });
        for (; j != truth.end() && j->time <= t + max_time_difference_s; ++j) {
            candidates.emplace_back(std::abs(j->time - t), i, static_cast<std::size_t>(j - truth.begin()));
        }
    }
    std::sort(candidates.begin(), candidates.end());
    std::vector<bool> used_estimate(estimate.size(), false), used_truth(truth.size(), false);
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    for (const auto& [difference, i, j] : candidates) {
        if (used_estimate[i] || used_truth[j]) continue;
        used_estimate[i] = used_truth[j] = true;
        pairs.emplace_back(i, j);
    }
    if (pairs.size() < 3) throw Error("trajectory error: only " + std::to_string(pairs.size()) + " poses pair up within " +
                                      std::to_string(max_time_difference_s) + " s of the truth's times");
    std::vector<Eigen::Vector3d> from, to;
    for (const auto& [i, j] : pairs) from.push_back(estimate[i].pose.translation()), to.push_back(truth[j].pose.translation());
    return aligned_point_error(from, to, with_scale);
}

TrajectoryError aligned_point_error(const std::vector<Eigen::Vector3d>& estimate, const std::vector<Eigen::Vector3d>& truth, bool with_scale) {
    if (estimate.size() != truth.size()) throw Error("point error: " + std::to_string(estimate.size()) + " estimated points for " +
                                                     std::to_string(truth.size()) + " true ones");
    if (estimate.size() < 3) throw Error("point error: " + std::to_string(estimate.size()) + " pairs are too few to align");
    const auto n = static_cast<Eigen::Index>(estimate.size());
    Eigen::Matrix3Xd from(3, n), to(3, n);
    for (Eigen::Index k = 0; k < n; ++k) from.col(k) = estimate[static_cast<std::size_t>(k)], to.col(k) = truth[static_cast<std::size_t>(k)];
    const Eigen::Matrix4d similarity = Eigen::umeyama(from, to, with_scale);
    TrajectoryError e;
    e.pairs = estimate.size();
    e.scale = similarity.block<3, 1>(0, 0).norm();
    e.truth_from_estimate.linear() = similarity.block<3, 3>(0, 0) / e.scale;
    e.truth_from_estimate.translation() = similarity.block<3, 1>(0, 3);
    double squares = 0, sum = 0;
    for (Eigen::Index k = 0; k < n; ++k) {
        const Eigen::Vector3d aligned = similarity.block<3, 3>(0, 0) * from.col(k) + similarity.block<3, 1>(0, 3);
        const double d = (aligned - to.col(k)).norm();
        squares += d * d, sum += d, e.max_m = std::max(e.max_m, d);
    }
    e.rmse_m = std::sqrt(squares / double(n));
    e.mean_m = sum / double(n);
    return e;
}

namespace {

// The truth's pose closest to `time` within the window, or null.
const StampedPose* closest(const Trajectory& trajectory, double time, double window) {
    auto after = std::lower_bound(trajectory.begin(), trajectory.end(), time, [](const StampedPose& p, double x) { return p.time < x; });
    const StampedPose* best = nullptr;
    if (after != trajectory.end() && after->time - time <= window) best = &*after;
    if (after != trajectory.begin()) {
        const StampedPose& before = *(after - 1);
        if (time - before.time <= window && (!best || time - before.time < best->time - time)) best = &before;
    }
    return best;
}

}  // namespace

RelativePoseError relative_pose_error(const Trajectory& estimate, const Trajectory& truth, double delta_s, double max_time_difference_s) {
    RelativePoseError e;
    e.delta_s = delta_s;
    double translation = 0, rotation = 0;
    for (const StampedPose& from : estimate) {
        const StampedPose* to = closest(estimate, from.time + delta_s, max_time_difference_s);
        if (!to) continue;
        const StampedPose* true_from = closest(truth, from.time, max_time_difference_s);
        const StampedPose* true_to = closest(truth, to->time, max_time_difference_s);
        if (!true_from || !true_to) continue;
        const Eigen::Isometry3d error = (true_from->pose.inverse() * true_to->pose).inverse() * (from.pose.inverse() * to->pose);
        translation += error.translation().squaredNorm();
        const double angle = Eigen::AngleAxisd(error.linear()).angle() * 180.0 / 3.14159265358979323846;
        rotation += angle * angle;
        ++e.pairs;
    }
    if (e.pairs == 0) throw Error("relative pose error: no two poses " + std::to_string(delta_s) + " s apart pair up with the truth");
    e.translation_rmse_m = std::sqrt(translation / double(e.pairs));
    e.rotation_rmse_deg = std::sqrt(rotation / double(e.pairs));
    return e;
}

}  // namespace a4d
