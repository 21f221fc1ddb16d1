// Skinned models posed on the CPU: the node transforms of an animation clip at a time (or any
// local transforms a joint stream gives), the joint matrices of each skin, and every vertex
// skinned by linear blending — the same arithmetic the ID pass's vertex shader does, so an exact
// gaze hit on a moving person uses exactly the triangle the GPU drew.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "attention4d/engine/scene_data.hpp"

namespace a4d {

// parent_from_node = T · R · S, glTF's composition of a node's translation, rotation and scale.
Eigen::Matrix4d compose_trs(const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation, const Eigen::Vector3d& scale);

// Each node's parent_from_node in the rest pose.
std::vector<Eigen::Matrix4d> rest_locals(const SceneData& model);

// Each node's parent_from_node with animation clip `animation` at `time` seconds (clamped to the
// clip; nodes the clip does not drive keep their rest transform).
std::vector<Eigen::Matrix4d> animated_locals(const SceneData& model, std::size_t animation, double time);

// A model in one pose: what the renderer needs (joint matrices) and what exact hits need
// (skinned positions), with the bounds culling needs.
struct SkinPose {
    std::vector<std::vector<Eigen::Matrix4f>> joint_matrices;  // per skin, per joint: model_from_bind-pose-vertex
    std::vector<Eigen::Vector3f> positions;                    // every vertex of the model, model frame, posed
    std::vector<Eigen::AlignedBox3d> part_bounds;              // per part, in part coordinates, posed
};

// Poses the model with the given local node transforms (one per node).
std::shared_ptr<const SkinPose> pose_model(const SceneData& model, const std::vector<Eigen::Matrix4d>& locals);

// The model frozen in a pose: vertices moved where the pose puts them, skins dropped, primitive
// ids unchanged (for oracles that cast rays on posed triangles, and for exports).
SceneData posed_copy(const SceneData& model, const SkinPose& pose);

// The three model-space corners of a primitive in a pose (null: the rest pose); false when out of range.
bool posed_triangle(const SceneData& model, const SkinPose* pose, std::uint32_t primitive, Eigen::Vector3d corners[3],
                    const Part** part = nullptr);

}  // namespace a4d
