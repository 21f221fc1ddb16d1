#include "attention4d/objects/wearer_body.hpp"

#include <cmath>

#include "attention4d/core/error.hpp"

namespace a4d {

namespace {

// The model's axes in the camera's: model x (left) is the camera's −x, model y (up) its −y
// (the camera's y points down), model z (forward) its z.
Eigen::Matrix3d camera_from_model_axes() { return Eigen::Vector3d(-1, -1, 1).asDiagonal(); }

// An upright frame facing the camera's heading: y along `up`, z the camera's axis flattened onto
// the floor (or, looking straight up or down, the camera's up flattened).
Eigen::Matrix3d upright_facing(const Eigen::Matrix3d& world_from_camera, const Eigen::Vector3d& up_direction) {
    const Eigen::Vector3d up = up_direction.normalized();
    Eigen::Vector3d heading = world_from_camera.col(2) - world_from_camera.col(2).dot(up) * up;
    if (heading.norm() < 1e-6) {
        const Eigen::Vector3d camera_up = -world_from_camera.col(1);
        heading = camera_up - camera_up.dot(up) * up;
    }
    heading.normalize();
    Eigen::Matrix3d r;
    r.col(0) = up.cross(heading);
    r.col(1) = up;
    r.col(2) = heading;
    return r;
}

}  // namespace

JointSample wearer_body(double time, const Eigen::Isometry3d& world_from_camera, const SceneData& model, const WearerFigure& figure,
                        const Eigen::Vector3d& up) {
    const Node* head = nullptr;
    for (const Node& node : model.nodes)
        if (node.name == figure.head_joint) head = &node;
    if (!head) throw Error(model.source + ": no node named '" + figure.head_joint + "' (the wearer's head joint)");
    const Node* parent = head->parent >= 0 ? &model.nodes[static_cast<std::size_t>(head->parent)] : nullptr;
    const Eigen::Matrix3d head_rest = head->model_from_node.topLeftCorner<3, 3>();
    const Eigen::Matrix3d parent_rest = parent ? Eigen::Matrix3d(parent->model_from_node.topLeftCorner<3, 3>()) : Eigen::Matrix3d::Identity();
    const Eigen::Vector3d head_position = head->model_from_node.topRightCorner<3, 1>();

    const Eigen::Matrix3d world_from_head_axes = world_from_camera.linear() * camera_from_model_axes();
    const Eigen::Matrix3d body = upright_facing(world_from_camera.linear(), up);
    // The head's turn relative to the body, in the model frame; the joint's local rotation is
    // that turn carried into its parent's frame (the parent keeps its rest pose).
    const Eigen::Matrix3d turn = body.transpose() * world_from_head_axes;
    JointSample s;
    s.time = time;
    s.rotations[figure.head_joint] = Eigen::Quaterniond(parent_rest.transpose() * turn * head_rest).normalized();
    // The eyes, turned with the head about its joint, land at the camera.
    const Eigen::Vector3d eyes_turned = head_position + turn * (figure.eyes - head_position);
    s.root.linear() = body;
    s.root.translation() = world_from_camera.translation() - body * eyes_turned;
    return s;
}

Eigen::Isometry3d wearer_head_pose(const Eigen::Isometry3d& world_from_camera, const WearerFigure& figure) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = world_from_camera.linear() * camera_from_model_axes();
    pose.translation() = world_from_camera.translation() - pose.linear() * figure.eyes;
    return pose;
}

}  // namespace a4d
