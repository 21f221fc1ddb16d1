#include "brute_force_ray_caster.hpp"

#include <algorithm>
#include <cmath>

namespace a4d::oracle {

std::optional<ExactHit> cast_exact(const SceneData& model, const Eigen::Isometry3d& world_from_model,
                                   const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) {
    const Eigen::Vector3d d = direction.normalized();
    std::optional<ExactHit> best;
    for (std::uint32_t primitive = 0; primitive < model.triangle_count; ++primitive) {
        Eigen::Vector3d corners[3];
        const Part* part = nullptr;
        if (!model.triangle(primitive, corners, &part)) continue;
        for (auto& corner : corners) corner = world_from_model * corner;
        const Eigen::Vector3d e1 = corners[1] - corners[0], e2 = corners[2] - corners[0];
        const Eigen::Vector3d p = d.cross(e2);
        const double det = e1.dot(p);
        if (std::abs(det) < 1e-14) continue;
        const Eigen::Vector3d s = origin - corners[0];
        const double b1 = s.dot(p) / det;
        const Eigen::Vector3d q = s.cross(e1);
        const double b2 = d.dot(q) / det;
        const double t = e2.dot(q) / det;
        if (b1 < 0 || b2 < 0 || b1 + b2 > 1 || t <= 0) continue;
        if (best && best->distance <= t) continue;
        ExactHit hit;
        hit.distance = t;
        hit.primitive = primitive;
        hit.b1 = b1;
        hit.b2 = b2;
        hit.edge_margin = std::min({b1, b2, 1 - b1 - b2});
        const std::uint32_t local = primitive - part->triangle_offset;
        Eigen::Vector2d uv[3];
        for (int k = 0; k < 3; ++k) {
            const auto& vertex = model.vertices[model.indices[part->first_index + local * 3 + k] +
                                                static_cast<std::uint32_t>(part->vertex_offset)];
            uv[k] = {vertex.uv[0], vertex.uv[1]};
        }
        hit.uv = (1 - b1 - b2) * uv[0] + b1 * uv[1] + b2 * uv[2];
        const TexelPage& page = model.texel_pages[part->texel_page];
        hit.texel = page.per_triangle ? page.base + local : page.texel_at(hit.uv);
        best = hit;
    }
    return best;
}

}  // namespace a4d::oracle
