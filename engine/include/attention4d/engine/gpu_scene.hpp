// Models on the GPU: vertex and index buffers per model, and one bindless array of every model's
// textures, so a single draw list can mix any models without rebinding textures.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <vulkan/vulkan_core.h>

#include "attention4d/engine/buffer.hpp"
#include "attention4d/engine/image.hpp"
#include "attention4d/engine/scene_data.hpp"

namespace a4d {

class Context;
class CommandRunner;

using ModelHandle = std::uint32_t;

struct GpuModel {
    std::shared_ptr<const SceneData> data;
    Buffer vertices;
    Buffer indices;
    std::uint32_t first_texture = 0;  // index of the model's texture 0 in the bindless array
};

class GpuScene {
public:
    GpuScene(Context& context, CommandRunner& runner);
    ~GpuScene();
    GpuScene(const GpuScene&) = delete;
    GpuScene& operator=(const GpuScene&) = delete;

    // Uploads a model (buffers, textures with mipmaps). Not while a submission that uses this
    // scene is in flight: the texture descriptor set is rebuilt.
    ModelHandle add_model(std::shared_ptr<const SceneData> model);
    const GpuModel& model(ModelHandle handle) const { return *models_.at(handle); }
    std::size_t model_count() const { return models_.size(); }

    VkDescriptorSetLayout texture_set_layout() const { return texture_layout_; }
    VkDescriptorSet texture_set() const { return texture_set_; }
    std::uint32_t texture_count() const { return static_cast<std::uint32_t>(textures_.size()); }

private:
    void rebuild_texture_set();

    Context& context_;
    CommandRunner& runner_;
    std::vector<std::unique_ptr<GpuModel>> models_;
    std::vector<Image> textures_;
    VkSampler sampler_ = VK_NULL_HANDLE;
    VkDescriptorSetLayout texture_layout_ = VK_NULL_HANDLE;
    VkDescriptorPool texture_pool_ = VK_NULL_HANDLE;
    VkDescriptorSet texture_set_ = VK_NULL_HANDLE;
    std::uint32_t max_textures_ = 0;
};

}  // namespace a4d
