#include "synthetic_motion.hpp"

#include <cmath>
#include <random>

#include "attention4d/localization/so3.hpp"

namespace a4d::test {

Eigen::Vector3d SyntheticMotion::position(double t) const {
    const double s = speed * t;
    // A walk around a 2 m loop with bobbing, standing still for the first second.
    const double w = s < 1.0 ? 0.0 : (s - 1.0) * (s - 1.0) / (1.0 + (s - 1.0));  // smooth start
    return {std::sin(0.5 * w) * 2.0, std::cos(0.4 * w) * 1.5 - 1.5, 1.6 + 0.03 * std::sin(6.0 * w)};
}

Eigen::Quaterniond SyntheticMotion::orientation(double t) const {
    const double s = speed * t;
    const double w = s < 1.0 ? 0.0 : (s - 1.0) * (s - 1.0) / (1.0 + (s - 1.0));
    // Head turns (yaw up to ~50°), nods and a little roll.
    const Eigen::Vector3d rotation(0.15 * std::sin(1.3 * w), 0.25 * std::sin(0.9 * w + 0.3), 0.9 * std::sin(0.7 * w));
    return so3::exp(rotation);
}

Eigen::Isometry3d SyntheticMotion::pose(double t) const {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = orientation(t).toRotationMatrix();
    pose.translation() = position(t);
    return pose;
}

ImuSample SyntheticMotion::imu(double t) const {
    const double h = 1e-4;
    const Eigen::Vector3d acceleration = (position(t + h) - 2.0 * position(t) + position(t - h)) / (h * h);
    const Eigen::Quaterniond q = orientation(t);
    // Body rate: R^T Ṙ ≈ Log(R(t-h)^T R(t+h)) / 2h.
    const Eigen::Vector3d rate = so3::log(orientation(t - h).conjugate() * orientation(t + h)) / (2.0 * h);
    ImuSample sample;
    sample.time = t;
    sample.gyro = rate;
    sample.accel = q.conjugate() * (acceleration - gravity);
    return sample;
}

std::vector<ImuSample> simulate_imu(const SyntheticMotion& motion, double start, double end, double rate,
                                    const ImuNoiseSimulation& noise) {
    std::mt19937 rng(noise.seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    const double dt = 1.0 / rate;
    const double accel_sigma = noise.accel_noise_density / std::sqrt(dt);
    const double gyro_sigma = noise.gyro_noise_density / std::sqrt(dt);
    std::vector<ImuSample> samples;
    for (double t = start; t <= end + 1e-12; t += dt) {
        ImuSample s = motion.imu(t);
        s.accel += noise.accel_bias + accel_sigma * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
        s.gyro += noise.gyro_bias + gyro_sigma * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
        samples.push_back(s);
    }
    return samples;
}

}  // namespace a4d::test
