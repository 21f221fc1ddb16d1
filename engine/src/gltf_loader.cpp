#include "attention4d/engine/gltf_loader.hpp"

#include <array>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>

#include <tiny_gltf.h>

#include "attention4d/core/error.hpp"
#include "attention4d/core/srgb.hpp"

namespace a4d {

namespace {

// Reads one accessor's elements as floats, after checking that every byte it names exists.
class AccessorReader {
public:
    AccessorReader(const tinygltf::Model& model, int accessor_index, const std::string& path, const std::string& what)
        : path_(path), what_(what) {
        if (accessor_index < 0 || accessor_index >= static_cast<int>(model.accessors.size())) {
            fail("refers to accessor " + std::to_string(accessor_index) + ", which does not exist");
        }
        accessor_ = &model.accessors[static_cast<std::size_t>(accessor_index)];
        if (accessor_->sparse.isSparse) fail("uses a sparse accessor, which attention4d does not read");
        if (accessor_->bufferView < 0 || accessor_->bufferView >= static_cast<int>(model.bufferViews.size())) {
            fail("has an accessor without a valid buffer view");
        }
        const auto& view = model.bufferViews[static_cast<std::size_t>(accessor_->bufferView)];
        if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size())) fail("has a buffer view without a buffer");
        const auto& buffer = model.buffers[static_cast<std::size_t>(view.buffer)];
        components_ = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(accessor_->type));
        component_size_ = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(accessor_->componentType));
        if (components_ <= 0 || component_size_ <= 0) fail("has an accessor of unknown type");
        element_size_ = static_cast<std::size_t>(components_ * component_size_);
        stride_ = view.byteStride ? view.byteStride : element_size_;
        if (stride_ < element_size_) fail("has a buffer view stride smaller than its elements");
        if (view.byteOffset + view.byteLength > buffer.data.size()) {
            fail("has a buffer view that runs past the end of its buffer (" +
                 std::to_string(view.byteOffset + view.byteLength) + " > " + std::to_string(buffer.data.size()) +
                 " bytes)");
        }
        if (accessor_->count > 0) {
            const std::size_t last = accessor_->byteOffset + stride_ * (accessor_->count - 1) + element_size_;
            if (last > view.byteLength) {
                fail("has an accessor out of range: " + std::to_string(accessor_->count) + " elements need " +
                     std::to_string(last) + " bytes of a " + std::to_string(view.byteLength) + "-byte buffer view");
            }
        }
        data_ = buffer.data.data() + view.byteOffset + accessor_->byteOffset;
    }

    std::size_t count() const { return accessor_->count; }
    int components() const { return components_; }
    int component_type() const { return accessor_->componentType; }

    // Component c of element i, normalized integers mapped to [0, 1] or [-1, 1] as glTF says.
    float component(std::size_t i, int c) const {
        const unsigned char* p = data_ + i * stride_ + static_cast<std::size_t>(c * component_size_);
        switch (accessor_->componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: { float v; std::memcpy(&v, p, 4); return v; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return accessor_->normalized || normalized_hint_ ? p[0] / 255.0f : p[0];
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const float v = static_cast<float>(static_cast<std::int8_t>(p[0]));
            return accessor_->normalized || normalized_hint_ ? std::max(v / 127.0f, -1.0f) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t v; std::memcpy(&v, p, 2);
            return accessor_->normalized || normalized_hint_ ? v / 65535.0f : v;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            std::int16_t v; std::memcpy(&v, p, 2);
            return accessor_->normalized || normalized_hint_ ? std::max(v / 32767.0f, -1.0f) : static_cast<float>(v);
        }
        default: fail("has a float attribute of an integer type it cannot hold");
        }
        return 0.0f;
    }

    std::uint32_t index(std::size_t i) const {
        const unsigned char* p = data_ + i * stride_;
        switch (accessor_->componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return p[0];
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
        default: fail("has indices that are not unsigned 8-, 16- or 32-bit integers");
        }
        return 0;
    }

    // Vertex colours and texture coordinates stored as integers are always normalized in glTF.
    void assume_normalized() { normalized_hint_ = true; }

    [[noreturn]] void fail(const std::string& problem) const { throw SceneLoadError(path_, what_ + " " + problem); }

