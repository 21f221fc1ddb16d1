// A scene camera's calibration in a file of its own: for recordings that carry none (Pupil Player
// exports), or to replace the one a recording carries. Two forms are read:
//   JSON: {"camera_matrix": [[fx, s, cx], [0, fy, cy], [0, 0, 1]], "dist_coefs": [[k1, k2, p1, p2, …]],
//          "resolution": [width, height]} — OpenCV's camera matrix and distortion, the shape of
//          Pupil Cloud's scene_camera.json ("distortion_coefficients" is taken for "dist_coefs",
//          flat or nested one level; "resolution" is optional);
//   Pupil Capture's <camera>.intrinsics (msgpack, by its extension): {"version": 1,
//          "(W, H)": {"camera_matrix", "dist_coefs", "resolution", "cam_type": "radial"}}.
#pragma once

#include <cstdint>
#include <string>

#include "attention4d/core/lens_distortion.hpp"

namespace a4d {

// The calibration in `path`; its size is the file's "resolution" where it has one, else
// `width` × `height` (the recording's). From a .intrinsics file with several resolutions, the one
// of that size. Throws a4d::Error naming the file and what is wrong (missing, not JSON or msgpack,
// a field missing or of the wrong shape, 4, 5 or 8 distortion coefficients (or none) expected, Pupil's
// fisheye model, which is not OpenCV's).
CalibratedCamera read_camera_file(const std::string& path, std::uint32_t width, std::uint32_t height);

// Writes `camera` in the JSON form above (with its resolution). Throws a4d::Error naming the file
// when it cannot be written.
void write_camera_json(const CalibratedCamera& camera, const std::string& path);

}  // namespace a4d
