// Rotation-group helpers for the error-state filter (Solà, "Quaternion kinematics for the
// error-state Kalman filter", 2017): the exponential and logarithm maps between rotation vectors
// and rotations, and the skew-symmetric (cross-product) matrix.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace a4d::so3 {

// [v]×, so that skew(v) * w = v × w.
inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
    Eigen::Matrix3d m;
    m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return m;
}

// Rotation by the rotation vector theta (axis × angle).
inline Eigen::Quaterniond exp(const Eigen::Vector3d& theta) {
    const double angle = theta.norm();
    if (angle < 1e-9) {
        // Second-order expansion: exact to double precision at these angles.
        Eigen::Quaterniond q(1.0, 0.5 * theta.x(), 0.5 * theta.y(), 0.5 * theta.z());
        return q.normalized();
    }
    return Eigen::Quaterniond(Eigen::AngleAxisd(angle, theta / angle));
}

// The rotation vector of q, with angle in [0, π].
inline Eigen::Vector3d log(const Eigen::Quaterniond& q) {
    Eigen::Quaterniond u = q.normalized();
    if (u.w() < 0) u.coeffs() = -u.coeffs();  // the shorter way round
    const double sin_half = u.vec().norm();
    if (sin_half < 1e-9) return 2.0 * u.vec();
    const double angle = 2.0 * std::atan2(sin_half, u.w());
    return u.vec() * (angle / sin_half);
}

inline Eigen::Vector3d log(const Eigen::Matrix3d& r) { return log(Eigen::Quaterniond(r)); }

// Angle in radians between two rotations.
inline double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
    return log(a.conjugate() * b).norm();
}

}  // namespace a4d::so3