private:
    const tinygltf::Accessor* accessor_ = nullptr;
    const unsigned char* data_ = nullptr;
    std::string path_, what_;
    int components_ = 0, component_size_ = 0;
    std::size_t element_size_ = 0, stride_ = 0;
    bool normalized_hint_ = false;
};

Eigen::Matrix4d node_local_matrix(const tinygltf::Node& node) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    if (node.matrix.size() == 16) {
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) m(r, c) = node.matrix[static_cast<std::size_t>(c * 4 + r)];
        return m;
    }
    Eigen::Affine3d t = Eigen::Affine3d::Identity();
    if (node.translation.size() == 3) t.translate(Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]));
    if (node.rotation.size() == 4) {
        t.rotate(Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]).normalized());
    }
    if (node.scale.size() == 3) t.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
    return t.matrix();
}

// A glTF COLOR_0 (linear light) as Vertex::color holds it: RGB sRGB-encoded, alpha linear.
std::uint32_t pack_vertex_colour(float r, float g, float b, float a) {
    return code_value(linear_to_srgb(r)) | (code_value(linear_to_srgb(g)) << 8) | (code_value(linear_to_srgb(b)) << 16) |
           (code_value(a) << 24);
}

// glTF images decoded by tinygltf (stb) → RGBA8.
TextureImage to_rgba8(const tinygltf::Image& image, const std::string& path) {
    TextureImage out;
    out.name = image.name.empty() ? image.uri : image.name;
    if (image.width <= 0 || image.height <= 0 || image.image.empty()) {
        throw SceneLoadError(path, "image '" + out.name + "' could not be decoded");
    }
    out.width = static_cast<std::uint32_t>(image.width);
    out.height = static_cast<std::uint32_t>(image.height);
    const std::size_t texels = std::size_t(out.width) * out.height;
    const int channels = image.component;
    const int bytes_per_channel = image.bits == 16 ? 2 : 1;
    if (channels < 1 || channels > 4 || image.image.size() < texels * channels * bytes_per_channel) {
        throw SceneLoadError(path, "image '" + out.name + "' has an unexpected pixel layout");
    }
    out.rgba.resize(texels * 4);
    for (std::size_t i = 0; i < texels; ++i) {
        std::uint8_t c[4] = {0, 0, 0, 255};
        for (int k = 0; k < channels; ++k) {
            const std::size_t at = (i * channels + k) * bytes_per_channel;
            // 16-bit PNGs: keep the high byte (big-endian order from stb is converted to native).
            c[k] = bytes_per_channel == 2 ? static_cast<std::uint8_t>(
                                                 reinterpret_cast<const std::uint16_t*>(image.image.data())[at / 2] >> 8)
                                           : image.image[at];
        }
        if (channels == 1) c[1] = c[2] = c[0];
        if (channels == 2) { c[3] = c[1]; c[1] = c[2] = c[0]; }
        std::memcpy(&out.rgba[i * 4], c, 4);
    }
    return out;
}

std::vector<std::uint32_t> triangle_list(const tinygltf::Primitive& primitive, std::vector<std::uint32_t> indices) {
    std::vector<std::uint32_t> out;
    switch (primitive.mode) {
    case TINYGLTF_MODE_TRIANGLES:
        indices.resize(indices.size() / 3 * 3);
        return indices;
    case TINYGLTF_MODE_TRIANGLE_STRIP:
        for (std::size_t i = 2; i < indices.size(); ++i) {
            // Every second triangle of a strip is flipped to keep the winding.
            if (i % 2 == 0) out.insert(out.end(), {indices[i - 2], indices[i - 1], indices[i]});
            else out.insert(out.end(), {indices[i - 1], indices[i - 2], indices[i]});
        }
        return out;
    case TINYGLTF_MODE_TRIANGLE_FAN:
        for (std::size_t i = 2; i < indices.size(); ++i) out.insert(out.end(), {indices[0], indices[i - 1], indices[i]});
        return out;
    default: return {};
    }
}

