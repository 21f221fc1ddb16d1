// IMU samples in SI units in the IMU's own frame, and the conversion from a source's units
// (each device's units are in attention4d/recordings/device_imu.hpp).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace a4d {

struct ImuSample {
    double time = 0;                                    // seconds, on the IMU clock
    Eigen::Vector3d gyro = Eigen::Vector3d::Zero();     // rad/s
    Eigen::Vector3d accel = Eigen::Vector3d::Zero();    // m/s², specific force (reads +g upwards at rest)
};

// How a source writes its IMU: scale factors to SI and the rotation from the sensor's axes to the
// IMU frame the filter uses (identity unless the device reports in rotated axes).
struct ImuUnits {
    double gyro_to_rad_per_s = 1.0;
    double accel_to_m_per_s2 = 1.0;
    Eigen::Matrix3d imu_from_sensor = Eigen::Matrix3d::Identity();

    ImuSample to_si(double time, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel) const {
        return {time, imu_from_sensor * (gyro * gyro_to_rad_per_s), imu_from_sensor * (accel * accel_to_m_per_s2)};
    }
};

inline constexpr double kStandardGravity = 9.80665;  // m/s² per g
inline constexpr double kDegreesToRadians = 3.14159265358979323846 / 180.0;

}  // namespace a4d
