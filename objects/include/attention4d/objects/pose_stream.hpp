// Pose streams: the hand-off point for any external tracker (motion capture, a learned 6-DoF
// estimator, a robot's own odometry). JSON lines, one pose each:
//   {"t": 12.34, "object": "mug", "pose": [tx, ty, tz, qx, qy, qz, qw], "frame": "world", "confidence": 0.9}
// `t` is seconds on the recording's clock; `pose` is object → frame in TUM order; `frame` is
// "world" (the map's, the default) or "camera" (the scene camera's at time t); `confidence`
// (0..1, default 1) weights smoothing.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "attention4d/objects/pose_track.hpp"

namespace a4d {

struct PoseStreamSample {
    double time = 0;
    std::string object;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    bool camera_frame = false;
    double confidence = 1.0;
};

// Throws a4d::Error naming the file and line of the first malformed line.
std::vector<PoseStreamSample> read_pose_stream(const std::string& path);

// One line of a pose stream (world frame, no newline), as read_pose_stream reads it back.
std::string pose_stream_line(const std::string& object, double time, const Eigen::Isometry3d& world_from_object);

// The camera's pose (camera → world) at a time, or nullopt where it is unknown.
using CameraPoseAt = std::function<std::optional<Eigen::Isometry3d>(double)>;

struct PoseStreamTracks {
    std::map<std::string, PoseTrack> tracks;  // by object name, in the world frame
    std::size_t without_camera_pose = 0;      // camera-frame samples dropped: no camera pose at their time
};

// Per-object tracks in the world frame; camera-frame samples are carried through the camera's
// pose at their own time.
PoseStreamTracks pose_stream_tracks(const std::vector<PoseStreamSample>& samples, const CameraPoseAt& camera_pose_at,
                                    double max_gap = 0.5);

}  // namespace a4d