void read_skins(const tinygltf::Model& model, const std::string& path, SceneData& scene) {
    for (std::size_t s = 0; s < model.skins.size(); ++s) {
        const tinygltf::Skin& source = model.skins[s];
        const std::string what = "skin " + std::to_string(s) + " ('" + source.name + "')";
        Skin skin;
        skin.name = source.name;
        for (int joint : source.joints) {
            if (joint < 0 || joint >= static_cast<int>(scene.nodes.size())) {
                throw SceneLoadError(path, what + " names joint node " + std::to_string(joint) + ", which does not exist");
            }
            skin.joints.push_back(joint);
        }
        skin.inverse_bind.assign(skin.joints.size(), Eigen::Matrix4d::Identity());
        if (source.inverseBindMatrices >= 0) {
            AccessorReader matrices(model, source.inverseBindMatrices, path, what + " inverseBindMatrices");
            if (matrices.count() != skin.joints.size() || matrices.components() != 16) {
                matrices.fail("must hold one 4x4 matrix per joint");
            }
            for (std::size_t j = 0; j < skin.joints.size(); ++j)
                for (int c = 0; c < 16; ++c) skin.inverse_bind[j](c % 4, c / 4) = matrices.component(j, c);
        }
        scene.skins.push_back(std::move(skin));
    }
    // Joint indices must name joints of the part's skin.
    for (const Part& part : scene.parts) {
        if (part.skin < 0) continue;
        const std::size_t joints = scene.skins[static_cast<std::size_t>(part.skin)].joints.size();
        for (std::uint32_t v = 0; v < part.vertex_count; ++v) {
            const VertexSkin& skin = scene.vertex_skins[static_cast<std::size_t>(part.vertex_offset) + v];
            for (int c = 0; c < 4; ++c) {
                if (skin.weights[c] > 0 && skin.joints[c] >= joints) {
                    throw SceneLoadError(path, "a vertex of node '" + scene.nodes[static_cast<std::size_t>(part.node)].name +
                                                   "' uses joint " + std::to_string(skin.joints[c]) + " of a skin with " +
                                                   std::to_string(joints) + " joints");
                }
            }
        }
    }
}

void read_animations(const tinygltf::Model& model, const std::string& path, SceneData& scene) {
    for (std::size_t a = 0; a < model.animations.size(); ++a) {
        const tinygltf::Animation& source = model.animations[a];
        const std::string what = "animation " + std::to_string(a) + " ('" + source.name + "')";
        Animation animation;
        animation.name = source.name.empty() ? "animation " + std::to_string(a) : source.name;
        for (std::size_t s = 0; s < source.samplers.size(); ++s) {
            const tinygltf::AnimationSampler& sampler = source.samplers[s];
            AnimationSampler out;
            if (sampler.interpolation == "STEP") out.interpolation = AnimationSampler::Interpolation::step;
            if (sampler.interpolation == "CUBICSPLINE") out.interpolation = AnimationSampler::Interpolation::cubic_spline;
            AccessorReader input(model, sampler.input, path, what + " sampler " + std::to_string(s) + " input");
            AccessorReader output(model, sampler.output, path, what + " sampler " + std::to_string(s) + " output");
            output.assume_normalized();
            for (std::size_t k = 0; k < input.count(); ++k) {
                out.times.push_back(input.component(k, 0));
                if (k > 0 && out.times[k] < out.times[k - 1]) input.fail("has keyframe times that go backwards");
            }
            for (std::size_t k = 0; k < output.count(); ++k) {
                Eigen::Vector4d v = Eigen::Vector4d::Zero();
                for (int c = 0; c < std::min(4, output.components()); ++c) v[c] = output.component(k, c);
                out.values.push_back(v);
            }
            const std::size_t per_key = out.interpolation == AnimationSampler::Interpolation::cubic_spline ? 3 : 1;
            // (Morph-target weights have several values a key; those samplers are skipped below.)
            if (output.components() > 1 && out.values.size() != out.times.size() * per_key) {
                output.fail("holds " + std::to_string(out.values.size()) + " values for " + std::to_string(out.times.size()) + " keyframes");
            }
            if (!out.times.empty()) animation.duration = std::max(animation.duration, out.times.back());
            animation.samplers.push_back(std::move(out));
        }
        for (const tinygltf::AnimationChannel& channel : source.channels) {
            AnimationChannel out;
            if (channel.target_path == "translation") {
                out.path = AnimationChannel::Path::translation;
            } else if (channel.target_path == "rotation") {
                out.path = AnimationChannel::Path::rotation;
            } else if (channel.target_path == "scale") {
                out.path = AnimationChannel::Path::scale;
            } else {
                scene.warnings.push_back(what + ": " + channel.target_path + " channel skipped (morph targets are not rendered)");
                continue;
            }
            if (channel.target_node < 0 || channel.target_node >= static_cast<int>(scene.nodes.size()) || channel.sampler < 0 ||
                channel.sampler >= static_cast<int>(animation.samplers.size())) {
                throw SceneLoadError(path, what + " has a channel with a missing node or sampler");
            }
            out.node = channel.target_node;
            out.sampler = channel.sampler;
            animation.channels.push_back(out);
        }
        scene.animations.push_back(std::move(animation));
    }
}

