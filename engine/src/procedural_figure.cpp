// The bundled walking person: a skeleton of 15 joints, one skin over a mesh of tapered boxes, and
// a looping "Walk" clip. Conventions as CesiumMan's, which the synth was written for: metres,
// y up, feet on the floor at the origin, facing +z (so the figure's left is +x).
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include "attention4d/engine/procedural_scenes.hpp"
#include "scene_builder.hpp"

namespace a4d {

namespace {

using procedural::Builder;
using procedural::rgba;
using std::numbers::pi;

constexpr double kDegree = pi / 180.0;
constexpr double kWalkCycle = 1.1;    // s, one stride of each leg
constexpr int kWalkKeys = 24;         // keyframe intervals per cycle (the last key repeats the first)
constexpr double kHipHeight = 0.95;   // m, the hips joint in the rest pose

struct JointSpec {
    const char* name;
    const char* parent;  // nullptr: the skeleton's root
    Eigen::Vector3d position;  // model frame, rest pose
};

// Rest pose: standing, arms down. Shoulders sit just outside the chest so swinging arms clear it.
const std::array<JointSpec, 15> kJoints = {{
    {"hips", nullptr, {0, kHipHeight, 0}},
    {"spine", "hips", {0, 1.05, 0}},
    {"chest", "spine", {0, 1.25, 0}},
    {"neck", "chest", {0, 1.47, 0}},
    {"head", "neck", {0, 1.55, 0}},
    {"left_upper_arm", "chest", {0.215, 1.43, 0}},
    {"left_lower_arm", "left_upper_arm", {0.215, 1.14, 0}},
    {"right_upper_arm", "chest", {-0.215, 1.43, 0}},
    {"right_lower_arm", "right_upper_arm", {-0.215, 1.14, 0}},
    {"left_upper_leg", "hips", {0.095, 0.92, 0}},
    {"left_lower_leg", "left_upper_leg", {0.095, 0.50, 0}},
    {"left_foot", "left_lower_leg", {0.095, 0.08, 0}},
    {"right_upper_leg", "hips", {-0.095, 0.92, 0}},
    {"right_lower_leg", "right_upper_leg", {-0.095, 0.50, 0}},
    {"right_foot", "right_lower_leg", {-0.095, 0.08, 0}},
}};

// One body segment: a box from `start` to `end`, tapering from half-extents `start_half` to
// `end_half` (across x, and across the other axis perpendicular to the bone). An end that meets
// the next segment at a bending joint is weighted half to each joint, so knees and elbows bend
// instead of folding the boxes into each other.
struct SegmentSpec {
    std::string joint;
    Eigen::Vector3d start, end;
    Eigen::Vector2d start_half, end_half;
    std::uint32_t color;
    std::string start_blend = {};  // the joint that shares the start ring's weight ("": none)
    std::string end_blend = {};
};

std::vector<SegmentSpec> segments() {
    const std::uint32_t shirt = rgba(40, 110, 175), trousers = rgba(55, 55, 70),
                        skin = rgba(225, 175, 130), shoes = rgba(45, 30, 20);
    std::vector<SegmentSpec> s = {
        {"hips", {0, 0.86, 0}, {0, 1.05, 0}, {0.16, 0.10}, {0.155, 0.095}, trousers},
        {"spine", {0, 1.05, 0}, {0, 1.26, 0}, {0.15, 0.09}, {0.16, 0.10}, shirt},
        {"chest", {0, 1.25, 0}, {0, 1.47, 0}, {0.16, 0.105}, {0.16, 0.10}, shirt},
        {"neck", {0, 1.46, 0}, {0, 1.56, 0}, {0.045, 0.045}, {0.045, 0.045}, skin},
        {"head", {0, 1.55, 0}, {0, 1.75, 0}, {0.08, 0.095}, {0.075, 0.09}, skin},
    };
    for (const double side : {1.0, -1.0}) {
        const std::string p = side > 0 ? "left_" : "right_";
        auto name = [&](const char* joint) { return p + joint; };
        const double arm = 0.215 * side, leg = 0.095 * side;
        s.push_back({name("upper_arm"), {arm, 1.45, 0}, {arm, 1.14, 0}, {0.05, 0.05}, {0.045, 0.045}, shirt, "", name("lower_arm")});
        s.push_back({name("lower_arm"), {arm, 1.14, 0}, {arm, 0.80, 0}, {0.042, 0.042}, {0.035, 0.035}, skin, name("upper_arm")});
        s.push_back({name("upper_leg"), {leg, 0.96, 0}, {leg, 0.50, 0}, {0.075, 0.08}, {0.06, 0.06}, trousers, "hips", name("lower_leg")});
        s.push_back({name("lower_leg"), {leg, 0.50, 0}, {leg, 0.08, 0}, {0.058, 0.058}, {0.045, 0.045}, trousers, name("upper_leg"), name("foot")});
        s.push_back({name("foot"), {leg, 0.04, -0.06}, {leg, 0.04, 0.18}, {0.05, 0.04}, {0.05, 0.04}, shoes, name("lower_leg")});
    }
    return s;
}

// Each face of each segment gets its own cell of the UV square, so attention on one face of
// the body does not show on every face (the ID texture is laid out by UV).
struct UvAtlas {
    int cells_per_side;
    int next = 0;
    Eigen::Vector2f at(int cell, float s, float t) const {
        const float size = 1.0f / cells_per_side, inset = 0.05f * size;
        const float u0 = (cell % cells_per_side) * size + inset, v0 = (cell / cells_per_side) * size + inset;
        return {u0 + s * (size - 2 * inset), v0 + t * (size - 2 * inset)};
    }
};

// The figure's mesh comes in three parts, each its own node, so that a hit names what it landed
// on (AOIs from node names): the face (the head's front), the rest of the head with the neck, and
// the body. Another wearer's face is what mutual gaze is about.
struct MeshRegion {
    const char* node;
    std::vector<Vertex> vertices;
    std::vector<VertexSkin> weights;
    std::vector<std::uint32_t> indices;
};
enum RegionIndex { kFace = 0, kHead = 1, kBody = 2 };

RegionIndex region_of(const SegmentSpec& segment, const Eigen::Vector3d& outward) {
    if (segment.joint == "head" && outward.z() > 0.5) return kFace;  // the figure faces +z
    return segment.joint == "head" || segment.joint == "neck" ? kHead : kBody;
}

// Appends one segment's faces: four sides with a ring of vertices at mid-length (the ends bend
// with a neighbour, the middle follows its own joint only) and two end caps, each into its
// region. Triangles wind counter-clockwise seen from outside.
void add_segment(const SegmentSpec& segment, const std::map<std::string, int>& joint_index, UvAtlas& atlas, std::array<MeshRegion, 3>& regions) {
    const Eigen::Vector3d axis = (segment.end - segment.start).normalized();
    const Eigen::Vector3d across = Eigen::Vector3d::UnitX();  // every bone lies in a y–z plane
    const Eigen::Vector3d other = axis.cross(across);         // (axis, across, other) is right-handed
    const std::array<double, 3> rings = {0.0, 0.5, 1.0};
    const int own = joint_index.at(segment.joint);
    auto skin_at = [&](double along) {
        VertexSkin w;
        const std::string& blend = along == 0.0 ? segment.start_blend : along == 1.0 ? segment.end_blend : segment.joint;
        const bool blended = blend != segment.joint && !blend.empty();
        w.joints[0] = static_cast<std::uint16_t>(own);
        w.weights[0] = blended ? 0.5f : 1.0f;
        if (blended) {
            w.joints[1] = static_cast<std::uint16_t>(joint_index.at(blend));
            w.weights[1] = 0.5f;
        }
        return w;
    };
    auto centre_at = [&](double along) { return segment.start + along * (segment.end - segment.start); };
    auto half_at = [&](double along) { return (segment.start_half + along * (segment.end_half - segment.start_half)).eval(); };
    auto emit = [&](MeshRegion& region, const Eigen::Vector3d& p, const Eigen::Vector2f& uv, double along) {
        std::vector<Vertex>& vertices = region.vertices;
        Vertex v{};
        for (int c = 0; c < 3; ++c) v.position[c] = static_cast<float>(p[c]);
        v.uv[0] = uv.x();
        v.uv[1] = uv.y();
        v.color = segment.color;
        vertices.push_back(v);
        region.weights.push_back(skin_at(along));
        return static_cast<std::uint32_t>(vertices.size() - 1);
    };

    // Sides: outward normal n (half-extent h_n), lateral t = axis × n (half-extent h_t).
    const std::array<std::pair<Eigen::Vector3d, int>, 4> sides = {{{across, 0}, {other, 1}, {-across, 0}, {-other, 1}}};
    for (const auto& [normal, normal_component] : sides) {
        const Eigen::Vector3d lateral = axis.cross(normal);
        MeshRegion& region = regions[region_of(segment, normal)];
        const int cell = atlas.next++;
        std::array<std::uint32_t, 6> ring_vertices{};
        for (std::size_t r = 0; r < rings.size(); ++r) {
            const Eigen::Vector2d half = half_at(rings[r]);
            const double h_n = half[normal_component], h_t = half[1 - normal_component];
            const Eigen::Vector3d middle = centre_at(rings[r]) + h_n * normal;
            const float t = static_cast<float>(rings[r]);
            ring_vertices[r * 2] = emit(region, middle - h_t * lateral, atlas.at(cell, 0, t), rings[r]);
            ring_vertices[r * 2 + 1] = emit(region, middle + h_t * lateral, atlas.at(cell, 1, t), rings[r]);
        }
        for (std::size_t r = 0; r + 1 < rings.size(); ++r) {
            const std::uint32_t a = ring_vertices[r * 2], b = ring_vertices[r * 2 + 1];
            const std::uint32_t c = ring_vertices[r * 2 + 3], d = ring_vertices[r * 2 + 2];
            region.indices.insert(region.indices.end(), {a, b, c, a, c, d});
        }
    }
    // Caps: the end faces along +axis, the start along −axis.
    for (const double along : {0.0, 1.0}) {
        const Eigen::Vector2d half = half_at(along);
        const Eigen::Vector3d e1 = along == 1.0 ? Eigen::Vector3d(2 * half[0] * across) : Eigen::Vector3d(2 * half[1] * other);
        const Eigen::Vector3d e2 = along == 1.0 ? Eigen::Vector3d(2 * half[1] * other) : Eigen::Vector3d(2 * half[0] * across);
        const Eigen::Vector3d origin = centre_at(along) - 0.5 * e1 - 0.5 * e2;
        MeshRegion& region = regions[region_of(segment, along == 1.0 ? axis : Eigen::Vector3d(-axis))];
        const int cell = atlas.next++;
        const std::uint32_t a = emit(region, origin, atlas.at(cell, 0, 0), along);
        const std::uint32_t b = emit(region, origin + e1, atlas.at(cell, 1, 0), along);
        const std::uint32_t c = emit(region, origin + e1 + e2, atlas.at(cell, 1, 1), along);
        const std::uint32_t d = emit(region, origin + e2, atlas.at(cell, 0, 1), along);
        region.indices.insert(region.indices.end(), {a, b, c, a, c, d});
    }
}

// Joint angles of the walk at phase φ (radians into the cycle). Sign conventions: a turn about
// +x by a positive angle swings a limb hanging down (−y) backwards (−z). The left leg swings
// forward during φ ∈ (−π/2, π/2); the arms swing against the legs of their side; the pelvis
// and shoulders turn against each other; the hips are lowest when the stride is longest (both
// feet down), which keeps the feet near the floor throughout.
struct WalkPose {
    std::map<std::string, Eigen::Quaterniond> rotations;
    double hip_drop = 0;
};

WalkPose walk_pose(double phase) {
    const double swing = 25 * kDegree, arm_swing = 18 * kDegree;
    auto about_x = [](double angle) { return Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX())); };
    auto about_y = [](double angle) { return Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY())); };
    WalkPose pose;
    pose.hip_drop = 0.05 * std::sin(phase) * std::sin(phase);
    pose.rotations["hips"] = about_y(-4 * kDegree * std::sin(phase));
    pose.rotations["spine"] = about_y(8 * kDegree * std::sin(phase));
    for (const double side : {1.0, -1.0}) {
        const std::string p = side > 0 ? "left_" : "right_";
        const double leg = -side * swing * std::sin(phase);
        // Knee: nearly straight in stance, bent most in mid-swing (a narrow bump round it).
        const double swing_phase = 0.5 * (1 + side * std::cos(phase));
        const double knee = 5 * kDegree + 50 * kDegree * swing_phase * swing_phase * swing_phase;
        pose.rotations[p + "upper_leg"] = about_x(leg);
        pose.rotations[p + "lower_leg"] = about_x(knee);
        pose.rotations[p + "foot"] = about_x(-0.7 * (leg + knee));  // the sole stays roughly level
        const double arm = side * arm_swing * std::sin(phase);
        pose.rotations[p + "upper_arm"] = about_x(arm);
        // Elbow: bent a little, more while its arm is forward (a turn about −x lifts the forearm).
        pose.rotations[p + "lower_arm"] = about_x(-(12 + 12 * 0.5 * (1 - side * std::sin(phase))) * kDegree);
    }
    return pose;
}

