#include "attention4d/engine/gltf_writer.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <map>

#include <tiny_gltf.h>

#include "attention4d/core/srgb.hpp"

#include "attention4d/core/error.hpp"
#include "attention4d/core/parallel_for.hpp"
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

// The nodes the file keeps as a hierarchy of their own: every joint and every animated node,
// with their ancestors (whose transforms place them). Returns each scene node's index in the
// file, -1 for nodes left out (a part's node is written with its mesh instead).
std::vector<int> hierarchy_nodes(const SceneData& scene) {
    std::vector<char> kept(scene.nodes.size(), 0);
    auto keep = [&](int node) {
        for (; node >= 0 && !kept[static_cast<std::size_t>(node)]; node = scene.nodes[static_cast<std::size_t>(node)].parent) {
            kept[static_cast<std::size_t>(node)] = 1;
        }
    };
    for (const Skin& skin : scene.skins)
        for (int joint : skin.joints) keep(joint);
    for (const Animation& animation : scene.animations)
        for (const AnimationChannel& channel : animation.channels) keep(channel.node);
    std::vector<int> index(scene.nodes.size(), -1);
    int next = 0;
    for (std::size_t n = 0; n < scene.nodes.size(); ++n)
        if (kept[n]) index[n] = next++;
    return index;
}

// A node's own transform as glTF writes it: its matrix, or the parts of T · R · S that are not
// the identity (glTF allows one or the other, and an animated node must use TRS).
void set_local_transform(const Node& source, tinygltf::Node& node) {
    if (source.has_matrix) {
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) node.matrix.push_back(source.local(r, c));
        return;
    }
    if (!source.translation.isZero(0)) node.translation = {source.translation.x(), source.translation.y(), source.translation.z()};
    const Eigen::Quaterniond q = source.rotation.normalized();
    if (!q.coeffs().isApprox(Eigen::Quaterniond::Identity().coeffs(), 0)) node.rotation = {q.x(), q.y(), q.z(), q.w()};
    if (!source.scale.isOnes(0)) node.scale = {source.scale.x(), source.scale.y(), source.scale.z()};
}

// Each skin: its joints (as file nodes) and inverse bind matrices (float MAT4, column-major).
void write_skins(const SceneData& scene, const std::vector<int>& file_node, tinygltf::Model& model) {
    for (const Skin& skin : scene.skins) {
        tinygltf::Skin out;
        out.name = skin.name;
        std::vector<float> matrices;
        for (std::size_t j = 0; j < skin.joints.size(); ++j) {
            out.joints.push_back(file_node[static_cast<std::size_t>(skin.joints[j])]);
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) matrices.push_back(static_cast<float>(skin.inverse_bind[j](r, c)));
        }
        out.inverseBindMatrices = add_accessor(model, add_view(model, matrices.data(), matrices.size() * 4, 0),
                                               TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, skin.joints.size());
        model.skins.push_back(std::move(out));
    }
}

// Each clip with its channels on written nodes; a sampler becomes keyframe times (with the
// bounds glTF requires of an animation input) and values of the type its channel's path needs.
void write_animations(const SceneData& scene, const std::vector<int>& file_node, tinygltf::Model& model) {
    for (const Animation& animation : scene.animations) {
        tinygltf::Animation out;
        out.name = animation.name;
        std::map<std::pair<int, int>, int> written;  // (our sampler, components) → the file's sampler
        for (const AnimationChannel& channel : animation.channels) {
            if (channel.node < 0 || channel.sampler < 0) continue;
            const int components = channel.path == AnimationChannel::Path::rotation ? 4 : 3;
            auto found = written.find({channel.sampler, components});
            if (found == written.end()) {
                const AnimationSampler& sampler = animation.samplers[static_cast<std::size_t>(channel.sampler)];
                std::vector<float> times(sampler.times.begin(), sampler.times.end()), values;
                for (const Eigen::Vector4d& v : sampler.values)
                    for (int c = 0; c < components; ++c) values.push_back(static_cast<float>(v[c]));
                if (times.empty()) continue;
                tinygltf::AnimationSampler s;
                s.input = add_accessor(model, add_view(model, times.data(), times.size() * 4, 0), TINYGLTF_COMPONENT_TYPE_FLOAT,
                                       TINYGLTF_TYPE_SCALAR, times.size(), {double(times.front())}, {double(times.back())});
                s.output = add_accessor(model, add_view(model, values.data(), values.size() * 4, 0), TINYGLTF_COMPONENT_TYPE_FLOAT,
                                        components == 4 ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3, sampler.values.size());
                switch (sampler.interpolation) {
                case AnimationSampler::Interpolation::linear: s.interpolation = "LINEAR"; break;
                case AnimationSampler::Interpolation::step: s.interpolation = "STEP"; break;
                case AnimationSampler::Interpolation::cubic_spline: s.interpolation = "CUBICSPLINE"; break;
                }
                out.samplers.push_back(std::move(s));
                found = written.emplace(std::make_pair(channel.sampler, components), static_cast<int>(out.samplers.size() - 1)).first;
            }
            tinygltf::AnimationChannel c;
            c.sampler = found->second;
            c.target_node = file_node[static_cast<std::size_t>(channel.node)];
            c.target_path = channel.path == AnimationChannel::Path::translation ? "translation"
                            : channel.path == AnimationChannel::Path::rotation  ? "rotation"
                                                                                : "scale";
            out.channels.push_back(std::move(c));
        }
        if (!out.channels.empty()) model.animations.push_back(std::move(out));  // glTF requires at least one channel
    }
}

}  // namespace

