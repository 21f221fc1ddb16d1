#include "attention4d/engine/scene_merge.hpp"

#include "attention4d/core/error.hpp"

namespace a4d {

SceneData merge_scenes(const std::vector<PlacedScene>& placed) {
    SceneData merged;
    merged.source = "merged";
    std::uint32_t triangles = 0;
    for (const PlacedScene& p : placed) {
        if (!p.scene) throw Error("merge_scenes: a placed scene is null");
        const SceneData& s = *p.scene;
        const auto vertex_base = static_cast<std::int32_t>(merged.vertices.size());
        const auto index_base = static_cast<std::uint32_t>(merged.indices.size());
        const int material_base = static_cast<int>(merged.materials.size());
        const int texture_base = static_cast<int>(merged.textures.size());
        const int node_base = static_cast<int>(merged.nodes.size());
        merged.vertices.insert(merged.vertices.end(), s.vertices.begin(), s.vertices.end());
        merged.indices.insert(merged.indices.end(), s.indices.begin(), s.indices.end());
        merged.textures.insert(merged.textures.end(), s.textures.begin(), s.textures.end());
        for (Material m : s.materials) {
            if (m.base_color_texture >= 0) m.base_color_texture += texture_base;
            merged.materials.push_back(std::move(m));
        }
        for (Node n : s.nodes) {
            if (!p.name.empty()) n.name = p.name + "/" + n.name;
            if (n.parent >= 0) n.parent += node_base;
            n.model_from_node = p.world_from_model.matrix() * n.model_from_node;
            merged.nodes.push_back(std::move(n));
        }
        for (Part part : s.parts) {
            part.first_index += index_base;
            part.vertex_offset += vertex_base;
            if (part.material >= 0) part.material += material_base;
            if (part.node >= 0) part.node += node_base;
            part.mesh = -1;
            part.skin = -1;
            part.model_from_part = p.world_from_model.matrix() * part.model_from_part;
            part.triangle_offset = triangles;
            triangles += part.index_count / 3;
            part.clusters.clear();
            part.cluster_levels.clear();
            merged.parts.push_back(std::move(part));
        }
    }
    finalize_parts(merged);
    assign_texel_pages(merged);
    return merged;
}

}  // namespace a4d
