// Pinhole camera in the OpenCV convention: x right, y down, z forward; pixel (i, j) has its centre
// at (u, v) = (i, j). Poses are camera-to-world (world_from_camera) rigid transforms.
//
// The render pass uses a reversed, infinite-far projection: depth d = near / z in (0, 1], cleared
// to 0 (nothing). Float depth then keeps a near-constant *relative* precision (~1e-7) at every
// distance, which is what ray-distance checks and NID back-projection need.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Geometry>

namespace a4d {

struct PinholeIntrinsics {
    double fx = 0, fy = 0, cx = 0, cy = 0;
    double skew = 0;  // Tobii calibrations carry one; usually 0
    std::uint32_t width = 0, height = 0;
};

using Pose = Eigen::Isometry3d;  // world_from_camera

// Vulkan clip space from the camera frame (reversed infinite depth, near plane `near`).
Eigen::Matrix4d clip_from_camera(const PinholeIntrinsics& intrinsics, double near);

// The intrinsics of a window of the image: pixel (i, j) of the window is pixel (x + i, y + j) of
// the full image. Rendering a small window around a gaze point costs a fraction of the full frame
// (the cost of a CPU driver is per pixel filled and per triangle in view, both of which shrink).
PinholeIntrinsics crop(const PinholeIntrinsics& intrinsics, std::int32_t x, std::int32_t y, std::uint32_t width,
                       std::uint32_t height);

// Camera-frame depth z of a stored depth value (0 → +infinity: nothing was drawn).
double depth_to_z(float stored_depth, double near);

// Direction (not normalized, z = 1) through pixel position (u, v) in the camera frame.
Eigen::Vector3d pixel_direction(const PinholeIntrinsics& intrinsics, double u, double v);

// Projects a camera-frame point to the pixel position (u, v).
Eigen::Vector2d project(const PinholeIntrinsics& intrinsics, const Eigen::Vector3d& camera_point);

// "tx ty tz qx qy qz qw" (TUM order) → pose; throws a4d::Error with the text on bad input.
Pose parse_pose(const std::string& text);
// "fx fy cx cy" plus a size → intrinsics; throws a4d::Error on bad input.
PinholeIntrinsics parse_intrinsics(const std::string& text, std::uint32_t width, std::uint32_t height);
// "WxH" → width, height; throws a4d::Error on bad input.
void parse_size(const std::string& text, std::uint32_t& width, std::uint32_t& height);

// The pose with its rotation projected back onto SO(3) (through a normalized quaternion).
// Isometry3d::inverse() transposes the rotation, so rounding that makes it non-orthonormal grows
// with every product of poses — a constant-velocity guess P·B⁻¹·P triples it each frame.
Pose orthonormalized(const Pose& pose);

// A pose looking from `eye` at `target`, with image "down" (+y) as close to `down` as possible.
Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& down);

}  // namespace a4d