Animation walk_clip(const std::map<std::string, int>& joint_index) {
    Animation clip;
    clip.name = "Walk";
    clip.duration = kWalkCycle;
    std::vector<WalkPose> keys;
    std::vector<double> times;
    for (int k = 0; k <= kWalkKeys; ++k) {
        times.push_back(kWalkCycle * k / kWalkKeys);
        keys.push_back(walk_pose(2 * pi * (k % kWalkKeys) / kWalkKeys));  // the last key is the first: a seamless loop
    }
    for (const auto& [name, ignored] : keys[0].rotations) {
        AnimationSampler sampler;
        sampler.times = times;
        Eigen::Quaterniond previous = Eigen::Quaterniond::Identity();
        for (const WalkPose& key : keys) {
            Eigen::Quaterniond q = key.rotations.at(name);
            if (previous.dot(q) < 0) q.coeffs() = -q.coeffs();  // the short way round between keys
            sampler.values.emplace_back(q.x(), q.y(), q.z(), q.w());
            previous = q;
        }
        clip.samplers.push_back(std::move(sampler));
        clip.channels.push_back({joint_index.at(name), AnimationChannel::Path::rotation, static_cast<int>(clip.samplers.size() - 1)});
    }
    AnimationSampler bob;
    bob.times = times;
    for (const WalkPose& key : keys) bob.values.emplace_back(0, kHipHeight - key.hip_drop, 0, 0);
    clip.samplers.push_back(std::move(bob));
    clip.channels.push_back({joint_index.at("hips"), AnimationChannel::Path::translation, static_cast<int>(clip.samplers.size() - 1)});
    return clip;
}

}  // namespace

