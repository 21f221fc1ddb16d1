#include "attention4d/engine/gltf_writer.hpp"

#include <cstring>
#include <filesystem>

#include <tiny_gltf.h>

#include "attention4d/engine/error.hpp"
#include "attention4d/engine/png_encoder.hpp"

namespace a4d {

namespace {

// Appends bytes to the single buffer, 4-byte aligned as glTF requires, and returns a view.
int add_view(tinygltf::Model& model, const void* data, std::size_t bytes, int target) {
    auto& buffer = model.buffers[0].data;
    while (buffer.size() % 4) buffer.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buffer.size();
    view.byteLength = bytes;
    view.target = target;
    buffer.resize(buffer.size() + bytes);
    std::memcpy(buffer.data() + view.byteOffset, data, bytes);
    model.bufferViews.push_back(view);
    return static_cast<int>(model.bufferViews.size() - 1);
}

int add_accessor(tinygltf::Model& model, int view, int component_type, int type, std::size_t count,
                 std::vector<double> min = {}, std::vector<double> max = {}, bool normalized = false) {
    tinygltf::Accessor accessor;
    accessor.bufferView = view;
    accessor.componentType = component_type;
    accessor.type = type;
    accessor.count = count;
    accessor.minValues = std::move(min);
    accessor.maxValues = std::move(max);
    accessor.normalized = normalized;
    model.accessors.push_back(accessor);
    return static_cast<int>(model.accessors.size() - 1);
}

}  // namespace

void write_glb(const SceneData& scene, const std::string& path) {
    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = "attention4d";
    model.buffers.emplace_back();

    for (const TextureImage& texture : scene.textures) {
        // PNG bytes in the binary chunk, as a GLB should hold images (a data URI would be a
        // third larger and draws the validator's DATA_URI_GLB warning).
        const std::vector<std::uint8_t> png = encode_png_rgba(texture.rgba.data(), texture.width, texture.height);
        tinygltf::Image image;
        image.name = texture.name;
        image.mimeType = "image/png";
        image.bufferView = add_view(model, png.data(), png.size(), 0);
        model.images.push_back(std::move(image));
        tinygltf::Texture t;
        t.source = static_cast<int>(model.images.size() - 1);
        t.sampler = 0;
        model.textures.push_back(t);
    }
    tinygltf::Sampler sampler;
    sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
    model.samplers.push_back(sampler);

    for (const Material& material : scene.materials) {
        tinygltf::Material m;
        m.name = material.name;
        m.pbrMetallicRoughness.baseColorFactor = {material.base_color_factor[0], material.base_color_factor[1],
                                                  material.base_color_factor[2], material.base_color_factor[3]};
        m.pbrMetallicRoughness.baseColorTexture.index = material.base_color_texture;
        m.pbrMetallicRoughness.metallicFactor = 0.0;
        m.doubleSided = true;
        model.materials.push_back(std::move(m));
    }

    // One glTF mesh and node per part: the part's node name carries over (it is an AOI label).
    tinygltf::Scene gltf_scene;
    for (const Part& part : scene.parts) {
        std::vector<float> positions, uvs;
        std::vector<std::uint8_t> colors;
        positions.reserve(part.vertex_count * 3);
        std::vector<double> lo(3, 1e300), hi(3, -1e300);
        bool has_color = false;
        for (std::uint32_t v = 0; v < part.vertex_count; ++v) {
            const Vertex& vertex = scene.vertices[static_cast<std::size_t>(part.vertex_offset) + v];
            for (int c = 0; c < 3; ++c) {
                positions.push_back(vertex.position[c]);
                lo[c] = std::min(lo[c], double(vertex.position[c]));
                hi[c] = std::max(hi[c], double(vertex.position[c]));
            }
            uvs.push_back(vertex.uv[0]);
            uvs.push_back(vertex.uv[1]);
            for (int c = 0; c < 4; ++c) colors.push_back(static_cast<std::uint8_t>(vertex.color >> (8 * c)));
            has_color |= vertex.color != 0xFFFFFFFFu;
        }
        tinygltf::Primitive primitive;
        primitive.mode = TINYGLTF_MODE_TRIANGLES;
        primitive.material = part.material;
        primitive.attributes["POSITION"] =
            add_accessor(model, add_view(model, positions.data(), positions.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
                         TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, part.vertex_count, lo, hi);
        if (part.has_uv) {
            primitive.attributes["TEXCOORD_0"] =
                add_accessor(model, add_view(model, uvs.data(), uvs.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
                             TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, part.vertex_count);
        }
        if (has_color) {
            primitive.attributes["COLOR_0"] =
                add_accessor(model, add_view(model, colors.data(), colors.size(), TINYGLTF_TARGET_ARRAY_BUFFER),
                             TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, part.vertex_count, {}, {}, true);
        }
        const std::uint32_t* indices = scene.indices.data() + part.first_index;
        primitive.indices =
            add_accessor(model, add_view(model, indices, part.index_count * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
                         TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, part.index_count);
        tinygltf::Mesh mesh;
        mesh.primitives.push_back(std::move(primitive));
        const std::string name = part.node >= 0 ? scene.nodes[static_cast<std::size_t>(part.node)].name : "";
        mesh.name = name;
        model.meshes.push_back(std::move(mesh));

        tinygltf::Node node;
        node.name = name;
        node.mesh = static_cast<int>(model.meshes.size() - 1);
        if (!part.model_from_part.isIdentity()) {
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) node.matrix.push_back(part.model_from_part(r, c));
        }
        model.nodes.push_back(std::move(node));
        gltf_scene.nodes.push_back(static_cast<int>(model.nodes.size() - 1));
    }
    model.scenes.push_back(gltf_scene);
    model.defaultScene = 0;

    std::error_code ignored;
    const auto parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent, ignored);
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToFile(&model, path, /*embedImages=*/true, /*embedBuffers=*/true, /*prettyPrint=*/false,
                                     /*writeBinary=*/true)) {
        throw Error(path + ": could not write the .glb file");
    }
}

}  // namespace a4d
