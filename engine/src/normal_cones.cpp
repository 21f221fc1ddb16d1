#include "attention4d/engine/normal_cones.hpp"

#include <algorithm>
#include <cmath>

namespace a4d {

namespace {

constexpr float kRightAngle = 1.5707963f;

NormalCone with_spread(NormalCone cone, float spread) {
    cone.spread = spread;
    cone.sin_spread = spread < kRightAngle ? std::sin(spread) : 1.0f;
    return cone;
}

// The angle between two unit vectors, exact also where they nearly agree (acos is not).
float angle_between(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

NormalCone cone_of_triangles(const SceneData& scene, const Part& part, std::span<const std::uint32_t> indices) {
    std::vector<Eigen::Vector3f> normals;
    normals.reserve(indices.size() / 3);
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    float area = 0;
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
        Eigen::Vector3f corner[3];
        for (int k = 0; k < 3; ++k) {
            const float* p = scene.vertices[static_cast<std::size_t>(part.vertex_offset) + indices[t + k]].position;
            corner[k] = Eigen::Vector3f(p[0], p[1], p[2]);
        }
        const Eigen::Vector3f twice_area = (corner[1] - corner[0]).cross(corner[2] - corner[0]);
        const float length = twice_area.norm();
        if (!(length > 0)) continue;
        normals.push_back(twice_area / length);
        sum += twice_area;
        area += 0.5f * length;
    }
    NormalCone cone;
    cone.area = area;
    const float length = sum.norm();
    if (normals.empty() || !(length > 0)) return cone;
    cone.axis = sum / length;
    float spread = 0;
    for (const Eigen::Vector3f& n : normals) spread = std::max(spread, angle_between(cone.axis, n));
    return with_spread(cone, spread);
}

NormalCone merge_cones(std::span<const NormalCone> cones) {
    NormalCone merged;
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (const NormalCone& cone : cones) {
        merged.area += cone.area;
        if (cone.area <= 0) continue;  // no triangle with area: nothing to hold
        if (!cone.usable()) return merged;
        sum += cone.area * cone.axis;
    }
    const float length = sum.norm();
    if (!(length > 0)) return merged;
    merged.axis = sum / length;
    float spread = 0;
    for (const NormalCone& cone : cones) {
        if (cone.area > 0) spread = std::max(spread, angle_between(merged.axis, cone.axis) + cone.spread);
    }
    return with_spread(merged, spread);
}

Facing facing(const NormalCone& cone, const Eigen::AlignedBox3d& bounds, const Eigen::Vector3d& eye) {
    if (!cone.usable() || bounds.isEmpty()) return Facing::mixed;
    // A triangle with unit normal n through a point p shows its back to the eye when
    // (p − eye)·n ≥ 0, which holds for every n of the cone when p − eye is within π/2 − spread
    // of the axis: (p − eye)·axis ≥ |p − eye|·sin(spread). For every p of the bounds' sphere
    // (centre c, radius r) that follows from (c − eye)·axis − r ≥ (|c − eye| + r)·sin(spread);
    // the front, the same about −axis.
    const Eigen::Vector3d to_centre = bounds.center() - eye;
    const double radius = 0.5 * bounds.diagonal().norm();
    const double along = to_centre.dot(cone.axis.cast<double>());
    const double needed = (to_centre.norm() + radius) * double(cone.sin_spread) + radius;
    if (along >= needed) return Facing::away;
    if (-along >= needed) return Facing::toward;
    return Facing::mixed;
}

bool single_sided(const SceneData& scene, const Part& part) {
    if (part.skin >= 0) return false;  // posed, its rest-pose normals say nothing
    return part.material < 0 || !scene.materials[static_cast<std::size_t>(part.material)].double_sided;
}

std::vector<PartCones> part_cones(const SceneData& scene, const PartLods& lods) {
    std::vector<PartCones> cones(scene.parts.size());
    for (std::size_t p = 0; p < scene.parts.size(); ++p) {
        const Part& part = scene.parts[p];
        if (part.clusters.size() < 2 || !single_sided(scene, part)) continue;
        PartCones& out = cones[p];
        const std::span<const std::uint32_t> indices(scene.indices.data() + part.first_index, part.index_count);
        out.clusters.reserve(part.clusters.size());
        for (const Cluster& cluster : part.clusters) {
            out.clusters.push_back(cone_of_triangles(scene, part, indices.subspan(std::size_t(cluster.first_triangle) * 3,
                                                                                  std::size_t(cluster.triangle_count) * 3)));
        }
        for (std::size_t level = 0; level < part.cluster_levels.size(); ++level) {
            const std::vector<NormalCone>& below = level == 0 ? out.clusters : out.levels.back();
            std::vector<NormalCone> nodes(part.cluster_levels[level].size());
            for (std::size_t n = 0; n < nodes.size(); ++n) {
                const std::size_t first = n * kClusterFanout, end = std::min(below.size(), first + kClusterFanout);
                nodes[n] = merge_cones(std::span<const NormalCone>(below).subspan(first, end - first));
            }
            out.levels.push_back(std::move(nodes));
        }
        if (p < lods.parts.size()) {
            for (const std::vector<LodNode>& level : lods.parts[p].levels) {
                std::vector<NormalCone> nodes;
                nodes.reserve(level.size());
                for (const LodNode& node : level) {
                    nodes.push_back(cone_of_triangles(scene, part, std::span<const std::uint32_t>(lods.indices).subspan(node.first_index, node.index_count)));
                }
                out.lod_levels.push_back(std::move(nodes));
            }
        }
    }
    return cones;
}

}  // namespace a4d
