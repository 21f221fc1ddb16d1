// The scan as dense as a scanner's mesh (densified, --scan-triangles): as many triangles as asked,
// the same surface (area, bounds, closed where the model was closed), UVs and colours carried.
#include <cmath>
#include <map>
#include <utility>

#include <gtest/gtest.h>

#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/pipeline/synth_map_gap.hpp"

namespace a4d {
namespace {

double area(const SceneData& model) {
    double sum = 0;
    for (std::uint32_t t = 0; t < model.triangle_count; ++t) {
        Eigen::Vector3d c[3];
        EXPECT_TRUE(model.triangle(t, c));
        sum += 0.5 * (c[1] - c[0]).cross(c[2] - c[0]).norm();
    }
    return sum;
}

// How many triangles of each part use each undirected edge (part-local vertex pairs).
std::map<std::pair<std::uint64_t, std::uint64_t>, int> edge_uses(const SceneData& model) {
    std::map<std::pair<std::uint64_t, std::uint64_t>, int> uses;
    for (const Part& part : model.parts) {
        for (std::uint32_t i = 0; i + 2 < part.index_count; i += 3) {
            for (int k = 0; k < 3; ++k) {
                std::uint64_t a = std::uint64_t(part.vertex_offset) + model.indices[part.first_index + i + k];
                std::uint64_t b = std::uint64_t(part.vertex_offset) + model.indices[part.first_index + i + (k + 1) % 3];
                if (a > b) std::swap(a, b);
                ++uses[{a, b}];
            }
        }
    }
    return uses;
}

// A closed octahedron of six shared vertices, coloured and with UVs per vertex.
SceneData octahedron() {
    SceneData model;
    model.source = "test:octahedron";
    const float corners[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (int v = 0; v < 6; ++v) {
        Vertex vertex{};
        for (int c = 0; c < 3; ++c) vertex.position[c] = 0.5f * corners[v][c];
        vertex.uv[0] = 0.1f * float(v);
        vertex.uv[1] = 0.05f * float(v);
        vertex.color = 0xFF000000u | (40u * v) | ((200u - 30u * v) << 8);
        model.vertices.push_back(vertex);
    }
    model.indices = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
    Part part;
    part.index_count = static_cast<std::uint32_t>(model.indices.size());
    part.vertex_count = 6;
    part.has_uv = true;
    model.parts.push_back(part);
    finalize_parts(model);
    assign_texel_pages(model);
    return model;
}

TEST(Densified, AClosedSurfaceStaysClosedWithTheSameShape) {
    const SceneData model = octahedron();
    bool closed = true;
    for (const auto& [edge, count] : edge_uses(model)) closed &= count == 2;
    ASSERT_TRUE(closed) << "the test needs a closed surface";
    const SceneData dense = densified(model, 10'000);
    EXPECT_GE(dense.triangle_count, 10'000u);
    EXPECT_LT(dense.triangle_count, 20'000u);
    EXPECT_NEAR(area(dense), area(model), 1e-6 * area(model));
    EXPECT_TRUE(dense.bounds().isApprox(model.bounds(), 1e-6));
    // Every edge shared by exactly two triangles: no cracks, no T-junctions.
    for (const auto& [edge, count] : edge_uses(dense)) ASSERT_EQ(count, 2) << "edge " << edge.first << "-" << edge.second;
    // The cut points carry the corners' UVs and colours, interpolated: within the corners' range.
    for (const Vertex& v : dense.vertices) {
        EXPECT_GE(v.uv[0], 0.0f);
        EXPECT_LE(v.uv[0], 0.5f + 1e-6f);
        EXPECT_LE(v.color & 0xFF, 200u);
    }
}

TEST(Densified, TheRoomAsAScanHasAMillionTrianglesAndItsTexturesInPlace) {
    const SceneData room = make_demo_room();
    SynthMapGap gap;
    gap.triangles = 1'000'000;
    gap.missing.clear();
    gap.geometry_noise_m = 0;
    const SceneData scan = scanned_map(room, gap);
    EXPECT_GE(scan.triangle_count, 1'000'000u);
    EXPECT_LT(scan.triangle_count, 1'300'000u);
    EXPECT_NEAR(area(scan), area(room), 1e-4 * area(room));
    ASSERT_EQ(scan.parts.size(), room.parts.size());
    for (std::size_t p = 0; p < room.parts.size(); ++p) {
        EXPECT_EQ(scan.parts[p].has_uv, room.parts[p].has_uv);
        EXPECT_EQ(scan.parts[p].material, room.parts[p].material);
        // The UVs of a cut part span the same range: its texel page (and textures) as before.
        EXPECT_EQ(scan.texel_pages[scan.parts[p].texel_page].uv_extent, room.texel_pages[room.parts[p].texel_page].uv_extent);
    }
    EXPECT_EQ(scan.textures.size(), room.textures.size());
}

}  // namespace
}  // namespace a4d