SceneData make_walking_figure() {
    Builder b;
    b.scene.source = "procedural:walking_figure";
    std::map<std::string, int> joint_index;
    Skin skin;
    skin.name = "walking_figure";
    for (const JointSpec& spec : kJoints) {
        const int node = b.add_node(spec.name);
        Node& n = b.scene.nodes[static_cast<std::size_t>(node)];
        const Eigen::Vector3d parent_position = spec.parent ? kJoints[static_cast<std::size_t>(joint_index.at(spec.parent))].position
                                                            : Eigen::Vector3d::Zero();
        n.parent = spec.parent ? joint_index.at(spec.parent) : -1;
        n.translation = spec.position - parent_position;
        n.model_from_node.topRightCorner<3, 1>() = spec.position;
        joint_index[spec.name] = node;  // node index = index in the skin's joint list
        skin.joints.push_back(node);
        Eigen::Matrix4d joint_from_model = Eigen::Matrix4d::Identity();
        joint_from_model.topRightCorner<3, 1>() = -spec.position;  // the rest pose turns no joint
        skin.inverse_bind.push_back(joint_from_model);
    }
    b.scene.skins.push_back(std::move(skin));

    std::array<MeshRegion, 3> regions{{{"face", {}, {}, {}}, {"head_and_neck", {}, {}, {}}, {"body", {}, {}, {}}}};
    const std::vector<SegmentSpec> specs = segments();
    UvAtlas atlas{static_cast<int>(std::ceil(std::sqrt(6.0 * specs.size())))};
    for (const SegmentSpec& segment : specs) add_segment(segment, joint_index, atlas, regions);
    const int material = b.add_material("figure", -1);
    for (MeshRegion& region : regions) {
        const std::size_t part = b.add_part(region.vertices, region.indices, material, b.add_node(region.node), true);
        b.scene.parts[part].skin = 0;
        b.scene.vertex_skins.insert(b.scene.vertex_skins.end(), region.weights.begin(), region.weights.end());
    }
    b.scene.animations.push_back(walk_clip(joint_index));
    return b.finish();
}

}  // namespace a4d
