#include "attention4d/engine/scene_data.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <numeric>

#include "attention4d/core/error.hpp"

namespace a4d {

Eigen::AlignedBox3d SceneData::bounds() const {
    Eigen::AlignedBox3d box;
    for (const Part& part : parts) {
        if (part.bounds.isEmpty()) continue;
        for (int corner = 0; corner < 8; ++corner) {
            const Eigen::Vector3d c = part.bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner));
            box.extend((part.model_from_part * c.homogeneous()).head<3>());
        }
    }
    return box;
}

const Part* SceneData::part_of(std::uint32_t primitive_id) const {
    // Parts are sorted by triangle_offset (finalize_parts assigns them in order).
    auto it = std::upper_bound(parts.begin(), parts.end(), primitive_id,
                               [](std::uint32_t id, const Part& p) { return id < p.triangle_offset; });
    if (it == parts.begin()) return nullptr;
    const Part& part = *std::prev(it);
    return primitive_id - part.triangle_offset < part.index_count / 3 ? &part : nullptr;
}

bool SceneData::triangle(std::uint32_t primitive_id, Eigen::Vector3d corners[3], const Part** part_out) const {
    const Part* found = part_of(primitive_id);
    if (!found) return false;
    const Part& part = *found;
    const std::uint32_t local = primitive_id - part.triangle_offset;
    for (int k = 0; k < 3; ++k) {
        const std::uint32_t index = indices[part.first_index + local * 3 + k] + static_cast<std::uint32_t>(part.vertex_offset);
        const float* p = vertices[index].position;
        corners[k] = (part.model_from_part * Eigen::Vector4d(p[0], p[1], p[2], 1.0)).head<3>();
    }
    if (part_out) *part_out = &part;
    return true;
}

namespace {

// Interleaves the bits of three 10-bit integers: nearby points get nearby codes.
std::uint32_t morton(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
    auto spread = [](std::uint32_t v) {
        v = (v | (v << 16)) & 0x030000FF;
        v = (v | (v << 8)) & 0x0300F00F;
        v = (v | (v << 4)) & 0x030C30C3;
        v = (v | (v << 2)) & 0x09249249;
        return v;
    };
    return spread(x) | (spread(y) << 1) | (spread(z) << 2);
}

// Puts the triangles of one index range in Morton order of their centroids (stable), recording
// each slot's original triangle, so that runs of consecutive triangles are compact in space.
void sort_spatially(SceneData& scene, const Part& part, std::vector<bool>& done) {
    const std::uint32_t first_slot = part.first_index / 3, count = part.index_count / 3;
    if (count == 0 || done[first_slot]) return;
    done[first_slot] = true;
    std::vector<Eigen::Vector3f> centroids(count);
    Eigen::AlignedBox3f box;
    for (std::uint32_t t = 0; t < count; ++t) {
        Eigen::Vector3f c = Eigen::Vector3f::Zero();
        for (int k = 0; k < 3; ++k) {
            const float* p = scene.vertices[scene.indices[part.first_index + t * 3 + k] + static_cast<std::uint32_t>(part.vertex_offset)].position;
            c += Eigen::Vector3f(p[0], p[1], p[2]) / 3.0f;
        }
        centroids[t] = c;
        box.extend(c);
    }
    // One scale for the three axes: a wall or a floor is flat, and stretching its few millimetres
    // of thickness to the grid's whole depth would let that noise pick the order (each run of
    // triangles then scattered across the wall: loose cluster bounds, nothing to simplify).
    const float extent = std::max((box.max() - box.min()).maxCoeff(), 1e-12f);
    std::vector<std::uint32_t> codes(count), order(count);
    for (std::uint32_t t = 0; t < count; ++t) {
        const Eigen::Vector3f q = ((centroids[t] - box.min()) / extent * 1023.0f).cwiseMax(0.0f).cwiseMin(1023.0f);
        codes[t] = morton(std::uint32_t(q.x()), std::uint32_t(q.y()), std::uint32_t(q.z()));
        order[t] = t;
    }
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return codes[a] < codes[b]; });
    std::vector<std::uint32_t> indices(std::size_t(count) * 3);
    for (std::uint32_t t = 0; t < count; ++t) {
        for (int k = 0; k < 3; ++k) indices[t * 3 + k] = scene.indices[part.first_index + order[t] * 3 + k];
    }
    // (source_triangle_of_slot is the identity for a range not yet sorted, so the order is it.)
    for (std::uint32_t t = 0; t < count; ++t) scene.source_triangle_of_slot[first_slot + t] = order[t];
    std::copy(indices.begin(), indices.end(), scene.indices.begin() + part.first_index);
}

}  // namespace

