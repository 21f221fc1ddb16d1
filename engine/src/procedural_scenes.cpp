#include "attention4d/engine/procedural_scenes.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>
#include <random>

#include "scene_builder.hpp"

namespace a4d {

namespace {

using procedural::Builder;
using procedural::rgba;
using std::numbers::pi;

// A grid of `cells` × `cells` squares, each colour a or b as `dark(column, row)` says.
TextureImage cells_texture(const std::string& name, std::uint32_t size, std::uint32_t cells, std::uint32_t a, std::uint32_t b,
                           const std::function<bool(std::uint32_t, std::uint32_t)>& dark) {
    TextureImage t;
    t.name = name;
    t.width = t.height = size;
    t.rgba.resize(std::size_t(size) * size * 4);
    for (std::uint32_t y = 0; y < size; ++y)
        for (std::uint32_t x = 0; x < size; ++x) {
            const std::uint32_t c = dark(x * cells / size, y * cells / size) ? a : b;
            std::memcpy(&t.rgba[(std::size_t(y) * size + x) * 4], &c, 4);
        }
    return t;
}

TextureImage checker_texture(const std::string& name, std::uint32_t size, std::uint32_t cells, std::uint32_t a,
                             std::uint32_t b) {
    return cells_texture(name, size, cells, a, b, [](std::uint32_t column, std::uint32_t row) { return (column + row) % 2 == 1; });
}

// A grid of cells, each one of two colours at random: a poster with a checker's contrast but
// no period (a checker gives direct tracking a false minimum one cell away).
TextureImage random_cells_texture(const std::string& name, std::uint32_t size, std::uint32_t cells, std::uint32_t a,
                                  std::uint32_t b, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::vector<bool> dark(std::size_t(cells) * cells);
    for (std::size_t i = 0; i < dark.size(); ++i) dark[i] = rng() % 2;
    return cells_texture(name, size, cells, a, b,
                         [&](std::uint32_t column, std::uint32_t row) { return dark[std::size_t(row) * cells + column]; });
}

// Smooth value noise with a few octaves, plus a pattern, so every wall has texture at every
// scale: NID needs intensity structure, and a real camera blurs away the finest of it. Nothing
// is periodic: stripes or a tile grid give direct tracking false minima one period away.
TextureImage pattern_texture(const std::string& name, std::uint32_t size, std::uint32_t seed, Eigen::Vector3f tint,
                             int pattern) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    constexpr int kLattice = 64;
    std::vector<float> lattice(kLattice * kLattice);
    for (float& v : lattice) v = unit(rng);
    auto noise = [&](float x, float y) {
        const int xi = static_cast<int>(std::floor(x)), yi = static_cast<int>(std::floor(y));
        const float fx = x - xi, fy = y - yi;
        auto at = [&](int i, int j) { return lattice[((j & (kLattice - 1)) * kLattice) + (i & (kLattice - 1))]; };
        const float sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
        const float top = at(xi, yi) * (1 - sx) + at(xi + 1, yi) * sx;
        const float bottom = at(xi, yi + 1) * (1 - sx) + at(xi + 1, yi + 1) * sx;
        return top * (1 - sy) + bottom * sy;
    };
    TextureImage t;
    t.name = name;
    t.width = t.height = size;
    t.rgba.resize(std::size_t(size) * size * 4);
    for (std::uint32_t y = 0; y < size; ++y)
        for (std::uint32_t x = 0; x < size; ++x) {
            const float u = float(x) / size, v = float(y) / size;
            float value = 0.5f * noise(u * 8, v * 8) + 0.3f * noise(u * 32, v * 32) + 0.2f * noise(u * 128, v * 128);
            // 1: blotches with sharp edges (thresholded coarse noise); 2: large soft patches.
            if (pattern == 1) value = 0.55f * value + 0.45f * (noise(u * 6 + 17, v * 6 + 5) > 0.55f ? 0.15f : 1.0f);
            if (pattern == 2) value = 0.4f * value + 0.6f * std::clamp(1.6f * noise(u * 3 + 31, v * 3 + 11) - 0.3f, 0.0f, 1.0f);
            for (int c = 0; c < 3; ++c) {
                t.rgba[(std::size_t(y) * size + x) * 4 + c] = static_cast<std::uint8_t>(std::clamp(value * tint[c], 0.0f, 1.0f) * 255.0f);
            }
            t.rgba[(std::size_t(y) * size + x) * 4 + 3] = 255;
        }
    return t;
}

}  // namespace

