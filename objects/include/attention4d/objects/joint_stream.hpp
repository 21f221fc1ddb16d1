// Joint streams: how an external body estimator (a FrankMocap/SMPL-X fit, a motion-capture
// suit) drives a skinned person. JSON lines, one body pose each:
//   {"t": 3.20, "object": "person", "root": [tx, ty, tz, qx, qy, qz, qw], "frame": "world",
//    "joints": {"Hips": [qx, qy, qz, qw], "Spine": [qx, qy, qz, qw], ...}}
// `root` places the model's frame (object → world, or → the scene camera at t with
// "frame": "camera"); each joint, named as the glTF node it is, gets its local rotation (parent
// frame); joints a line does not name keep their rest rotation.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "attention4d/engine/scene_data.hpp"
#include "attention4d/objects/pose_stream.hpp"

namespace a4d {

struct JointSample {
    double time = 0;
    Eigen::Isometry3d root = Eigen::Isometry3d::Identity();
    bool camera_frame = false;
    std::map<std::string, Eigen::Quaterniond> rotations;  // by joint (node) name
};

// By object name, each sorted by time. Throws a4d::Error naming the file and line.
std::map<std::string, std::vector<JointSample>> read_joint_stream(const std::string& path);

// One line of a joint stream for `object` (no newline), as read_joint_stream reads it back.
std::string joint_stream_line(const std::string& object, const JointSample& sample);

// One person's body over time, interpolated (root linearly and spherically, joints spherically)
// between samples no further apart than `max_gap`, never extrapolated.
class JointTrack {
public:
    // Throws a4d::Error naming `source` when a sample names a joint the model lacks (the error
    // lists the model's node names). Camera-frame roots go through `camera_pose_at`; samples
    // without a camera pose are dropped.
    JointTrack(std::vector<JointSample> samples, const SceneData& model, const CameraPoseAt& camera_pose_at, double max_gap,
               const std::string& source);

    struct Body {
        Eigen::Isometry3d world_from_object;
        std::vector<Eigen::Matrix4d> locals;  // per node of the model, for pose_model()
    };
    std::optional<Body> at(double time) const;
    std::size_t size() const { return samples_.size(); }

private:
    const SceneData& model_;
    std::vector<JointSample> samples_;
    std::map<std::string, int> node_of_;
    double max_gap_;
};

}  // namespace a4d
