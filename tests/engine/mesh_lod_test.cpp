// Level of detail (mesh_lod.hpp): a view that allows a pixel error draws far fewer triangles of a
// dense, noisy scan-like surface and gives the same image as the full mesh (coverage, depth,
// colour, object ids) without cracks; gaze views (no pixel error) are untouched and simplified
// nodes never write a primitive id. The cache gives back what was built, and rebuilds a changed
// model's or a damaged file's.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "attention4d/core/camera.hpp"
#include "attention4d/engine/lod_cache.hpp"
#include "attention4d/engine/mesh_lod.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "id_pass.h"
#include "test_support.hpp"

namespace a4d {
namespace {

// A 4 m × 3 m wall as a scanner delivers it: a grid of side × side quads, every vertex pushed
// off the plane by Gaussian noise of `noise` metres, a smooth colour pattern at the vertices.
SceneData scanned_wall(std::uint32_t side, double noise) {
    SceneData scene;
    scene.source = "test:scanned_wall";
    std::mt19937 random(3);
    std::normal_distribution<double> gauss(0.0, noise);
    for (std::uint32_t j = 0; j <= side; ++j) {
        for (std::uint32_t i = 0; i <= side; ++i) {
            Vertex v{};
            const double x = 4.0 * i / side - 2.0, y = 3.0 * j / side - 1.5;
            v.position[0] = static_cast<float>(x);
            v.position[1] = static_cast<float>(y);
            v.position[2] = static_cast<float>(gauss(random));
            v.uv[0] = float(i) / side;
            v.uv[1] = float(j) / side;
            const auto channel = [](double t) { return static_cast<std::uint32_t>(std::lround(127.5 + 127.5 * std::sin(t))); };
            v.color = channel(1.3 * x) | (channel(1.7 * y + 1) << 8) | (channel(0.9 * (x + y) + 2) << 16) | (0xFFu << 24);
            scene.vertices.push_back(v);
        }
    }
    scene.indices = test::grid_triangles(side);
    Part part;
    part.index_count = static_cast<std::uint32_t>(scene.indices.size());
    part.vertex_count = static_cast<std::uint32_t>(scene.vertices.size());
    part.has_uv = true;
    scene.parts.push_back(part);
    Node node;
    node.name = "wall";
    scene.nodes.push_back(node);
    scene.parts.back().node = 0;
    finalize_parts(scene);
    assign_texel_pages(scene);
    return scene;
}

class MeshLod : public test::RenderingTest {};

TEST_F(MeshLod, EveryNodeOfALargePartIsSimplifiedAndErrorsGrowUpTheTree) {
    const SceneData wall = scanned_wall(300, 0.002);  // 180,000 triangles
    const PartLods lods = build_part_lods(wall);
    ASSERT_EQ(lods.parts.size(), 1u);
    const PartLod& lod = lods.parts[0];
    ASSERT_FALSE(lod.empty());
    const Part& part = wall.parts[0];
    ASSERT_EQ(lod.first_level + lod.levels.size(), part.cluster_levels.size());
    std::uint64_t previous_triangles = std::uint64_t(part.index_count / 3);
    for (std::size_t k = 0; k < lod.levels.size(); ++k) {
        ASSERT_EQ(lod.levels[k].size(), part.cluster_levels[lod.first_level + k].size());
        std::uint64_t triangles = 0;
        for (std::size_t n = 0; n < lod.levels[k].size(); ++n) {
            const LodNode& node = lod.levels[k][n];
            EXPECT_GT(node.index_count, 0u);
            EXPECT_EQ(node.index_count % 3, 0u);
            EXPECT_LE(node.first_index + node.index_count, lods.indices.size());
            triangles += node.index_count / 3;
            if (k > 0) {
                // A node's error covers its children's: choosing it never hides a larger error.
                for (std::size_t child = n * kClusterFanout; child < std::min(lod.levels[k - 1].size(), (n + 1) * kClusterFanout); ++child) {
                    EXPECT_GE(node.error, lod.levels[k - 1][child].error);
                }
            }
        }
        EXPECT_LT(triangles, previous_triangles) << "level " << lod.first_level + k << " is no simpler than the one below";
        previous_triangles = triangles;
    }
    for (std::uint32_t index : lods.indices) ASSERT_LT(index, part.vertex_count);
    // Parts below the threshold and skinned parts get none.
    const PartLods room = build_part_lods(make_demo_room());
    EXPECT_TRUE(room.indices.empty());
}

TEST_F(MeshLod, APixelBoundDrawsFewerTrianglesForTheSameImage) {
    auto wall = std::make_shared<SceneData>(scanned_wall(600, 0.002));  // 720,000 triangles
    DrawInstance instance;
    instance.model = renderer_->add_model(wall);
    instance.object_id = 7;
    RenderView exact;
    exact.intrinsics = {230, 230, 159.5, 119.5, 0, 320, 240};
    // Obliquely, so that the wall runs from 1 m to about 5 m away.
    exact.world_from_camera = look_at({-1.6, 0.2, -1.0}, {1.2, 0.0, 0.0}, {0, -1, 0});
    exact.colour = true;
    RenderView simplified = exact;
    simplified.max_pixel_error = 0.5;

    const RenderResult full = renderer_->render(exact, {instance}, std::array{PixelRect{0, 0, 320, 240}});
    const RenderResult lod = renderer_->render(simplified, {instance}, std::array{PixelRect{0, 0, 320, 240}});
    std::printf("triangles drawn: full mesh %llu, pixel bound 0.5: %llu (%u nodes)\n",
                static_cast<unsigned long long>(full.stats.triangles_drawn), static_cast<unsigned long long>(lod.stats.triangles_drawn),
                lod.stats.lod_nodes_drawn);
    EXPECT_GT(lod.stats.lod_nodes_drawn, 0u);
    EXPECT_LT(lod.stats.triangles_drawn * 4, full.stats.triangles_drawn);

    const IdPatch& a = full.patches[0];
    const IdPatch& b = lod.patches[0];
    std::size_t covered = 0, coverage_differs = 0, primitive_ids = 0, depth_far_off = 0;
    double colour_difference = 0;
    std::vector<double> depth_error_px;
    for (std::size_t i = 0; i < a.object.size(); ++i) {
        const bool in_a = a.object[i] != gpu::kNoId, in_b = b.object[i] != gpu::kNoId;
        coverage_differs += in_a != in_b;
        if (!in_a || !in_b) continue;
        ++covered;
        EXPECT_EQ(b.object[i], 7u);
        primitive_ids += b.primitive[i] != gpu::kNoId;
        EXPECT_NE(a.primitive[i], gpu::kNoId);
        // The surface's offset along the ray, in pixels of a fronto-parallel shift at that depth.
        const double dz = std::abs(a.depth_z[i] - b.depth_z[i]);
        depth_error_px.push_back(dz * exact.intrinsics.fx / a.depth_z[i]);
        depth_far_off += dz > 0.02;
        for (int c = 0; c < 3; ++c) colour_difference += std::abs(int((a.colour[i] >> (8 * c)) & 0xFF) - int((b.colour[i] >> (8 * c)) & 0xFF));
    }
    ASSERT_GT(covered, a.object.size() / 2);
    std::sort(depth_error_px.begin(), depth_error_px.end());
    const double median_px = depth_error_px[depth_error_px.size() / 2];
    colour_difference /= 3.0 * double(covered);
    std::printf("covered %zu px, coverage differs on %zu, depth off by a median %.3f px, colour by %.2f codes\n", covered,
                coverage_differs, median_px, colour_difference);
    // No cracks: the wall covers the same pixels (but for its outline).
    EXPECT_LT(coverage_differs, covered / 200);
    // Simplified nodes write no primitive id; some pixels may still come from full clusters.
    EXPECT_LT(primitive_ids, covered);
    EXPECT_LT(median_px, 0.5);
    EXPECT_LT(depth_far_off, covered / 1000);
    EXPECT_LT(colour_difference, 3.0);

    // A gaze view (no pixel bound) draws the mesh as given: every pixel names its triangle.
    const RenderResult again = renderer_->render(exact, {instance}, std::array{PixelRect{0, 0, 320, 240}});
    EXPECT_EQ(again.patches[0].primitive, a.primitive);
    EXPECT_EQ(again.stats.lod_nodes_drawn, 0u);
}

TEST_F(MeshLod, AFarViewDrawsTheCoarsestNodesAndANearOneTheFullMesh) {
    auto wall = std::make_shared<SceneData>(scanned_wall(300, 0.002));
    DrawInstance instance;
    instance.model = renderer_->add_model(wall);
    RenderView view;
    view.intrinsics = {230, 230, 159.5, 119.5, 0, 320, 240};
    view.max_pixel_error = 0.5;
    view.world_from_camera = look_at({0, 0, -40}, {0, 0, 0}, {0, -1, 0});
    const RenderStats far = renderer_->render(view, {instance}).stats;
    view.world_from_camera = look_at({0, 0, -0.3}, {0, 0, 0}, {0, -1, 0});
    const RenderStats near = renderer_->render(view, {instance}).stats;
    std::printf("40 m: %llu triangles in %u nodes; 0.3 m: %llu triangles in %u nodes\n", static_cast<unsigned long long>(far.triangles_drawn),
                far.lod_nodes_drawn, static_cast<unsigned long long>(near.triangles_drawn), near.lod_nodes_drawn);
    EXPECT_LT(far.triangles_drawn, 2000u);
    // 2 mm of noise is 1.5 px at 0.3 m: the full triangles there.
    EXPECT_EQ(near.lod_nodes_drawn, 0u);
    EXPECT_GT(near.triangles_drawn, 0u);
}


bool same_lods(const PartLods& a, const PartLods& b) {
    if (a.indices != b.indices || a.parts.size() != b.parts.size() || a.source_triangles != b.source_triangles) return false;
    for (std::size_t p = 0; p < a.parts.size(); ++p) {
        if (a.parts[p].first_level != b.parts[p].first_level || a.parts[p].levels.size() != b.parts[p].levels.size()) return false;
        for (std::size_t l = 0; l < a.parts[p].levels.size(); ++l) {
            for (std::size_t n = 0; n < a.parts[p].levels[l].size(); ++n) {
                const LodNode &x = a.parts[p].levels[l][n], &y = b.parts[p].levels[l][n];
                if (x.first_index != y.first_index || x.index_count != y.index_count || x.error != y.error) return false;
            }
        }
    }
    return true;
}

TEST(LodCache, ASecondRunReadsWhatTheFirstBuiltAndAChangedOrDamagedFileIsRebuilt) {
    const std::filesystem::path folder = test::temporary_folder("lod_cache");
    const SceneData wall = scanned_wall(120, 0.002);  // 28,800 triangles
    const CachedLods first = cached_part_lods(wall, folder);
    EXPECT_FALSE(first.from_cache);
    ASSERT_FALSE(first.lods.indices.empty());
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(folder / "lod")) files.push_back(entry.path());
    ASSERT_EQ(files.size(), 1u) << "one file, no partial ones left";

