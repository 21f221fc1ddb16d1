#include "euroc_scenario.hpp"

#include <cmath>
#include <deque>
#include <map>
#include <random>
#include <set>

#include "attention4d/localization/so3.hpp"
#include "attention4d/recordings/imu_readers.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"
#include "random_vector.hpp"

namespace a4d::test {

FilterConfig euroc_filter_config() {
    FilterConfig config;
    config.gravity_world = Eigen::Vector3d(0, 0, -9.81);  // Vicon frame, z up
    config.noise.accel_noise_density *= 5.0;
    config.noise.gyro_noise_density *= 5.0;
    return config;
}

EurocResult run_euroc(const EurocOptions& o) {
    const auto imu = read_all_imu(o.data_dir + "/mav0/imu0/data.csv", read_euroc_imu);
    const Trajectory poses = read_tum(o.data_dir + "/groundtruth_20hz.tum");

    std::mt19937 rng(o.seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    const double first_time = poses.front().time;
    struct Arrival {
        double available;  // when the filter gets it
        VisualMeasurement measurement;
        bool outlier;
    };
    std::deque<Arrival> arrivals;
    std::set<double> outlier_times;
    for (const auto& truth_pose : poses) {
        const double since = truth_pose.time - first_time;
        if (o.cut_start >= 0 && since >= o.cut_start && since < o.cut_start + o.cut_length) continue;
        Eigen::Isometry3d pose = truth_pose.pose;
        pose.translation() += o.position_sigma * test::random_vector(normal, rng);
        const double sigma = o.orientation_sigma_deg * kDegreesToRadians;
        pose.linear() = pose.linear() * so3::exp(sigma * test::random_vector(normal, rng)).toRotationMatrix();
        // Never an outlier first: the first pose starts the filter.
        const bool outlier = !arrivals.empty() && uniform(rng) < o.outlier_fraction;
        if (outlier) {
            const Eigen::Vector3d direction = test::random_vector(normal, rng).normalized();
            pose.translation() = truth_pose.pose.translation() + o.outlier_offset * direction;
            outlier_times.insert(truth_pose.time);
        }
        arrivals.push_back({truth_pose.time + o.latency,
                            VisualMeasurement::with_sigmas(truth_pose.time, pose, o.position_sigma, sigma), outlier});
    }

    ErrorStateFilter filter(o.config);
    EurocResult result;
    result.outliers = outlier_times.size();
    std::map<double, MeasurementOutcome> decisions;  // the final decision on each pose
    filter.on_measurement([&](double t, MeasurementOutcome outcome, double) { decisions[t] = outcome; });
    double sum_t2 = 0, sum_r2 = 0;
    const double cut_from = first_time + o.cut_start, cut_to = cut_from + o.cut_length;
    for (const ImuSample& sample : imu) {
        while (!arrivals.empty() && arrivals.front().available <= sample.time) {
            filter.add_visual(arrivals.front().measurement);
            arrivals.pop_front();
        }
        filter.add_imu(sample);
        if (!filter.initialized()) continue;
        // The estimate at the time the latency lets the filter know everything up to (causal).
        const double t = sample.time - o.latency - o.config.camera_time_offset;
        Eigen::Isometry3d truth;
        if (!interpolate_pose(poses, t, truth)) continue;
        const PoseEstimate estimate = filter.predict_camera_pose(t);
        if (!estimate.valid()) continue;
        const double et = (estimate.world_from_camera.translation() - truth.translation()).norm();
        const double er = so3::log(Eigen::Matrix3d(truth.linear().transpose() * estimate.world_from_camera.linear())).norm();
        sum_t2 += et * et;
        sum_r2 += er * er;
        ++result.compared;
        result.max_translation_error = std::max(result.max_translation_error, et);
        if (t >= cut_from && t < cut_to + 0.05) result.max_translation_error_in_cut = std::max(result.max_translation_error_in_cut, et);
    }
    for (const auto& [t, outcome] : decisions) {
        const bool rejected = outcome == MeasurementOutcome::rejected_by_gating;
        const bool outlier = outlier_times.count(t - o.config.camera_time_offset) > 0;
        result.outliers_rejected += outlier && rejected;
        result.inliers_rejected += !outlier && rejected;
    }
    result.translation_rmse = std::sqrt(sum_t2 / std::max<std::size_t>(1, result.compared));
    result.rotation_rmse_deg = std::sqrt(sum_r2 / std::max<std::size_t>(1, result.compared)) / kDegreesToRadians;
    result.statistics = filter.statistics();
    return result;
}

}  // namespace a4d::test
