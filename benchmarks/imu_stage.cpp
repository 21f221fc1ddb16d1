#include "imu_stage.hpp"

#include <chrono>
#include <cmath>
#include <random>

#include "attention4d/localization/error_state_filter.hpp"
#include "attention4d/localization/so3.hpp"

namespace a4d::bench {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A plausible head motion's IMU: slow rotation and gravity, with noise.
std::vector<ImuSample> make_imu(std::size_t count) {
    std::mt19937 rng(1);
    std::normal_distribution<double> noise(0.0, 0.02);
    std::vector<ImuSample> samples(count);
    for (std::size_t i = 0; i < count; ++i) {
        const double t = i / 200.0;
        samples[i].time = t;
        samples[i].gyro = Eigen::Vector3d(0.3 * std::sin(t), 0.2 * std::cos(0.7 * t), 0.1) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        samples[i].accel = Eigen::Vector3d(0.2 * std::sin(2 * t), 9.81, 0.1) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    }
    return samples;
}

// The textbook covariance propagation: F and Q as dense 15×15 matrices, P = F P Fᵀ + Q (the
// nominal step is the filter's own, so only the covariance product differs).
void dense_propagation(Eigen::Matrix<double, 15, 15>& p, NominalState& x, const ImuSample& a, const ImuSample& b,
                       const ImuNoise& n, const Eigen::Vector3d& gravity) {
    const NominalStep step = propagate_nominal(x, a, b, gravity);
    const double dt = step.dt;
    const Eigen::Matrix3d& r = step.rotation;
    const Eigen::Vector3d& accel = step.accel;
    const Eigen::Quaterniond& delta = step.delta;
    Eigen::Matrix<double, 15, 15> f = Eigen::Matrix<double, 15, 15>::Identity();
    f.block<3, 3>(0, 3) = Eigen::Matrix3d::Identity() * dt;
    f.block<3, 3>(3, 6) = -r * so3::skew(accel) * dt;
    f.block<3, 3>(3, 9) = -r * dt;
    f.block<3, 3>(6, 6) = delta.toRotationMatrix().transpose();
    f.block<3, 3>(6, 12) = -Eigen::Matrix3d::Identity() * dt;
    Eigen::Matrix<double, 15, 15> q = Eigen::Matrix<double, 15, 15>::Zero();
    q.block<3, 3>(3, 3).diagonal().setConstant(n.accel_noise_density * n.accel_noise_density * dt);
    q.block<3, 3>(6, 6).diagonal().setConstant(n.gyro_noise_density * n.gyro_noise_density * dt);
    q.block<3, 3>(9, 9).diagonal().setConstant(n.accel_random_walk * n.accel_random_walk * dt);
    q.block<3, 3>(12, 12).diagonal().setConstant(n.gyro_random_walk * n.gyro_random_walk * dt);
    p = f * p * f.transpose() + q;
}

}  // namespace

std::vector<BenchRecord> run_imu_stage(const BenchOptions& options) {
    const std::size_t count = options.quick ? 20'000 : 400'000;
    const auto imu = make_imu(count + 1);
    FilterConfig config;
    config.gravity_world = Eigen::Vector3d(0, -9.81, 0);
    config.gating = false;  // every update does the full work
    const Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();

    std::vector<double> propagation_rates, update_rates, dense_rates;
    for (int run = 0; run < std::max(1, options.iterations / 3); ++run) {
        ErrorStateFilter propagate_only(config);
        propagate_only.add_imu(imu[0]);
        propagate_only.add_visual(VisualMeasurement::with_sigmas(0.0, pose, 0.01, 0.01));
        auto start = std::chrono::steady_clock::now();
        for (std::size_t i = 1; i <= count; ++i) propagate_only.add_imu(imu[i]);
        const double propagate_seconds = seconds_since(start);

        ErrorStateFilter with_updates(config);
        with_updates.add_imu(imu[0]);
        with_updates.add_visual(VisualMeasurement::with_sigmas(0.0, pose, 0.01, 0.01));
        start = std::chrono::steady_clock::now();
        for (std::size_t i = 1; i <= count; ++i) {
            with_updates.add_visual(VisualMeasurement::with_sigmas(imu[i].time, pose, 0.01, 0.01));
            with_updates.add_imu(imu[i]);
        }
        const double both_seconds = seconds_since(start);

        NominalState x;
        Eigen::Matrix<double, 15, 15> p = Eigen::Matrix<double, 15, 15>::Identity() * 1e-4;
        start = std::chrono::steady_clock::now();
        for (std::size_t i = 1; i <= count; ++i) dense_propagation(p, x, imu[i - 1], imu[i], config.noise, *config.gravity_world);
        const double dense_seconds = seconds_since(start);
        if (!std::isfinite(p.trace())) throw std::runtime_error("imu benchmark: the dense propagation diverged");

        propagation_rates.push_back(count / propagate_seconds);
        update_rates.push_back(count / std::max(1e-9, both_seconds - propagate_seconds));
        dense_rates.push_back(count / dense_seconds);
    }
    const double propagations = median(propagation_rates), dense = median(dense_rates);
    return {{"imu", "default", "propagations_per_s", propagations, "1/s"},
            {"imu", "default", "updates_per_s", median(update_rates), "1/s"},
            {"imu", "default", "dense_propagations_per_s", dense, "1/s"},
            {"imu", "default", "speedup_vs_dense", propagations / dense, "x"}};
}

}  // namespace a4d::bench
