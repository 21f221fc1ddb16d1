#include "pose_conversion.hpp"

#include <cmath>
#include <string>

#include "attention4d/core/error.hpp"

namespace a4d::python {

namespace {

Pose from_tum(const double* v) {
    const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    if (!(std::abs(q.norm() - 1.0) < 1e-6)) throw Error("a pose's quaternion (qx qy qz qw) must be a unit one, its norm is " + std::to_string(q.norm()));
    Pose pose = Pose::Identity();
    pose.linear() = q.toRotationMatrix();
    pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    return pose;
}

Pose from_matrix(const double* v) {
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) m(r, c) = v[r * 4 + c];
    if (!m.allFinite() || (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9) throw Error("a 4x4 pose's last row must be 0 0 0 1");
    Pose pose = Pose::Identity();
    pose.matrix() = m;
    return pose;
}

}  // namespace

Pose to_pose(const pybind11::array_t<double, pybind11::array::c_style | pybind11::array::forcecast>& values) {
    if (values.ndim() == 1 && values.shape(0) == 7) return from_tum(values.data());
    if (values.ndim() == 2 && values.shape(0) == 4 && values.shape(1) == 4) return from_matrix(values.data());
    throw Error("a pose is [tx, ty, tz, qx, qy, qz, qw] or a 4x4 matrix");
}

std::vector<Pose> to_poses(const pybind11::array_t<double, pybind11::array::c_style | pybind11::array::forcecast>& values) {
    std::vector<Pose> poses;
    if (values.ndim() == 2 && values.shape(1) == 7) {
        for (pybind11::ssize_t i = 0; i < values.shape(0); ++i) poses.push_back(from_tum(values.data() + i * 7));
    } else if (values.ndim() == 3 && values.shape(1) == 4 && values.shape(2) == 4) {
        for (pybind11::ssize_t i = 0; i < values.shape(0); ++i) poses.push_back(from_matrix(values.data() + i * 16));
    } else {
        throw Error("poses are an N x 7 array of [tx, ty, tz, qx, qy, qz, qw] or an N x 4 x 4 array");
    }
    return poses;
}

}  // namespace a4d::python
