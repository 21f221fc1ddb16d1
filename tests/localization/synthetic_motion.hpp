// A smooth, known head-like motion and the IMU it produces, for testing the filter against
// exact truth: position and orientation are analytic functions of time; the IMU's specific force
// and angular rate follow from their derivatives (central differences, error ~1e-8).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "attention4d/core/imu_sample.hpp"

namespace a4d::test {

struct SyntheticMotion {
    Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);
    double speed = 1.0;  // scales the motion

    Eigen::Vector3d position(double t) const;
    Eigen::Quaterniond orientation(double t) const;  // world_from_imu
    Eigen::Isometry3d pose(double t) const;
    // Noise-free IMU at time t.
    ImuSample imu(double t) const;
};

struct ImuNoiseSimulation {
    double accel_noise_density = 2.0e-3, gyro_noise_density = 1.7e-4;  // per √Hz
    Eigen::Vector3d accel_bias = Eigen::Vector3d(0.05, -0.08, 0.03);
    Eigen::Vector3d gyro_bias = Eigen::Vector3d(0.004, -0.003, 0.006);
    std::uint32_t seed = 3;
};

// IMU samples at `rate` Hz over [start, end], with white noise and constant biases.
std::vector<ImuSample> simulate_imu(const SyntheticMotion& motion, double start, double end, double rate,
                                    const ImuNoiseSimulation& noise);

}  // namespace a4d::test