std::uint32_t SceneData::source_triangle(std::uint32_t primitive_id) const {
    auto it = std::upper_bound(parts.begin(), parts.end(), primitive_id,
                               [](std::uint32_t id, const Part& p) { return id < p.triangle_offset; });
    if (it == parts.begin()) return primitive_id;
    const Part& part = *std::prev(it);
    const std::uint32_t local = primitive_id - part.triangle_offset;
    const std::size_t slot = part.first_index / 3 + local;
    return slot < source_triangle_of_slot.size() ? source_triangle_of_slot[slot] : local;
}

void build_cluster_tree(Part& part) {
    part.cluster_levels.clear();
    std::size_t below = part.clusters.size();
    while (below > 1) {
        std::vector<Eigen::AlignedBox3d> level((below + kClusterFanout - 1) / kClusterFanout);
        for (std::size_t i = 0; i < below; ++i) {
            level[i / kClusterFanout].extend(part.cluster_levels.empty() ? part.clusters[i].bounds : part.cluster_levels.back()[i]);
        }
        below = level.size();
        part.cluster_levels.push_back(std::move(level));
    }
}

void finalize_parts(SceneData& scene, std::uint32_t cluster_triangles) {
    cluster_triangles = std::max<std::uint32_t>(1, cluster_triangles);
    // Parts large enough to be split into clusters are sorted spatially first, so each cluster's
    // bounds are tight and culling for small views (gaze windows) drops most of them.
    scene.source_triangle_of_slot.resize(scene.indices.size() / 3);
    for (std::size_t i = 0; i < scene.source_triangle_of_slot.size(); ++i) scene.source_triangle_of_slot[i] = 0;
    for (const Part& part : scene.parts) {
        for (std::uint32_t t = 0; t < part.index_count / 3; ++t) scene.source_triangle_of_slot[part.first_index / 3 + t] = t;
    }
    std::vector<bool> sorted(scene.source_triangle_of_slot.size(), false);
    for (const Part& part : scene.parts) {
        if (part.index_count / 3 > cluster_triangles) sort_spatially(scene, part, sorted);
    }
    std::uint64_t triangles = 0;
    for (Part& part : scene.parts) {
        part.triangle_offset = static_cast<std::uint32_t>(triangles);
        const std::uint32_t part_triangles = part.index_count / 3;
        triangles += part_triangles;
        part.bounds.setEmpty();
        part.clusters.clear();
        for (std::uint32_t first = 0; first < part_triangles; first += cluster_triangles) {
            Cluster cluster;
            cluster.first_triangle = first;
            cluster.triangle_count = std::min(cluster_triangles, part_triangles - first);
            for (std::uint32_t i = first * 3; i < (first + cluster.triangle_count) * 3; ++i) {
                const std::uint32_t index = scene.indices[part.first_index + i] + static_cast<std::uint32_t>(part.vertex_offset);
                const float* p = scene.vertices[index].position;
                cluster.bounds.extend(Eigen::Vector3d(p[0], p[1], p[2]));
            }
            part.bounds.extend(cluster.bounds);
            part.clusters.push_back(cluster);
        }
        build_cluster_tree(part);
    }
    if (triangles > std::numeric_limits<std::uint32_t>::max()) {
        throw Error(scene.source + ": more than 2^32 triangles in one model");
    }
    scene.triangle_count = static_cast<std::uint32_t>(triangles);
}

Part part_of_span(const MeshSpan& span, int material, int node, int mesh, bool has_uv, const Eigen::Matrix4d& model_from_part) {
    Part part;
    part.first_index = span.first_index;
    part.index_count = span.index_count;
    part.vertex_offset = static_cast<std::int32_t>(span.vertex_offset);
    part.vertex_count = span.vertex_count;
    part.material = material;
    part.node = node;
    part.mesh = mesh;
    part.has_uv = has_uv;
    part.model_from_part = model_from_part;
    return part;
}

