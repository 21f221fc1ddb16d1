// Each device's IMU: the units it writes in and, where the device puts the IMU in other axes than
// the scene camera, the camera–IMU rotation (device facts the readers and the pipeline use).
#pragma once

#include <Eigen/Geometry>

#include "attention4d/core/imu_sample.hpp"

namespace a4d {

// Tobii Pro Glasses 3: m/s² and deg/s, in the glasses frame (the IMU frame of the filter).
inline ImuUnits tobii_g3_imu_units() { return {kDegreesToRadians, 1.0, Eigen::Matrix3d::Identity()}; }
// Tobii Pro Glasses 2: m/s² and deg/s, in the sensor's own axes (docs/formats.md: how they sit
// relative to the scene camera is not documented, so no camera–IMU rotation is assumed).
inline ImuUnits tobii_g2_imu_units() { return {kDegreesToRadians, 1.0, Eigen::Matrix3d::Identity()}; }
// Pupil Cloud export (Neon, Invisible): g and deg/s. Neon's IMU axes are rotated about x relative
// to the scene camera (102°, docs/formats.md); that rotation belongs in the camera–IMU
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