SceneData make_textured_quad(double half_size, std::uint32_t texture_size) {
    Builder b;
    b.scene.source = "procedural:textured_quad";
    b.scene.textures.push_back(checker_texture("checker", texture_size, std::max<std::uint32_t>(2, texture_size / 8),
                                               rgba(230, 230, 230), rgba(40, 40, 160)));
    const int material = b.add_material("checker", 0);
    const int node = b.add_node("quad");
    std::vector<Vertex> vertices;
    std::vector<std::uint32_t> indices;
    // u × v = -z: the quad faces a camera on the -z side looking along +z.
    b.add_rectangle(vertices, indices, {-half_size, -half_size, 0}, {2 * half_size, 0, 0}, {0, 2 * half_size, 0},
                    {1, 1}, 0xFFFFFFFFu);
    b.add_part(vertices, indices, material, node, true);
    return b.finish();
}

SceneData make_cube(double half_size, bool with_uv) {
    Builder b;
    b.scene.source = with_uv ? "procedural:cube" : "procedural:cube_without_uv";
    const int material = b.add_material("cube", -1, Eigen::Vector4f(0.8f, 0.5f, 0.2f, 1.0f));
    const int node = b.add_node("cube");
    std::vector<Vertex> vertices;
    std::vector<std::uint32_t> indices;
    const Eigen::Vector3d h(half_size, half_size, half_size);
    b.add_box(vertices, indices, -h, h, 0xFFFFFFFFu);
    if (!with_uv)
        for (Vertex& v : vertices) v.uv[0] = v.uv[1] = 0;
    b.add_part(vertices, indices, material, node, with_uv);
    return b.finish();
}

SceneData make_sphere_mesh(std::uint32_t triangle_count, double radius) {
    Builder b;
    b.scene.source = "procedural:sphere_" + std::to_string(triangle_count);
    // Closed and wound counter-clockwise seen from outside: single-sided, as a scan's mesh is.
    const int material = b.add_material("sphere", -1, Eigen::Vector4f::Ones(), false);
    const int node = b.add_node("sphere");
    // A latitude/longitude grid with 2·rings·segments triangles, segments = 2·rings.
    const auto rings = static_cast<std::uint32_t>(std::ceil(std::sqrt(triangle_count / 4.0)));
    const std::uint32_t segments = 2 * rings;
    std::vector<Vertex> vertices;
    std::vector<std::uint32_t> indices;
    vertices.reserve(std::size_t(rings + 1) * (segments + 1));
    for (std::uint32_t r = 0; r <= rings; ++r) {
        const double theta = pi * r / rings;
        for (std::uint32_t s = 0; s <= segments; ++s) {
            const double phi = 2 * pi * s / segments;
            const double bump = radius * (1.0 + 0.03 * std::sin(7 * theta) * std::cos(5 * phi));
            Vertex v{};
            v.position[0] = static_cast<float>(bump * std::sin(theta) * std::cos(phi));
            v.position[1] = static_cast<float>(bump * std::cos(theta));
            v.position[2] = static_cast<float>(bump * std::sin(theta) * std::sin(phi));
            v.uv[0] = float(s) / segments;
            v.uv[1] = float(r) / rings;
            v.color = rgba(static_cast<std::uint8_t>(128 + 127 * std::sin(3 * phi)), static_cast<std::uint8_t>(255 * r / rings), 200);
            vertices.push_back(v);
        }
    }
    for (std::uint32_t r = 0; r < rings; ++r)
        for (std::uint32_t s = 0; s < segments; ++s) {
            const std::uint32_t a = r * (segments + 1) + s, c = a + segments + 1;
            indices.insert(indices.end(), {a, a + 1, c, a + 1, c + 1, c});
        }
    b.add_part(vertices, indices, material, node, true);
    return b.finish();
}

