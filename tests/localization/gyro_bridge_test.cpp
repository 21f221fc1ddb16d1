// The gyro bridge across untracked frames: a fast glance out and back (600°/s at its peak) with a
// biased, noisy gyro, bridged between two poses 0.28 s apart, against the truth and against the
// straight interpolation it replaces.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "attention4d/localization/gyro_bridge.hpp"

namespace a4d {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

// World ← camera: yaw out to 100° and back over 0.6 s (a smooth bump), while pitching slowly.
Eigen::Quaterniond head(double t) {
    const double u = std::clamp(t / 0.6, 0.0, 1.0);
    const double yaw = 100 * kDegree * std::pow(std::sin(std::numbers::pi * u), 2);
    return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(0.3 * t, Eigen::Vector3d::UnitX()));
}

double angle_deg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) { return a.angularDistance(b) / kDegree; }

// The gyro in an IMU frame turned against the camera's, at 200 Hz, with a bias and white noise.
std::vector<ImuSample> gyro_readings(const Eigen::Matrix3d& imu_from_camera, const Eigen::Vector3d& bias, double noise) {
    std::mt19937 rng(3);
    std::normal_distribution<double> unit(0, 1);
    std::vector<ImuSample> samples;
    for (int k = 0; k <= 200; ++k) {
        const double t = k / 200.0, h = 1e-4;
        // Body rate from the path: R(t)ᵀ Ṙ(t) as a rotation vector over ±h.
        const Eigen::AngleAxisd turn(head(t - h).conjugate() * head(t + h));
        const Eigen::Vector3d camera_rate = turn.axis() * turn.angle() / (2 * h);
        ImuSample s;
        s.time = t;
        s.gyro = imu_from_camera * camera_rate + bias + noise * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
        samples.push_back(s);
    }
    return samples;
}

TEST(GyroBridge, FollowsAFastGlanceThatStraightInterpolationCuts) {
    const Eigen::Matrix3d imu_from_camera = Eigen::AngleAxisd(0.5 * std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const GyroBridge bridge(gyro_readings(imu_from_camera, Eigen::Vector3d(0.02, -0.015, 0.01), 0.005), imu_from_camera.transpose());
    const double t0 = 0.16, t1 = 0.44;  // seven frames at 25 Hz lost around the glance's peak
    double worst = 0, worst_straight = 0;
    for (int k = 0; k <= 56; ++k) {
        const double t = k == 56 ? t1 : t0 + k * 0.005;
        const auto r = bridge.rotation_at(t, t0, head(t0), t1, head(t1));
        ASSERT_TRUE(r.has_value()) << t;
        worst = std::max(worst, angle_deg(*r, head(t)));
        const double w = (t - t0) / (t1 - t0);
        worst_straight = std::max(worst_straight, angle_deg(head(t0).slerp(w, head(t1)), head(t)));
    }
    std::printf("bridged: worst %.3f deg from the truth; straight interpolation: %.1f deg\n", worst, worst_straight);
    EXPECT_LT(worst, 0.3);
    EXPECT_GT(worst_straight, 20.0);
    // Both ends are the tracked poses themselves.
    EXPECT_LT(angle_deg(*bridge.rotation_at(t0, t0, head(t0), t1, head(t1)), head(t0)), 1e-9);
    EXPECT_LT(angle_deg(*bridge.rotation_at(t1, t0, head(t0), t1, head(t1)), head(t1)), 1e-9);
}

TEST(GyroBridge, ABiasCancelsBetweenTheEnds) {
    // A large constant bias (3°/s about the glance's axis) and no noise: integrated forward alone
    // it drifts 2.3° over the stretch; blended, what is left comes of the slow pitch the bias does
    // not commute with.
    const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
    const Eigen::Vector3d bias(0.0, 0.05, 0.0);
    const GyroBridge biased(gyro_readings(identity, bias, 0), identity), clean(gyro_readings(identity, Eigen::Vector3d::Zero(), 0), identity);
    const double t0 = 0.1, t1 = 0.9;
    for (double t : {0.3, 0.5, 0.7}) {
        const Eigen::Quaterniond a = *biased.rotation_at(t, t0, head(t0), t1, head(t1)), b = *clean.rotation_at(t, t0, head(t0), t1, head(t1));
        EXPECT_LT(angle_deg(a, b), 0.2) << t;
    }
}

TEST(GyroBridge, RefusesWhatItDoesNotCover) {
    std::vector<ImuSample> samples = gyro_readings(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0);
    samples.erase(samples.begin() + 100, samples.begin() + 150);  // 0.25 s of samples dropped
    const GyroBridge bridge(samples, Eigen::Matrix3d::Identity());
    EXPECT_FALSE(bridge.rotation_at(0.6, 0.4, head(0.4), 0.8, head(0.8)).has_value()) << "across the dropped samples";
    EXPECT_TRUE(bridge.rotation_at(0.2, 0.1, head(0.1), 0.3, head(0.3)).has_value());
    EXPECT_FALSE(bridge.rotation_at(1.2, 0.9, head(0.9), 1.5, head(1.5)).has_value()) << "after the last sample";
    EXPECT_FALSE(GyroBridge({}, Eigen::Matrix3d::Identity()).rotation_at(0.5, 0.4, head(0.4), 0.6, head(0.6)).has_value());
}

}  // namespace
}  // namespace a4d
