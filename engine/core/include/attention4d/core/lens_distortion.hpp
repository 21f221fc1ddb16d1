// Lens distortion in OpenCV's model: k1 k2 p1 p2 [k3 [k4 k5 k6]] — Brown with 5 coefficients
// (Tobii Pro Glasses 3), rational with 8 (Pupil Labs). The renderer draws pinhole images; these
// functions move between a real camera's distorted pixels and pinhole rays.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "attention4d/core/camera.hpp"

namespace a4d {

// A scene camera as calibrated: pinhole intrinsics of the distorted image plus its distortion.
struct CalibratedCamera {
    PinholeIntrinsics intrinsics;
    std::vector<double> distortion;  // 4, 5 or 8 OpenCV coefficients; empty: no distortion
};

// Distorts a normalized pinhole point (x/z, y/z). Throws a4d::Error for a wrong coefficient count.
Eigen::Vector2d distort_normalized(const std::vector<double>& distortion, const Eigen::Vector2d& point);
// The inverse: the normalized pinhole point that distorts to `distorted` (Newton iterations on
// the model's Jacobian, to 1e-12).
Eigen::Vector2d undistort_normalized(const std::vector<double>& distortion, const Eigen::Vector2d& distorted);

// Pixel (OpenCV convention: centres at integers) of the distorted image → camera-frame ray (z = 1).
Eigen::Vector3d pixel_to_ray(const CalibratedCamera& camera, const Eigen::Vector2d& pixel);
// Camera-frame point → pixel of the distorted image.
Eigen::Vector2d point_to_pixel(const CalibratedCamera& camera, const Eigen::Vector3d& point);

}  // namespace a4d
