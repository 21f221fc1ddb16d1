#include "attention4d/engine/skinning.hpp"

#include <algorithm>
#include <functional>

#include "attention4d/core/error.hpp"

namespace a4d {

namespace {

// The sampler's value at `time`: keyframe index and blend, as glTF defines each interpolation.
Eigen::Vector4d sample(const AnimationSampler& sampler, double time, bool rotation) {
    const std::size_t keys = sampler.times.size();
    const bool cubic = sampler.interpolation == AnimationSampler::Interpolation::cubic_spline;
    auto value = [&](std::size_t k) { return cubic ? sampler.values[k * 3 + 1] : sampler.values[k]; };
    if (keys == 0) return Eigen::Vector4d::Zero();
    if (time <= sampler.times.front() || keys == 1) return value(0);
    if (time >= sampler.times.back()) return value(keys - 1);
    const std::size_t k = static_cast<std::size_t>(std::upper_bound(sampler.times.begin(), sampler.times.end(), time) - sampler.times.begin()) - 1;
    const double t0 = sampler.times[k], t1 = sampler.times[k + 1], dt = t1 - t0;
    const double u = dt > 0 ? (time - t0) / dt : 0.0;
    switch (sampler.interpolation) {
    case AnimationSampler::Interpolation::step:
        return value(k);
    case AnimationSampler::Interpolation::linear: {
        if (rotation) {
            const Eigen::Quaterniond a(value(k)[3], value(k)[0], value(k)[1], value(k)[2]);
            const Eigen::Quaterniond b(value(k + 1)[3], value(k + 1)[0], value(k + 1)[1], value(k + 1)[2]);
            const Eigen::Quaterniond q = a.normalized().slerp(u, b.normalized());
            return {q.x(), q.y(), q.z(), q.w()};
        }
        return (1 - u) * value(k) + u * value(k + 1);
    }
    case AnimationSampler::Interpolation::cubic_spline: {
        // Hermite with the out-tangent of key k and the in-tangent of key k + 1, scaled by dt.
        const Eigen::Vector4d p0 = value(k), m0 = dt * sampler.values[k * 3 + 2];
        const Eigen::Vector4d p1 = value(k + 1), m1 = dt * sampler.values[(k + 1) * 3];
        const double u2 = u * u, u3 = u2 * u;
        Eigen::Vector4d v = (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * m1;
        if (rotation) v.normalize();
        return v;
    }
    }
    return value(k);
}

}  // namespace

Eigen::Matrix4d compose_trs(const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation, const Eigen::Vector3d& scale) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = rotation.normalized().toRotationMatrix() * scale.asDiagonal();
    m.topRightCorner<3, 1>() = translation;
    return m;
}

std::vector<Eigen::Matrix4d> rest_locals(const SceneData& model) {
    std::vector<Eigen::Matrix4d> locals;
    locals.reserve(model.nodes.size());
    for (const Node& node : model.nodes) locals.push_back(node.has_matrix ? node.local : compose_trs(node.translation, node.rotation, node.scale));
    return locals;
}

std::vector<Eigen::Matrix4d> animated_locals(const SceneData& model, std::size_t animation, double time) {
    if (animation >= model.animations.size()) {
        throw Error(model.source + ": no animation " + std::to_string(animation) + " (it has " + std::to_string(model.animations.size()) + ")");
    }
    const Animation& clip = model.animations[animation];
    std::vector<Eigen::Vector3d> t(model.nodes.size()), s(model.nodes.size());
    std::vector<Eigen::Quaterniond> r(model.nodes.size());
    for (std::size_t n = 0; n < model.nodes.size(); ++n) {
        t[n] = model.nodes[n].translation;
        r[n] = model.nodes[n].rotation;
        s[n] = model.nodes[n].scale;
    }
    const double clamped = std::clamp(time, 0.0, clip.duration);
    for (const AnimationChannel& channel : clip.channels) {
        const std::size_t n = static_cast<std::size_t>(channel.node);
        const AnimationSampler& sampler = clip.samplers[static_cast<std::size_t>(channel.sampler)];
        const bool rotation = channel.path == AnimationChannel::Path::rotation;
        const Eigen::Vector4d v = sample(sampler, clamped, rotation);
        switch (channel.path) {
        case AnimationChannel::Path::translation: t[n] = v.head<3>(); break;
        case AnimationChannel::Path::rotation: r[n] = Eigen::Quaterniond(v[3], v[0], v[1], v[2]).normalized(); break;
        case AnimationChannel::Path::scale: s[n] = v.head<3>(); break;
        }
    }
    std::vector<Eigen::Matrix4d> locals = rest_locals(model);
    for (std::size_t n = 0; n < model.nodes.size(); ++n) {
        if (!model.nodes[n].has_matrix) locals[n] = compose_trs(t[n], r[n], s[n]);
    }
    return locals;
}

std::shared_ptr<const SkinPose> pose_model(const SceneData& model, const std::vector<Eigen::Matrix4d>& locals) {
    if (locals.size() != model.nodes.size()) {
        throw Error(model.source + ": a pose needs one local transform per node (" + std::to_string(model.nodes.size()) + "), got " +
                    std::to_string(locals.size()));
    }
    // Model-space node transforms, parents first (a parent may come after its child in the file).
    std::vector<Eigen::Matrix4d> global(model.nodes.size());
    std::vector<char> done(model.nodes.size(), 0);
    std::function<const Eigen::Matrix4d&(std::size_t)> resolve = [&](std::size_t n) -> const Eigen::Matrix4d& {
        if (!done[n]) {
            const int parent = model.nodes[n].parent;
            global[n] = parent >= 0 ? resolve(static_cast<std::size_t>(parent)) * locals[n] : locals[n];
            done[n] = 1;
        }
        return global[n];
    };
    auto pose = std::make_shared<SkinPose>();
    for (const Skin& skin : model.skins) {
        std::vector<Eigen::Matrix4f> joints;
        for (std::size_t j = 0; j < skin.joints.size(); ++j) {
            joints.push_back((resolve(static_cast<std::size_t>(skin.joints[j])) * skin.inverse_bind[j]).cast<float>());
        }
        pose->joint_matrices.push_back(std::move(joints));
    }
    pose->positions.resize(model.vertices.size());
    for (std::size_t v = 0; v < model.vertices.size(); ++v) {
        pose->positions[v] = Eigen::Vector3f(model.vertices[v].position[0], model.vertices[v].position[1], model.vertices[v].position[2]);
    }
    pose->part_bounds.resize(model.parts.size());
    for (std::size_t p = 0; p < model.parts.size(); ++p) {
        const Part& part = model.parts[p];
        if (part.skin < 0) {
            pose->part_bounds[p] = part.bounds;
            continue;
        }
        const auto& joints = pose->joint_matrices[static_cast<std::size_t>(part.skin)];
        for (std::uint32_t i = 0; i < part.vertex_count; ++i) {
            const std::size_t v = static_cast<std::size_t>(part.vertex_offset) + i;
            const VertexSkin& weights = model.vertex_skins[v];
            // Linear blend skinning, in float as the vertex shader does it.
            Eigen::Matrix4f blend = Eigen::Matrix4f::Zero();
            for (int c = 0; c < 4; ++c) {
                if (weights.weights[c] > 0) blend += weights.weights[c] * joints[weights.joints[c]];
            }
            const Eigen::Vector4f bind(model.vertices[v].position[0], model.vertices[v].position[1], model.vertices[v].position[2], 1.0f);
            pose->positions[v] = (blend * bind).head<3>();
            pose->part_bounds[p].extend(pose->positions[v].cast<double>());
        }
    }
    return pose;
}

SceneData posed_copy(const SceneData& model, const SkinPose& pose) {
    SceneData copy = model;
    for (std::size_t v = 0; v < copy.vertices.size(); ++v) {
        for (int c = 0; c < 3; ++c) copy.vertices[v].position[c] = pose.positions[v][c];
    }
    for (std::size_t p = 0; p < copy.parts.size(); ++p) {
        Part& part = copy.parts[p];
        if (part.skin < 0) continue;
        part.skin = -1;
        part.bounds = pose.part_bounds[p];
        // Cluster bounds follow the posed vertices (the triangle order stays, so ids do).
        for (Cluster& cluster : part.clusters) {
            cluster.bounds.setEmpty();
            for (std::uint32_t i = cluster.first_triangle * 3; i < (cluster.first_triangle + cluster.triangle_count) * 3; ++i) {
                cluster.bounds.extend(pose.positions[copy.indices[part.first_index + i] + static_cast<std::uint32_t>(part.vertex_offset)].cast<double>());
            }
        }
        build_cluster_tree(part);
    }
    copy.vertex_skins.clear();
    copy.skins.clear();
    return copy;
}

bool posed_triangle(const SceneData& model, const SkinPose* pose, std::uint32_t primitive, Eigen::Vector3d corners[3], const Part** part_out) {
    const Part* part = model.part_of(primitive);
    if (!part) return false;
    if (!pose || part->skin < 0) return model.triangle(primitive, corners, part_out);
    const std::uint32_t local = primitive - part->triangle_offset;
    for (int k = 0; k < 3; ++k) {
        const std::uint32_t index = model.indices[part->first_index + local * 3 + k] + static_cast<std::uint32_t>(part->vertex_offset);
        corners[k] = pose->positions[index].cast<double>();  // skinned parts' model_from_part is the identity
    }
    if (part_out) *part_out = part;
    return true;
}

}  // namespace a4d
