// Level of detail for renders that need an image, not triangle ids: key frames, match checks,
// overlay frames. A large rigid part gets a simplified copy of each node of its cluster tree
// (Part::cluster_levels) from the level whose nodes cover about a thousand triangles up to the
// root; a render picks, node by node, the coarsest copy whose error is below a pixel bound at
// the node's distance, so that the triangles drawn follow the pixels rendered rather than the
// map's size. Each node is simplified with its outer border locked (meshoptimizer), so every
// node's border is the full mesh's and any mix of levels meets without cracks.
//
// Gaze lookups never use these: they draw the mesh the user gave (RenderView::max_pixel_error 0).
#pragma once

#include <cstdint>
#include <vector>

#include "attention4d/engine/scene_data.hpp"

namespace a4d {

struct LodNode {
    std::uint32_t first_index = 0;  // into PartLods::indices; indices are part-local, as SceneData::indices
    std::uint32_t index_count = 0;
    // The most the simplified surface may be off the full mesh, in part coordinates (metres
    // for a map): the simplifier's error summed up the tree. For vertex-coloured parts at least
    // a quarter of the node's mean edge length, since their colour detail lives at the vertices.
    float error = 0;
};

struct PartLod {
    // The lowest level of Part::cluster_levels with simplified nodes; levels[k] parallels
    // cluster_levels[first_level + k] node for node. Empty: the part is always drawn whole.
    std::uint32_t first_level = 0;
    std::vector<std::vector<LodNode>> levels;

    bool empty() const { return levels.empty(); }
};

struct PartLods {
    std::vector<PartLod> parts;          // one per SceneData::parts
    std::vector<std::uint32_t> indices;  // every simplified node's triangles, level by level, node by node
    std::uint64_t source_triangles = 0;  // triangles of the parts that have LODs
};

struct LodOptions {
    // Parts with fewer triangles are drawn whole (their cost is small next to a pass's).
    std::uint32_t min_part_triangles = 4096;
    // Each node keeps about this share of its children's triangles.
    float reduction = 0.25f;
};

// Whether build_part_lods simplifies this part: rigid, with at least min_part_triangles triangles.
bool simplifies(const Part& part, const LodOptions& options);

// The simplified nodes of every rigid part of `scene` with at least min_part_triangles
// triangles (skinned parts move and are drawn whole). Costs 2–3 s a million triangles on two
// cores (lod_cache.hpp keeps them).
PartLods build_part_lods(const SceneData& scene, const LodOptions& options = {});

}  // namespace a4d
