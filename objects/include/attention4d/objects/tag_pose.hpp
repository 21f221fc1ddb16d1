// The pose of a tag, or of a board of several tags, in the camera frame from its detected
// corners: an initial solution for the square (OpenCV's IPPE for one tag, the best of the tags'
// for a board), refined by Levenberg–Marquardt on every corner through the calibrated lens.
#pragma once

#include <map>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "attention4d/core/camera.hpp"
#include "attention4d/core/lens_distortion.hpp"
#include "attention4d/objects/tag_detector.hpp"

namespace a4d {

// A tag's own frame (libapriltag's): origin at the tag's centre, x to the right and y down as
// printed, z into the surface; corners at (∓s/2, ±s/2, 0) in detection order.
std::array<Eigen::Vector3d, 4> tag_corners(double tag_size);

struct TagPose {
    Pose camera_from_tag = Pose::Identity();  // of the tag, or of the board's frame
    double reprojection_rms_px = 0;           // over the corners used
    int tags_used = 0;
    std::vector<TagDetection> fitted;         // estimate_board_pose: the detections it was fitted to
};

// One tag of `tag_size` metres (the black square's edge).
TagPose estimate_tag_pose(const TagDetection& detection, const CalibratedCamera& camera, double tag_size);

// Several tags rigidly placed on one object: each with its pose in the board's frame.
struct TagBoard {
    double tag_size = 0;
    std::map<int, Pose> board_from_tag;
};

// The board's pose from whichever of its tags were detected; nullopt when none was. An id
// detected twice (another tag in view with one of the board's ids) counts once, where the
// board's other tags put it, and not at all when it lies nowhere near there.
std::optional<TagPose> estimate_board_pose(const std::vector<TagDetection>& detections, const TagBoard& board,
                                           const CalibratedCamera& camera);

}  // namespace a4d
