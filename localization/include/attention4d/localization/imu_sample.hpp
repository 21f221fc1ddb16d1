// IMU samples in SI units in the IMU's own frame, and the conversions from each source's units.
#pragma once

#include <string>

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

// Tobii Pro Glasses 3: m/s² and deg/s, in the glasses frame (the IMU frame of the filter).
inline ImuUnits tobii_g3_imu_units() { return {kDegreesToRadians, 1.0, Eigen::Matrix3d::Identity()}; }
// Pupil Cloud export (Neon, Invisible): g and deg/s. Neon's IMU axes are rotated about x relative
// to the scene camera (102°, ../docs/formats.md); that rotation belongs in the camera–IMU
// extrinsics (FilterConfig::imu_from_camera), not here, so the samples stay in the IMU's axes.
inline ImuUnits pupil_cloud_imu_units() { return {kDegreesToRadians, kStandardGravity, Eigen::Matrix3d::Identity()}; }
// EuRoC MAV: rad/s and m/s² already.
inline ImuUnits euroc_imu_units() { return {}; }

// Neon's scene camera in its IMU frame: a rotation of `degrees` about the IMU's x axis (102° by
// default, as the Pupil Labs documentation gives it; check the sign against your own device).
inline Eigen::Isometry3d pupil_neon_imu_from_camera(double degrees = 102.0) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::AngleAxisd(degrees * kDegreesToRadians, Eigen::Vector3d::UnitX()).toRotationMatrix();
    return t;
}

}  // namespace a4d