    const CachedLods second = cached_part_lods(wall, folder);
    EXPECT_TRUE(second.from_cache);
    EXPECT_TRUE(same_lods(first.lods, second.lods));

    // Another map (one vertex moved): built anew, under its own name.
    SceneData moved = wall;
    moved.vertices[100].position[2] += 0.01f;
    const CachedLods other = cached_part_lods(moved, folder);
    EXPECT_FALSE(other.from_cache);
    EXPECT_TRUE(same_lods(other.lods, build_part_lods(moved)));

    // A file cut short, or with an index past the part's vertices, is rebuilt, never trusted.
    std::filesystem::resize_file(files[0], std::filesystem::file_size(files[0]) / 2);
    const CachedLods after_cut = cached_part_lods(wall, folder);
    EXPECT_FALSE(after_cut.from_cache);
    EXPECT_TRUE(same_lods(after_cut.lods, first.lods));
    {
        std::fstream file(files[0], std::ios::in | std::ios::out | std::ios::binary);
        file.seekp(-4, std::ios::end);
        const std::uint32_t past = wall.parts[0].vertex_count + 5;
        file.write(reinterpret_cast<const char*>(&past), 4);
    }
    EXPECT_FALSE(cached_part_lods(wall, folder).from_cache);
    EXPECT_TRUE(cached_part_lods(wall, folder).from_cache);

    // No folder: built, nothing written; a folder that cannot be written: built all the same.
    EXPECT_FALSE(cached_part_lods(wall, "").from_cache);
    const CachedLods unwritable = cached_part_lods(wall, "/proc/attention4d_cannot_write_here");
    EXPECT_FALSE(unwritable.from_cache);
    EXPECT_TRUE(same_lods(unwritable.lods, first.lods));
}

}  // namespace
}  // namespace a4d