std::uint32_t TexelPage::texel_at(const Eigen::Vector2d& uv) const {
    // As shaders/id_pass.frag computes it (in float there).
    const double u = (uv.x() - uv_origin.x()) / uv_extent.x(), v = (uv.y() - uv_origin.y()) / uv_extent.y();
    const auto column = static_cast<std::uint32_t>(std::clamp(u * width, 0.0, double(width - 1)));
    const auto row = static_cast<std::uint32_t>(std::clamp(v * height, 0.0, double(height - 1)));
    return base + row * width + column;
}

void assign_texel_pages(SceneData& scene, std::uint32_t default_page_size, std::uint32_t max_page_size) {
    // Each part its own page: parts that share a material often share its UV space too (four
    // walls on one wall texture, a mesh placed by several nodes), and one page per material would
    // give them the same texel ids, so attention on one would show on all.
    struct Layout {
        Eigen::Vector2f origin, extent;
        std::uint32_t tile_width, tile_height;
    };
    std::vector<Layout> layouts(scene.parts.size());
    for (std::size_t p = 0; p < scene.parts.size(); ++p) {
        const Part& part = scene.parts[p];
        if (!part.has_uv) continue;
        Eigen::AlignedBox2f range;
        for (std::uint32_t i = 0; i < part.index_count; ++i) {
            const Vertex& v = scene.vertices[scene.indices[part.first_index + i] + static_cast<std::uint32_t>(part.vertex_offset)];
            range.extend(Eigen::Vector2f(v.uv[0], v.uv[1]));
        }
        if (range.isEmpty()) range.extend(Eigen::Vector2f::Zero());
        Layout& layout = layouts[p];
        layout.origin = range.min().array().floor().matrix();
        layout.extent = range.max().array().ceil().matrix() - layout.origin;
        layout.extent = layout.extent.cwiseMax(Eigen::Vector2f::Ones());
        layout.tile_width = layout.tile_height = default_page_size;
        if (part.material >= 0) {
            const int texture = scene.materials[static_cast<std::size_t>(part.material)].base_color_texture;
            if (texture >= 0) {
                const TextureImage& image = scene.textures[static_cast<std::size_t>(texture)];
                layout.tile_width = image.width;
                layout.tile_height = image.height;
            }
        }
    }
    // At the textures' own density when the ids fit in 32 bits; else at half, a quarter, …
    for (double density = 1.0;; density *= 0.5) {
        scene.texel_pages.clear();
        std::uint64_t next = 0;
        for (std::size_t p = 0; p < scene.parts.size(); ++p) {
            Part& part = scene.parts[p];
            TexelPage page;
            page.material = part.material;
            if (!part.has_uv) {
                page.width = std::max<std::uint32_t>(1, part.index_count / 3);
                page.height = 1;
                page.per_triangle = true;
            } else {
                const Layout& layout = layouts[p];
                auto side = [&](std::uint32_t tile, float tiles) {
                    return static_cast<std::uint32_t>(std::clamp<double>(std::round(tile * density * tiles), 1.0, double(max_page_size)));
                };
                page.uv_origin = layout.origin;
                page.uv_extent = layout.extent;
                page.width = side(layout.tile_width, layout.extent.x());
                page.height = side(layout.tile_height, layout.extent.y());
            }
            page.base = static_cast<std::uint32_t>(std::min<std::uint64_t>(next, std::numeric_limits<std::uint32_t>::max()));
            next += std::uint64_t(page.width) * page.height;
            part.texel_page = static_cast<std::uint32_t>(scene.texel_pages.size());
            scene.texel_pages.push_back(page);
        }
        if (next <= std::numeric_limits<std::uint32_t>::max()) {
            scene.texel_count = static_cast<std::uint32_t>(next);
            return;
        }
        if (density < 1e-3) throw Error(scene.source + ": the model's ID texture needs more than 2^32 texels");
    }
}

}  // namespace a4d