// tinygltf hands an image in a buffer view to its decoder without checking that the view lies
// inside its buffer: a .glb whose view runs past the buffer made stb read beyond it (found by
// tests/fuzz/fuzz_gltf_loader). The check, then tinygltf's own decoder.
bool decode_image_within_its_buffer(tinygltf::Image* image, const int index, std::string* error, std::string* warning, int width, int height,
                                    const unsigned char* bytes, int size, void* model_being_loaded) {
    const auto* model = static_cast<const tinygltf::Model*>(model_being_loaded);
    if (image->bufferView >= 0) {
        const auto& view = model->bufferViews.at(static_cast<std::size_t>(image->bufferView));  // tinygltf checked the index
        const auto& buffer = model->buffers.at(static_cast<std::size_t>(view.buffer));
        if (view.byteOffset > buffer.data.size() || view.byteLength > buffer.data.size() - view.byteOffset) {
            if (error) {
                *error += "image " + std::to_string(index) + ": its buffer view (offset " + std::to_string(view.byteOffset) + ", " +
                          std::to_string(view.byteLength) + " bytes) runs past its buffer (" + std::to_string(buffer.data.size()) + " bytes)\n";
            }
            return false;
        }
    }
    return tinygltf::LoadImageData(image, index, error, warning, width, height, bytes, size, nullptr);
}

}  // namespace