std::vector<std::vector<std::uint8_t>> encode_textures(const std::vector<TextureImage>& textures) {
    std::vector<std::vector<std::uint8_t>> pngs(textures.size());
    // Opaque textures as RGB: a baked floor page is 16.7 M texels.
    parallel_for(textures.size(), [&](std::size_t i) {
        pngs[i] = encode_png_rgba(textures[i].rgba.data(), textures[i].width, textures[i].height, OpaqueAlpha::drop);
    });
    return pngs;
}

void write_glb(const SceneData& scene, const std::string& path, const std::vector<std::vector<std::uint8_t>>* encoded) {
    if (encoded && encoded->size() != scene.textures.size()) {
        throw Error(path + ": " + std::to_string(encoded->size()) + " encoded textures for a scene of " + std::to_string(scene.textures.size()));
    }
    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = "attention4d";
    model.buffers.emplace_back();

    const std::vector<std::vector<std::uint8_t>> own = encoded ? std::vector<std::vector<std::uint8_t>>{} : encode_textures(scene.textures);
    const std::vector<std::vector<std::uint8_t>>& pngs = encoded ? *encoded : own;
    for (std::size_t i = 0; i < scene.textures.size(); ++i) {
        // PNG bytes in the binary chunk, as a GLB should hold images (a data URI would be a
        // third larger and draws the validator's DATA_URI_GLB warning).
        const TextureImage& texture = scene.textures[i];
        const std::vector<std::uint8_t>& png = pngs[i];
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
        m.doubleSided = material.double_sided;
        model.materials.push_back(std::move(m));
    }

    // Joints and animated nodes first, as a hierarchy with their own transforms.
    tinygltf::Scene gltf_scene;
    const std::vector<int> file_node = hierarchy_nodes(scene);
    for (std::size_t n = 0; n < scene.nodes.size(); ++n) {
        if (file_node[n] < 0) continue;
        tinygltf::Node node;
        node.name = scene.nodes[n].name;
        set_local_transform(scene.nodes[n], node);
        for (std::size_t child = 0; child < scene.nodes.size(); ++child)
            if (scene.nodes[child].parent == static_cast<int>(n) && file_node[child] >= 0) node.children.push_back(file_node[child]);
        if (scene.nodes[n].parent < 0) gltf_scene.nodes.push_back(file_node[n]);
        model.nodes.push_back(std::move(node));
    }

    // One glTF mesh and node per part: the part's node name carries over (it is an AOI label).
    for (const Part& part : scene.parts) {
        std::vector<float> positions, uvs;
        std::vector<std::uint16_t> colors;  // COLOR_0 in light, 16 bits (8 would band the shadows)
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
            for (int c = 0; c < 4; ++c) {
                const double code = ((vertex.color >> (8 * c)) & 0xFF) / 255.0;
                colors.push_back(static_cast<std::uint16_t>(std::lround(65535.0 * (c < 3 ? srgb_to_linear(code) : code))));
            }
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
                add_accessor(model, add_view(model, colors.data(), colors.size() * 2, TINYGLTF_TARGET_ARRAY_BUFFER),
                             TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, part.vertex_count, {}, {}, true);
        }
        if (part.skin >= 0) {
            // Joints as indices into the skin's list; an unused slot names joint 0, as the
            // validator expects of a zero weight.
            std::vector<std::uint16_t> joints;
            std::vector<float> weights;
            for (std::uint32_t v = 0; v < part.vertex_count; ++v) {
                const VertexSkin& skin = scene.vertex_skins[static_cast<std::size_t>(part.vertex_offset) + v];
                for (int c = 0; c < 4; ++c) {
                    joints.push_back(skin.weights[c] > 0 ? skin.joints[c] : 0);
                    weights.push_back(std::max(skin.weights[c], 0.0f));
                }
            }
            primitive.attributes["JOINTS_0"] =
                add_accessor(model, add_view(model, joints.data(), joints.size() * 2, TINYGLTF_TARGET_ARRAY_BUFFER),
                             TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, part.vertex_count);
            primitive.attributes["WEIGHTS_0"] =
                add_accessor(model, add_view(model, weights.data(), weights.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
                             TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, part.vertex_count);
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
        if (part.skin >= 0) {
            node.skin = part.skin;  // placed by its joints: glTF ignores a skinned mesh node's own transform
        } else if (!part.model_from_part.isIdentity()) {
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) node.matrix.push_back(part.model_from_part(r, c));
        }
        model.nodes.push_back(std::move(node));
        gltf_scene.nodes.push_back(static_cast<int>(model.nodes.size() - 1));
    }
    write_skins(scene, file_node, model);
    write_animations(scene, file_node, model);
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
