// Models on the GPU: vertex and index buffers per model, and one small descriptor set per
// texture, bound per draw call. (Lavapipe in Mesa 22.3 has neither descriptor indexing nor
// dynamic indexing of sampler arrays, so a texture array indexed in the shader is not portable;
// one set per texture is, and the renderer sorts nothing: it binds only when the texture changes.)
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <vulkan/vulkan_core.h>

#include "attention4d/engine/buffer.hpp"
#include "attention4d/engine/descriptors.hpp"
#include "attention4d/engine/image.hpp"
#include "attention4d/engine/mesh_lod.hpp"
#include "attention4d/engine/normal_cones.hpp"
#include "attention4d/engine/scene_data.hpp"

namespace a4d {

struct SkinPose;

class Context;
class CommandRunner;

using ModelHandle = std::uint32_t;

struct GpuModel {
    std::shared_ptr<const SceneData> data;
    Buffer vertices;
    Buffer indices;
    Buffer vertex_skins;  // VertexSkin per vertex, when the model has skinned parts
    // Simplified nodes of the large rigid parts (mesh_lod.hpp) and their index buffer (empty
    // when no part has any), for views that allow a pixel error.
    PartLods lods;
    Buffer lod_indices;
    // Normal cones of the single-sided parts' clusters, nodes and simplified nodes, for views
    // that leave back faces out (normal_cones.hpp).
    std::vector<PartCones> cones;
    std::shared_ptr<const SkinPose> rest_pose;  // drawn for instances that carry no pose
    std::uint32_t first_texture = 0;  // scene-wide index of the model's texture 0
};

class GpuScene {
public:
    GpuScene(Context& context, CommandRunner& runner, std::uint32_t max_textures = 4096);
    ~GpuScene();
    GpuScene(const GpuScene&) = delete;
    GpuScene& operator=(const GpuScene&) = delete;

    // Uploads a model (buffers, textures with mipmaps) with its simplified nodes, built here
    // (build_part_lods) or given (made beforehand, e.g. on another thread or from lod_cache.hpp).
    ModelHandle add_model(std::shared_ptr<const SceneData> model);
    ModelHandle add_model(std::shared_ptr<const SceneData> model, PartLods lods);
    const GpuModel& model(ModelHandle handle) const { return *models_.at(handle); }
    std::size_t model_count() const { return models_.size(); }

    VkDescriptorSetLayout texture_set_layout() const { return texture_layout_; }
    // The set of a scene-wide texture index; the white placeholder's set for kNoTexture.
    VkDescriptorSet texture_set(std::uint32_t texture_index) const;
    std::uint32_t texture_count() const { return static_cast<std::uint32_t>(textures_.size()); }

private:
    VkDescriptorSet make_set(const Image& image);

    Context& context_;
    CommandRunner& runner_;
    std::uint32_t max_textures_;
    std::vector<std::unique_ptr<GpuModel>> models_;
    std::vector<Image> textures_;
    std::vector<VkDescriptorSet> texture_sets_;
    Image placeholder_;
    VkDescriptorSet placeholder_set_ = VK_NULL_HANDLE;
    VkSampler sampler_ = VK_NULL_HANDLE;
    VkDescriptorSetLayout texture_layout_ = VK_NULL_HANDLE;
    std::unique_ptr<DescriptorArena> texture_sets_arena_;
};

}  // namespace a4d
