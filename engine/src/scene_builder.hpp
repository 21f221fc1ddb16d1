// The helper the procedural generators share: appends parts (vertices in model coordinates),
// boxes and rectangles to a SceneData, then finalizes its clusters and ID-texture pages. Internal
// to the engine (procedural_scenes.cpp, procedural_figure.cpp).
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "attention4d/engine/scene_data.hpp"

namespace a4d::procedural {

// Opaque RGBA8 as Vertex::color packs it (R in the low byte): code values, as a texture holds them.
inline std::uint32_t rgba(std::uint8_t r, std::uint8_t g, std::uint8_t b) { return r | (g << 8) | (b << 16) | (0xFFu << 24); }


struct Builder {
    SceneData scene;

    // Double-sided unless said otherwise: the generated rooms are seen from inside and outside,
    // and their walls are not wound for either.
    int add_material(const std::string& name, int texture, Eigen::Vector4f factor = Eigen::Vector4f::Ones(), bool double_sided = true) {
        Material m;
        m.name = name;
        m.double_sided = double_sided;
        m.base_color_texture = texture;
        m.base_color_factor = factor;
        scene.materials.push_back(m);
        return static_cast<int>(scene.materials.size() - 1);
    }

    int add_node(const std::string& name) {
        Node node;
        node.name = name;
        scene.nodes.push_back(node);
        return static_cast<int>(scene.nodes.size() - 1);
    }

    // Appends a part made of the given vertices (model coordinates) and local triangle indices.
    // Returns the part's index.
    std::size_t add_part(const std::vector<Vertex>& vertices, const std::vector<std::uint32_t>& indices, int material, int node,
                         bool has_uv) {
        Part part;
        part.first_index = static_cast<std::uint32_t>(scene.indices.size());
        part.index_count = static_cast<std::uint32_t>(indices.size());
        part.vertex_offset = static_cast<std::int32_t>(scene.vertices.size());
        part.vertex_count = static_cast<std::uint32_t>(vertices.size());
        part.material = material;
        part.node = node;
        part.has_uv = has_uv;
        scene.vertices.insert(scene.vertices.end(), vertices.begin(), vertices.end());
        scene.indices.insert(scene.indices.end(), indices.begin(), indices.end());
        scene.parts.push_back(part);
        return scene.parts.size() - 1;
    }

    // A rectangle with corners origin, origin+u, origin+u+v, origin+v; UVs scaled by uv_repeat.
    // Triangles wind counter-clockwise seen from the side that u × v points to.
    void add_rectangle(std::vector<Vertex>& vertices, std::vector<std::uint32_t>& indices, const Eigen::Vector3d& origin,
                       const Eigen::Vector3d& u, const Eigen::Vector3d& v, Eigen::Vector2f uv_repeat, std::uint32_t color) {
        const auto base = static_cast<std::uint32_t>(vertices.size());
        const Eigen::Vector3d corners[4] = {origin, origin + u, origin + u + v, origin + v};
        const float uvs[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        for (int k = 0; k < 4; ++k) {
            Vertex vertex{};
            for (int c = 0; c < 3; ++c) vertex.position[c] = static_cast<float>(corners[k][c]);
            vertex.uv[0] = uvs[k][0] * uv_repeat.x();
            vertex.uv[1] = uvs[k][1] * uv_repeat.y();
            vertex.color = color;
            vertices.push_back(vertex);
        }
        indices.insert(indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }

    // An axis-aligned box from lo to hi, faces pointing outwards.
    void add_box(std::vector<Vertex>& vertices, std::vector<std::uint32_t>& indices, const Eigen::Vector3d& lo,
                 const Eigen::Vector3d& hi, std::uint32_t color) {
        const Eigen::Vector3d d = hi - lo;
        const Eigen::Vector3d x(d.x(), 0, 0), y(0, d.y(), 0), z(0, 0, d.z());
        const Eigen::Vector2f one(1, 1);
        add_rectangle(vertices, indices, lo, y, x, one, color);          // z = lo (normal -z)
        add_rectangle(vertices, indices, lo + z, x, y, one, color);      // z = hi (normal +z)
        add_rectangle(vertices, indices, lo, z, y, one, color);          // x = lo (normal -x)
        add_rectangle(vertices, indices, lo + x, y, z, one, color);      // x = hi (normal +x)
        add_rectangle(vertices, indices, lo, x, z, one, color);          // y = lo (normal -y)
        add_rectangle(vertices, indices, lo + y, z, x, one, color);      // y = hi (normal +y)
    }

    SceneData finish() {
        finalize_parts(scene);
        assign_texel_pages(scene);
        return std::move(scene);
    }
};

}  // namespace a4d::procedural