SceneData make_demo_room() {
    Builder b;
    b.scene.source = "procedural:demo_room";
    b.scene.textures.push_back(pattern_texture("floor", 1024, 1, {0.75f, 0.6f, 0.45f}, 1));
    b.scene.textures.push_back(pattern_texture("wall", 1024, 2, {0.9f, 0.88f, 0.8f}, 2));
    b.scene.textures.push_back(pattern_texture("ceiling", 512, 3, {0.95f, 0.95f, 0.95f}, 0));
    b.scene.textures.push_back(random_cells_texture("poster", 256, 8, rgba(20, 20, 20), rgba(240, 220, 60), 9));
    b.scene.textures.push_back(pattern_texture("wood", 512, 5, {0.55f, 0.35f, 0.2f}, 2));
    const int floor = b.add_material("floor", 0);
    const int wall = b.add_material("wall", 1);
    const int ceiling = b.add_material("ceiling", 2);
    const int poster = b.add_material("poster", 3);
    const int wood = b.add_material("wood", 4);
    const int painted = b.add_material("painted", -1);

    const double w = 4.0, l = 6.0, h = 2.6;
    const std::uint32_t white = 0xFFFFFFFFu;
    auto surface = [&](const std::string& name, int material, const Eigen::Vector3d& o, const Eigen::Vector3d& u,
                       const Eigen::Vector3d& v, Eigen::Vector2f repeat) {
        std::vector<Vertex> vertices;
        std::vector<std::uint32_t> indices;
        b.add_rectangle(vertices, indices, o, u, v, repeat, white);
        b.add_part(vertices, indices, material, b.add_node(name), true);
    };
    // Inward-facing room surfaces (winding: u × v points into the room).
    surface("floor", floor, {0, 0, 0}, {0, 0, l}, {w, 0, 0}, {3, 4.5f});
    surface("ceiling", ceiling, {0, h, 0}, {w, 0, 0}, {0, 0, l}, {2, 3});
    surface("wall_north", wall, {0, 0, l}, {0, h, 0}, {w, 0, 0}, {1, 0.65f});
    surface("wall_south", wall, {0, 0, 0}, {w, 0, 0}, {0, h, 0}, {1, 0.65f});
    surface("wall_west", wall, {0, 0, 0}, {0, h, 0}, {0, 0, l}, {1.5f, 0.65f});
    surface("wall_east", wall, {w, 0, 0}, {0, 0, l}, {0, h, 0}, {1.5f, 0.65f});
    surface("poster", poster, {1.2, 0.9, l - 0.01}, {0, 1.0, 0}, {1.4, 0, 0}, {1, 1});

    auto furniture = [&](const std::string& name, int material, std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes,
                         std::uint32_t color) {
        std::vector<Vertex> vertices;
        std::vector<std::uint32_t> indices;
        for (const auto& [lo, hi] : boxes) b.add_box(vertices, indices, lo, hi, color);
        b.add_part(vertices, indices, material, b.add_node(name), true);
    };
    furniture("table", wood,
              {{{1.3, 0.72, 2.4}, {2.7, 0.76, 3.4}},
               {{1.35, 0, 2.45}, {1.42, 0.72, 2.52}},
               {{2.58, 0, 2.45}, {2.65, 0.72, 2.52}},
               {{1.35, 0, 3.28}, {1.42, 0.72, 3.35}},
               {{2.58, 0, 3.28}, {2.65, 0.72, 3.35}}},
              white);
    furniture("shelf", wood,
              {{{3.6, 0, 1.0}, {3.95, 1.8, 1.04}},
               {{3.6, 0, 2.2}, {3.95, 1.8, 2.24}},
               {{3.6, 0.4, 1.0}, {3.95, 0.43, 2.24}},
               {{3.6, 0.9, 1.0}, {3.95, 0.93, 2.24}},
               {{3.6, 1.4, 1.0}, {3.95, 1.43, 2.24}}},
              white);
    furniture("boxes", painted,
              {{{0.3, 0, 4.6}, {0.9, 0.5, 5.3}}, {{0.4, 0.5, 4.7}, {0.8, 0.8, 5.1}}, {{3.3, 0, 5.2}, {3.8, 0.9, 5.7}}},
              rgba(70, 130, 190));
    furniture("cups", painted, {{{1.6, 0.76, 2.7}, {1.7, 0.88, 2.8}}, {{2.2, 0.76, 3.0}, {2.28, 0.86, 3.08}}},
              rgba(200, 60, 50));
    return b.finish();
}

}  // namespace a4d
