// How a wearer of eye-tracking glasses appears in the other wearers' worlds (a joint recording,
// docs/study.md#joint-recordings): a skinned person whose head follows the wearer's scene camera
// — the model's eyes at the camera, looking along its axis — and whose body hangs upright below
// the neck, facing where the head faces. Or, for a model without a skin (a head alone), that
// model carried rigidly by the camera.
//
// Model conventions are glTF's and the bundled figure's (CesiumMan's): y up, facing +z, left +x.
#pragma once

#include <string>

#include <Eigen/Geometry>

#include "attention4d/engine/scene_data.hpp"
#include "attention4d/objects/joint_stream.hpp"

namespace a4d {

struct WearerFigure {
    std::string head_joint = "head";  // the node the head turns about (a skinned model)
    // The scene camera's place on the model in its rest pose, model frame: between the eyes, in
    // front of the face. The bundled figure's by default (engine's kFigureEyes).
    Eigen::Vector3d eyes = Eigen::Vector3d(0.0, 1.66, 0.115);
};

// The body a joint stream would give for a wearer whose scene camera is at `world_from_camera`
// (OpenCV axes: x right, y down, z forward) at `time`: root (model → world) upright against
// `up`, facing the camera's heading; the head joint turned by the camera's pitch and roll about
// that heading, so that the eyes land exactly at the camera. Throws a4d::Error naming the model
// when no joint of its skin is named `figure.head_joint`.
JointSample wearer_body(double time, const Eigen::Isometry3d& world_from_camera, const SceneData& model, const WearerFigure& figure,
                        const Eigen::Vector3d& up);

// A model without a skin, carried by the camera: model → world with the eyes at the camera and
// the model's +z along the camera's axis, its +y along the camera's up.
Eigen::Isometry3d wearer_head_pose(const Eigen::Isometry3d& world_from_camera, const WearerFigure& figure);

}  // namespace a4d
