#include "attention4d/objects/joint_stream.hpp"

#include <algorithm>
#include <cmath>

#include "attention4d/core/error.hpp"
#include "attention4d/engine/skinning.hpp"
#include "json_fields.hpp"

namespace a4d {

std::map<std::string, std::vector<JointSample>> read_joint_stream(const std::string& path) {
    std::map<std::string, std::vector<JointSample>> out;
    json_fields::for_each_line(path, "joint stream", [&](const nlohmann::json& j, const std::string& where) {
        JointSample s;
        if (!j.contains("t") || !j["t"].is_number() || !std::isfinite(j["t"].get<double>())) throw Error(where + ": \"t\" is missing or not a number");
        s.time = j["t"].get<double>();
        if (!j.contains("object") || !j["object"].is_string()) throw Error(where + ": \"object\" is missing");
        if (!j.contains("root")) throw Error(where + ": \"root\" must be [tx, ty, tz, qx, qy, qz, qw]");
        s.root = json_fields::pose(j["root"], where + ": \"root\"");
        if (j.contains("frame")) {
            const std::string frame = j["frame"].is_string() ? j["frame"].get<std::string>() : "";
            if (frame != "world" && frame != "camera") throw Error(where + ": \"frame\" must be \"world\" or \"camera\"");
            s.camera_frame = frame == "camera";
        }
        if (j.contains("joints")) {
            if (!j["joints"].is_object()) throw Error(where + ": \"joints\" must map joint names to [qx, qy, qz, qw]");
            for (const auto& [name, rotation] : j["joints"].items()) {
                s.rotations[name] = json_fields::quaternion(rotation, where + ": joint '" + name + "'");
            }
        }
        out[j["object"].get<std::string>()].push_back(std::move(s));
    });
    for (auto& [object, samples] : out) {
        std::stable_sort(samples.begin(), samples.end(), [](const JointSample& a, const JointSample& b) { return a.time < b.time; });
    }
    return out;
}

std::string joint_stream_line(const std::string& object, const JointSample& sample) {
    const auto quaternion = [](const Eigen::Quaterniond& q) { return nlohmann::json{q.x(), q.y(), q.z(), q.w()}; };
    const Eigen::Vector3d p = sample.root.translation();
    const Eigen::Quaterniond q(sample.root.linear());
    nlohmann::json joints = nlohmann::json::object();
    for (const auto& [name, rotation] : sample.rotations) joints[name] = quaternion(rotation);
    nlohmann::json line = {{"t", sample.time}, {"object", object}, {"root", {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()}},
                           {"frame", sample.camera_frame ? "camera" : "world"}, {"joints", joints}};
    return line.dump();
}

JointTrack::JointTrack(std::vector<JointSample> samples, const SceneData& model, const CameraPoseAt& camera_pose_at, double max_gap,
                       const std::string& source)
    : model_(model), max_gap_(max_gap) {
    // A joint by its name: the skins' joints first (a mesh's node may share a joint's name).
    for (const Skin& skin : model.skins)
        for (const int joint : skin.joints) node_of_.emplace(model.nodes[static_cast<std::size_t>(joint)].name, joint);
    for (std::size_t n = 0; n < model.nodes.size(); ++n) node_of_.emplace(model.nodes[n].name, static_cast<int>(n));
    for (JointSample& s : samples) {
        for (const auto& [name, rotation] : s.rotations) {
            if (!node_of_.count(name)) {
                std::string known;
                for (const Node& node : model.nodes) known += (known.empty() ? "" : ", ") + ("'" + node.name + "'");
                throw Error(source + ": joint '" + name + "' is not a node of " + model.source + " (its nodes: " + known + ")");
            }
        }
        if (s.camera_frame) {
            const auto camera = camera_pose_at ? camera_pose_at(s.time) : std::nullopt;
            if (!camera) continue;
            s.root = *camera * s.root;
            s.camera_frame = false;
        }
        samples_.push_back(std::move(s));
    }
}

std::optional<JointTrack::Body> JointTrack::at(double time) const {
    if (samples_.empty() || time < samples_.front().time || time > samples_.back().time) return std::nullopt;
    auto after = std::lower_bound(samples_.begin(), samples_.end(), time, [](const JointSample& s, double t) { return s.time < t; });
    auto before = after->time == time ? after : std::prev(after);
    if (after->time - before->time > max_gap_) return std::nullopt;
    const double u = after == before ? 0.0 : (time - before->time) / (after->time - before->time);
    Body body;
    const Eigen::Quaterniond r0(before->root.linear()), r1(after->root.linear());
    body.world_from_object = Eigen::Isometry3d::Identity();
    body.world_from_object.linear() = r0.slerp(u, r1).toRotationMatrix();
    body.world_from_object.translation() = (1 - u) * before->root.translation() + u * after->root.translation();
    // Each joint between its rotation in the two samples (a joint a sample does not name is at
    // its rest rotation there).
    std::vector<Eigen::Quaterniond> from(model_.nodes.size()), to(model_.nodes.size());
    for (std::size_t n = 0; n < model_.nodes.size(); ++n) from[n] = to[n] = model_.nodes[n].rotation;
    for (const auto& [name, q] : before->rotations) from[static_cast<std::size_t>(node_of_.at(name))] = q;
    for (const auto& [name, q] : after->rotations) to[static_cast<std::size_t>(node_of_.at(name))] = q;
    std::vector<Eigen::Quaterniond> rotation(model_.nodes.size());
    for (std::size_t n = 0; n < model_.nodes.size(); ++n) rotation[n] = from[n].slerp(u, to[n]);
    body.locals.resize(model_.nodes.size());
    for (std::size_t n = 0; n < model_.nodes.size(); ++n) {
        const Node& node = model_.nodes[n];
        body.locals[n] = node.has_matrix ? node.local : compose_trs(node.translation, rotation[n], node.scale);
    }
    return body;
}

}  // namespace a4d
