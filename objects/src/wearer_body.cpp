#include "attention4d/objects/wearer_body.hpp"

#include <cmath>
#include <vector>

#include "attention4d/core/error.hpp"
#include "attention4d/engine/skinning.hpp"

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
    // The joint of that name (a mesh's node may share it in a user's model).
    int head = -1;
    for (const Skin& skin : model.skins)
        for (const int joint : skin.joints)
            if (head < 0 && model.nodes[static_cast<std::size_t>(joint)].name == figure.head_joint) head = joint;
    if (head < 0) throw Error(model.source + ": no joint named '" + figure.head_joint + "' (the wearer's head joint)");
    // The rest pose's model-frame transforms of the head and its parent, from the nodes' own.
    const std::vector<Eigen::Matrix4d> locals = rest_locals(model);
    const auto rest_global = [&](int node) {
        Eigen::Matrix4d global = Eigen::Matrix4d::Identity();
        for (; node >= 0; node = model.nodes[static_cast<std::size_t>(node)].parent) global = locals[static_cast<std::size_t>(node)] * global;
        return global;
    };
    const Eigen::Matrix4d head_global = rest_global(head);
    const Eigen::Matrix4d parent_global = rest_global(model.nodes[static_cast<std::size_t>(head)].parent);
    const auto rotation_of = [](const Eigen::Matrix4d& m) {
        Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
        for (int c = 0; c < 3; ++c) r.col(c).normalize();  // without the scale
        return r;
    };
    const Eigen::Matrix3d head_rest = rotation_of(head_global), parent_rest = rotation_of(parent_global);
    const Eigen::Vector3d head_position = head_global.topRightCorner<3, 1>();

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
