// objects.json: the objects that are not part of the static map — what each looks like (a glTF
// model), what it is (a category: "object", "human", or any label of the user's), where it is over
// time (its pose source), when it is there, and its AOI definitions. The file format: docs/formats.md.
//
//   {"objects": [
//     {"name": "mug", "model": "models/mug.glb", "category": "object",
//      "visible": [0.0, 95.5],                      // optional: seconds on the recording's clock
//      "aoi": "mug_aoi.json",                       // optional: an AOI file (gaze/aoi_labels.hpp)
//      "pose": {"source": "apriltag", "family": "tag36h11", "tag_size": 0.05,
//               "tags": [{"id": 3, "object_from_tag": [tx, ty, tz, qx, qy, qz, qw]}],
//               "smoothing_s": 0.1, "max_gap_s": 0.5,
//               "predict_s": 0.4,                   // optional: carried on unseen (pose_track.hpp)
//               "transfer": "srgb"}},                // optional: the video's encoding of light
//     {"name": "robot", "model": "robot.glb", "category": "robot",
//      "pose": {"source": "stream", "file": "robot_poses.jsonl", "object": "robot", "max_gap_s": 0.2}},
//     {"name": "sign", "model": "sign.glb", "pose": {"source": "fixed", "world_from_object": [...]}},
//     {"name": "anchor", "model": "board.glb", "pose": {"source": "fixed", "world_from_object": [...],
//      "tag_size": 0.1, "tags": [...]}},             // tags on a fixed object anchor the map (initial pose)
//     {"name": "walker", "model": "CesiumMan.glb", "category": "human",
//      "pose": {"source": "animation", "clip": "Walk", "world_from_object": [...], "start_s": 0, "speed": 1, "loop": true}},
//     {"name": "person", "model": "person.glb", "category": "human",
//      "pose": {"source": "joints", "file": "body.jsonl", "object": "person", "max_gap_s": 0.2}},
//     {"name": "P02", "model": "figure.glb", "category": "human", "node_aois": true, "wearer": true,
//      "pose": {"source": "joints", "file": "P02_joints.jsonl"}}]}
// `node_aois`: the model's named nodes are its AOIs (as the map's are without --map-aoi);
// `wearer`: another wearer of a joint recording — gaze_hits.csv says per sample when they are absent.
//
// Paths are relative to the objects file. Poses are TUM order: translation, then quaternion x y z w.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "attention4d/objects/transfer_curve.hpp"

namespace a4d {

enum class ObjectPoseSource { fixed, stream, apriltag, animation, joints };

struct TagMount {
    int id = 0;
    Eigen::Isometry3d object_from_tag = Eigen::Isometry3d::Identity();
};

struct PoseSourceSpec {
    ObjectPoseSource source = ObjectPoseSource::fixed;
    Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();  // fixed, animation
    std::string stream_file;    // stream, joints: the JSON-lines file
    std::string stream_object;  // stream, joints: the name its lines use (default: the object's name)
    std::string clip;           // animation: the glTF clip's name, or its index as a number; empty: the first
    double start_s = 0;         // animation: recording time of the clip's time 0
    double speed = 1;           // animation: clip seconds per recording second
    bool loop = true;           // animation: repeat the clip (else hold its last pose)
    std::string family = "tag36h11";  // apriltag
    double tag_size = 0;              // apriltag: black square edge, metres
    std::vector<TagMount> tags;       // apriltag: the tags on the object (a board when several); fixed: anchor tags
    double smoothing_s = 0;           // apriltag and stream: centred averaging window
    double max_gap_s = 0.5;           // longest gap interpolated across
    // apriltag: how long, seconds, an object whose tags are not seen is carried on from its
    // nearest sighting at its velocity (held where none is known) before it is absent.
    double predict_s = 0.4;
    TransferCurve transfer = TransferCurve::srgb;  // apriltag and anchor tags: how the video's values encode light
};

struct ObjectSpec {
    std::string name;
    std::string model;          // glTF file, resolved against the objects file's folder
    std::string category_name = "object";
    std::uint8_t category = 2;  // the category target's value (Category::object, human, or a user label's)
    std::optional<std::pair<double, double>> visible;  // [from, to] seconds; none: always
    std::string aoi_file;       // resolved; empty: none
    bool aois_from_node_names = false;  // without aoi_file: the model's named nodes are its AOIs
    bool wearer = false;        // another wearer of a joint recording (gaze_hits.csv's absent_wearers)
    PoseSourceSpec pose;
};

// Reads objects.json; throws a4d::Error naming the file, the object and what is wrong. Category
// names "map", "object" and "human" take the engine's values 1–3; other labels get 4, 5, … in
// order of first appearance.
std::vector<ObjectSpec> read_objects_file(const std::string& path);

}  // namespace a4d
