#include "attention4d/recordings/trajectory_error.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include <Eigen/Geometry>

#include "attention4d/engine/error.hpp"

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
    Eigen::Matrix3Xd from(3, static_cast<Eigen::Index>(pairs.size())), to(3, static_cast<Eigen::Index>(pairs.size()));
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        from.col(static_cast<Eigen::Index>(k)) = estimate[pairs[k].first].pose.translation();
        to.col(static_cast<Eigen::Index>(k)) = truth[pairs[k].second].pose.translation();
    }
    const Eigen::Matrix4d similarity = Eigen::umeyama(from, to, with_scale);
    TrajectoryError e;
    e.pairs = pairs.size();
    e.scale = similarity.block<3, 1>(0, 0).norm();
    e.truth_from_estimate.linear() = similarity.block<3, 3>(0, 0) / e.scale;
    e.truth_from_estimate.translation() = similarity.block<3, 1>(0, 3);
    double squares = 0, sum = 0;
    for (Eigen::Index k = 0; k < from.cols(); ++k) {
        const Eigen::Vector3d aligned = similarity.block<3, 3>(0, 0) * from.col(k) + similarity.block<3, 1>(0, 3);
        const double d = (aligned - to.col(k)).norm();
        squares += d * d, sum += d, e.max_m = std::max(e.max_m, d);
    }
    e.rmse_m = std::sqrt(squares / double(pairs.size()));
    e.mean_m = sum / double(pairs.size());
    return e;
}

}  // namespace a4d
