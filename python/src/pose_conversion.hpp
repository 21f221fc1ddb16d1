// Poses from Python: [tx, ty, tz, qx, qy, qz, qw] (TUM order, camera → world) or a 4×4 matrix;
// many of them as an N×7 or N×4×4 array.
#pragma once

#include <vector>

#include <pybind11/numpy.h>

#include "attention4d/core/camera.hpp"

namespace a4d::python {

// Throws a4d::Error saying what shape was expected.
Pose to_pose(const pybind11::array_t<double, pybind11::array::c_style | pybind11::array::forcecast>& values);
std::vector<Pose> to_poses(const pybind11::array_t<double, pybind11::array::c_style | pybind11::array::forcecast>& values);

}  // namespace a4d::python
