// Normal cones: for a run of triangles, an axis and the widest angle between it and any of their
// normals. Where the camera sees the back of every one of them from anywhere in their bounds, the
// run is culled before a vertex of it is shaded: on a CPU driver a triangle costs the same whether
// the rasterizer then drops it as back-facing or not (docs/lavapipe.md). Only for single-sided
// materials, and only in views that leave back faces out (RenderView::cull_back_faces).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "attention4d/engine/mesh_lod.hpp"
#include "attention4d/engine/scene_data.hpp"

namespace a4d {

struct NormalCone {
    Eigen::Vector3f axis = Eigen::Vector3f::Zero();  // unit, in part coordinates
    float spread = 4;      // radians; at π/2 or wider the run faces every way and is never culled
    float sin_spread = 1;
    float area = 0;        // the triangles' summed area, weighing the cone when cones are merged

    bool usable() const { return spread < 1.5707963f; }
};

// The cone of a run of part-local triangle indices (counter-clockwise seen from the front, as
// glTF winds them). Triangles without area are left out: they draw no pixel.
NormalCone cone_of_triangles(const SceneData& scene, const Part& part, std::span<const std::uint32_t> indices);

// A cone holding every normal of `cones`.
NormalCone merge_cones(std::span<const NormalCone> cones);

enum class Facing { away, toward, mixed };

// Whether every triangle of the cone, wherever it lies in `bounds` (part coordinates), shows its
// back (away) or its front (toward) to a camera at `eye` (part coordinates), or neither holds
// for all of them (mixed).
Facing facing(const NormalCone& cone, const Eigen::AlignedBox3d& bounds, const Eigen::Vector3d& eye);

// The cones of one part: each cluster's, each node's of Part::cluster_levels (the union of its
// clusters'), and each simplified node's of PartLod::levels (of its own triangles, which are not
// the full mesh's).
struct PartCones {
    std::vector<NormalCone> clusters;
    std::vector<std::vector<NormalCone>> levels;
    std::vector<std::vector<NormalCone>> lod_levels;

    bool empty() const { return clusters.empty(); }
};

// One PartCones per part of `scene`: filled for the rigid parts of single-sided materials with
// more than one cluster, empty for the rest (never back-face culled as a whole).
std::vector<PartCones> part_cones(const SceneData& scene, const PartLods& lods);

// Whether a part is drawn without its back faces where a view asks for that: rigid, of a
// single-sided material (glTF's default, also for a part without one).
bool single_sided(const SceneData& scene, const Part& part);

}  // namespace a4d