SceneData load_gltf(const std::string& path, const GltfLoadOptions& options) {
    std::ifstream file(path, std::ios::binary);
    if (!file) throw SceneLoadError(path, "cannot be opened (missing or unreadable)");
    char magic[4] = {};
    file.read(magic, 4);
    const std::streamsize got = file.gcount();
    file.close();

    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    loader.SetImageLoader(decode_image_within_its_buffer, &model);
    std::string error, warning;
    bool ok = false;
    if (got == 4 && std::memcmp(magic, "glTF", 4) == 0) {
        ok = loader.LoadBinaryFromFile(&model, &error, &warning, path);
    } else {
        // A .gltf is JSON: its first non-blank byte is '{'. Anything else is not a glTF file.
        std::ifstream text(path, std::ios::binary);
        char c = 0;
        while (text.get(c) && std::isspace(static_cast<unsigned char>(c))) {}
        if (c != '{') {
            throw SceneLoadError(path, "is not a glTF file (neither a .glb with the 'glTF' magic nor a JSON .gltf)");
        }
        ok = loader.LoadASCIIFromFile(&model, &error, &warning, path);
    }
    if (!ok || !error.empty()) {
        while (!error.empty() && (error.back() == '\n' || error.back() == ' ')) error.pop_back();
        throw SceneLoadError(path, error.empty() ? "tinygltf could not parse it" : error);
    }

    SceneData scene;
    scene.source = path;
    if (!warning.empty()) scene.warnings.push_back(warning);

    // Textures: only images used as base colour are kept; glTF image index → our texture index.
    std::map<int, int> texture_of_image;
    auto base_color_image = [&](const tinygltf::Material& material) -> int {
        const int texture = material.pbrMetallicRoughness.baseColorTexture.index;
        if (texture < 0) return -1;
        if (texture >= static_cast<int>(model.textures.size())) {
            throw SceneLoadError(path, "material '" + material.name + "' refers to texture " + std::to_string(texture) +
                                           ", which does not exist");
        }
        const int source = model.textures[static_cast<std::size_t>(texture)].source;
        if (source < 0 || source >= static_cast<int>(model.images.size())) {
            throw SceneLoadError(path, "texture " + std::to_string(texture) + " has no valid image");
        }
        return source;
    };
    for (const auto& material : model.materials) {
        Material m;
        m.name = material.name;
        m.double_sided = material.doubleSided;
        const auto& factor = material.pbrMetallicRoughness.baseColorFactor;
        if (factor.size() == 4) m.base_color_factor = Eigen::Vector4f(float(factor[0]), float(factor[1]), float(factor[2]), float(factor[3]));
        const int image = base_color_image(material);
        if (image >= 0) {
            auto found = texture_of_image.find(image);
            if (found == texture_of_image.end()) {
                scene.textures.push_back(to_rgba8(model.images[static_cast<std::size_t>(image)], path));
                found = texture_of_image.emplace(image, static_cast<int>(scene.textures.size() - 1)).first;
            }
            m.base_color_texture = found->second;
        }
        scene.materials.push_back(std::move(m));
    }

    // Nodes: names and model-space transforms, walked from the scene's roots.
    scene.nodes.resize(model.nodes.size());
    for (std::size_t i = 0; i < model.nodes.size(); ++i) {
        const tinygltf::Node& source = model.nodes[i];
        Node& node = scene.nodes[i];
        node.name = source.name;
        node.has_matrix = source.matrix.size() == 16;
        node.local = node_local_matrix(source);
        if (source.translation.size() == 3) node.translation = Eigen::Vector3d(source.translation[0], source.translation[1], source.translation[2]);
        if (source.rotation.size() == 4) {
            node.rotation = Eigen::Quaterniond(source.rotation[3], source.rotation[0], source.rotation[1], source.rotation[2]).normalized();
        }
        if (source.scale.size() == 3) node.scale = Eigen::Vector3d(source.scale[0], source.scale[1], source.scale[2]);
    }
    for (const tinygltf::Mesh& mesh : model.meshes) scene.mesh_names.push_back(mesh.name);
    std::vector<int> roots;
    if (!model.scenes.empty()) {
        const int s = model.defaultScene >= 0 && model.defaultScene < static_cast<int>(model.scenes.size()) ? model.defaultScene : 0;
        roots = model.scenes[static_cast<std::size_t>(s)].nodes;
    } else {
        std::vector<bool> is_child(model.nodes.size(), false);
        for (const auto& node : model.nodes)
            for (int child : node.children)
                if (child >= 0 && child < static_cast<int>(model.nodes.size())) is_child[static_cast<std::size_t>(child)] = true;
        for (std::size_t i = 0; i < model.nodes.size(); ++i)
            if (!is_child[i]) roots.push_back(static_cast<int>(i));
    }

    std::vector<bool> visited(model.nodes.size(), false);
    std::map<std::pair<int, int>, MeshSpan> uploaded;  // (mesh, primitive) → where its copy lies
    std::function<void(int, int, const Eigen::Matrix4d&)> visit = [&](int index, int parent, const Eigen::Matrix4d& parent_matrix) {
        if (index < 0 || index >= static_cast<int>(model.nodes.size())) {
            throw SceneLoadError(path, "refers to node " + std::to_string(index) + ", which does not exist");
        }
        if (visited[static_cast<std::size_t>(index)]) {
            throw SceneLoadError(path, "node " + std::to_string(index) + " appears twice in the hierarchy (a cycle or a shared child)");
        }
        visited[static_cast<std::size_t>(index)] = true;
        const tinygltf::Node& node = model.nodes[static_cast<std::size_t>(index)];
        const Eigen::Matrix4d world = parent_matrix * node_local_matrix(node);
        scene.nodes[static_cast<std::size_t>(index)].parent = parent;
        scene.nodes[static_cast<std::size_t>(index)].model_from_node = world;

        if (node.mesh >= 0) {
            if (node.mesh >= static_cast<int>(model.meshes.size())) {
                throw SceneLoadError(path, "node '" + node.name + "' refers to mesh " + std::to_string(node.mesh) + ", which does not exist");
            }
            const tinygltf::Mesh& mesh = model.meshes[static_cast<std::size_t>(node.mesh)];
            for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
                const tinygltf::Primitive& primitive = mesh.primitives[p];
                const std::string what = "mesh '" + mesh.name + "' primitive " + std::to_string(p);
                if (primitive.mode != TINYGLTF_MODE_TRIANGLES && primitive.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
                    primitive.mode != TINYGLTF_MODE_TRIANGLE_FAN) {
                    scene.warnings.push_back(what + ": points or lines skipped (no surface to hit)");
                    continue;
                }
                int texcoord_set = 0;
                if (primitive.material >= static_cast<int>(model.materials.size())) {
                    throw SceneLoadError(path, what + " refers to material " + std::to_string(primitive.material) + ", which does not exist");
                }
                if (primitive.material >= 0) {
                    texcoord_set = model.materials[static_cast<std::size_t>(primitive.material)].pbrMetallicRoughness.baseColorTexture.texCoord;
                }
                const std::string uv_name = "TEXCOORD_" + std::to_string(texcoord_set);
                const bool has_uv = primitive.attributes.count(uv_name) > 0;

                auto key = std::make_pair(node.mesh, static_cast<int>(p));
                auto found = uploaded.find(key);
                if (found == uploaded.end()) {
                    auto position = primitive.attributes.find("POSITION");
                    if (position == primitive.attributes.end()) throw SceneLoadError(path, what + " has no POSITION attribute");
                    AccessorReader positions(model, position->second, path, what + " POSITION");
                    if (positions.components() != 3 || positions.component_type() != TINYGLTF_COMPONENT_TYPE_FLOAT) {
                        positions.fail("is not a float VEC3 (quantized positions are not supported)");
                    }
                    const std::size_t vertex_count = positions.count();
                    const std::size_t vertex_offset = scene.vertices.size();
                    scene.vertices.resize(vertex_offset + vertex_count);
                    for (std::size_t v = 0; v < vertex_count; ++v) {
                        Vertex& out = scene.vertices[vertex_offset + v];
                        for (int c = 0; c < 3; ++c) out.position[c] = positions.component(v, c);
                        out.uv[0] = out.uv[1] = 0.0f;
                        out.color = 0xFFFFFFFFu;
                    }
                    if (has_uv) {
                        AccessorReader uvs(model, primitive.attributes.at(uv_name), path, what + " " + uv_name);
                        uvs.assume_normalized();
                        if (uvs.count() != vertex_count || uvs.components() != 2) uvs.fail("does not hold one VEC2 per vertex");
                        for (std::size_t v = 0; v < vertex_count; ++v) {
                            scene.vertices[vertex_offset + v].uv[0] = uvs.component(v, 0);
                            scene.vertices[vertex_offset + v].uv[1] = uvs.component(v, 1);
                        }
                    }
                    if (auto color = primitive.attributes.find("COLOR_0"); color != primitive.attributes.end()) {
                        AccessorReader colors(model, color->second, path, what + " COLOR_0");
                        colors.assume_normalized();
                        if (colors.count() != vertex_count || colors.components() < 3) colors.fail("does not hold one colour per vertex");
                        for (std::size_t v = 0; v < vertex_count; ++v) {
                            const float a = colors.components() == 4 ? colors.component(v, 3) : 1.0f;
                            scene.vertices[vertex_offset + v].color =
                                pack_vertex_colour(colors.component(v, 0), colors.component(v, 1), colors.component(v, 2), a);
                        }
                    }
                    if (node.skin >= 0 && primitive.attributes.count("JOINTS_0") && primitive.attributes.count("WEIGHTS_0")) {
                        AccessorReader joints(model, primitive.attributes.at("JOINTS_0"), path, what + " JOINTS_0");
                        AccessorReader weights(model, primitive.attributes.at("WEIGHTS_0"), path, what + " WEIGHTS_0");
                        weights.assume_normalized();
                        if (joints.count() != vertex_count || joints.components() != 4 || weights.count() != vertex_count ||
                            weights.components() != 4) {
                            joints.fail("and WEIGHTS_0 must hold four values per vertex");
                        }
                        scene.vertex_skins.resize(scene.vertices.size());
                        for (std::size_t v = 0; v < vertex_count; ++v) {
                            VertexSkin& skin = scene.vertex_skins[vertex_offset + v];
                            float sum = 0;
                            for (int c = 0; c < 4; ++c) {
                                const float joint = joints.component(v, c);
                                if (joint < 0 || joint > 65535) joints.fail("has a joint index out of range");
                                skin.joints[c] = static_cast<std::uint16_t>(joint);
                                skin.weights[c] = std::max(0.0f, weights.component(v, c));
                                sum += skin.weights[c];
                            }
                            // Weights should sum to 1; exporters round. Renormalize (a vertex with
                            // none follows joint 0).
                            if (sum > 0) {
                                for (float& w : skin.weights) w /= sum;
                            } else {
                                skin.weights[0] = 1;
                            }
                        }
                    }
                    std::vector<std::uint32_t> indices;
                    if (primitive.indices >= 0) {
                        AccessorReader index_reader(model, primitive.indices, path, what + " indices");
                        indices.resize(index_reader.count());
                        for (std::size_t i = 0; i < indices.size(); ++i) {
                            indices[i] = index_reader.index(i);
                            if (indices[i] >= vertex_count) {
                                index_reader.fail("has index " + std::to_string(indices[i]) + " at position " + std::to_string(i) +
                                                  ", but only " + std::to_string(vertex_count) + " vertices");
                            }
                        }
                    } else {
                        indices.resize(vertex_count);
                        for (std::size_t i = 0; i < vertex_count; ++i) indices[i] = static_cast<std::uint32_t>(i);
                    }
                    indices = triangle_list(primitive, std::move(indices));
                    const std::size_t first_index = scene.indices.size();
                    scene.indices.insert(scene.indices.end(), indices.begin(), indices.end());
                    found = uploaded.emplace(key, MeshSpan{static_cast<std::uint32_t>(first_index), static_cast<std::uint32_t>(indices.size()),
                                                           static_cast<std::uint32_t>(vertex_offset), static_cast<std::uint32_t>(vertex_count)})
                                .first;
                }
                if (found->second.index_count == 0) continue;
                Part part = part_of_span(found->second, primitive.material, index, node.mesh, has_uv, world);
                if (node.skin >= 0 && !scene.vertex_skins.empty() && primitive.attributes.count("JOINTS_0") &&
                    primitive.attributes.count("WEIGHTS_0")) {
                    if (node.skin >= static_cast<int>(model.skins.size())) {
                        throw SceneLoadError(path, "node '" + node.name + "' refers to skin " + std::to_string(node.skin) + ", which does not exist");
                    }
                    // glTF: a skinned mesh's own node transform is ignored; its joints place it.
                    part.skin = node.skin;
                    part.model_from_part = Eigen::Matrix4d::Identity();
                }
                scene.parts.push_back(part);
            }
        }
        for (int child : node.children) visit(child, index, world);
    };
    for (int root : roots) visit(root, -1, Eigen::Matrix4d::Identity());
    if (!scene.vertex_skins.empty()) scene.vertex_skins.resize(scene.vertices.size());
    read_skins(model, path, scene);
    read_animations(model, path, scene);

    if (scene.parts.empty()) throw SceneLoadError(path, "has no triangles to render");
    finalize_parts(scene);
    assign_texel_pages(scene, options.default_page_size, options.max_page_size);
    return scene;
}

}  // namespace a4d
