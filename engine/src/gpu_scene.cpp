#include "attention4d/engine/gpu_scene.hpp"

#include "attention4d/engine/skinning.hpp"

#include <algorithm>

#include "attention4d/engine/command_runner.hpp"
#include "attention4d/engine/context.hpp"
#include "attention4d/engine/error.hpp"
#include "attention4d/engine/upload.hpp"
#include "id_pass.h"

namespace a4d {

GpuScene::GpuScene(Context& context, CommandRunner& runner, std::uint32_t max_textures)
    : context_(context), runner_(runner), max_textures_(max_textures) {
    const auto& vk = context.vk();
    const auto& limits = context.properties().limits;

    VkSamplerCreateInfo sampler_info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    sampler_info.magFilter = VK_FILTER_LINEAR;
    sampler_info.minFilter = VK_FILTER_LINEAR;
    sampler_info.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
    sampler_info.addressModeU = sampler_info.addressModeV = sampler_info.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    sampler_info.maxLod = VK_LOD_CLAMP_NONE;
    // Anisotropic filtering only on GPUs: lavapipe's (Mesa 22.3) spends minutes on a single
    // frame where a surface passes within millimetres of the eye (measured: > 100 s for a
    // 640×360 key frame 5 mm below the demo room's ceiling, 0.5 s without it), which a tracker
    // that has lost its way can ask for. Bounding the UV derivatives in the shader did not help.
    if (context.features().sampler_anisotropy && context.properties().deviceType != VK_PHYSICAL_DEVICE_TYPE_CPU) {
        sampler_info.anisotropyEnable = VK_TRUE;
        sampler_info.maxAnisotropy = std::min(8.0f, limits.maxSamplerAnisotropy);
    }
    vk_check(vk.vkCreateSampler(context.device(), &sampler_info, nullptr, &sampler_), "vkCreateSampler");

    const DescriptorBinding binding{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER};
    texture_layout_ = create_descriptor_set_layout(context, {&binding, 1},
                                                   VK_SHADER_STAGE_FRAGMENT_BIT | VK_SHADER_STAGE_COMPUTE_BIT, "textures");

    // Never reset: the sets live as long as their textures.
    texture_sets_arena_ = std::make_unique<DescriptorArena>(context, max_textures_ + 1);
    const std::uint8_t white[4] = {255, 255, 255, 255};
    placeholder_ = create_texture_rgba8(runner_, white, 1, 1, false);
    placeholder_set_ = make_set(placeholder_);
}

GpuScene::~GpuScene() {
    const auto& vk = context_.vk();
    vk.vkDestroyDescriptorSetLayout(context_.device(), texture_layout_, nullptr);
    vk.vkDestroySampler(context_.device(), sampler_, nullptr);
}

VkDescriptorSet GpuScene::make_set(const Image& image) {
    const VkDescriptorSet set = texture_sets_arena_->allocate(texture_layout_);
    DescriptorWriter(set).sampled_image(0, sampler_, image.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL).update(context_);
    return set;
}

VkDescriptorSet GpuScene::texture_set(std::uint32_t texture_index) const {
    return texture_index < texture_sets_.size() ? texture_sets_[texture_index] : placeholder_set_;
}

ModelHandle GpuScene::add_model(std::shared_ptr<const SceneData> data) {
    if (!data || data->parts.empty()) throw Error("GpuScene::add_model: the model has no parts");
    PartLods lods = build_part_lods(*data);
    return add_model(std::move(data), std::move(lods));
}

ModelHandle GpuScene::add_model(std::shared_ptr<const SceneData> data, PartLods lods) {
    if (!data || data->parts.empty()) throw Error("GpuScene::add_model: the model has no parts");
    if (lods.parts.size() != data->parts.size()) throw Error(data->source + ": its simplified nodes are of another model");
    if (textures_.size() + data->textures.size() > max_textures_) {
        throw Error(data->source + ": the scene would hold " + std::to_string(textures_.size() + data->textures.size()) +
                    " textures; this GpuScene was made for " + std::to_string(max_textures_));
    }
    auto model = std::make_unique<GpuModel>();
    model->vertices = create_device_buffer(runner_, data->vertices.data(), data->vertices.size() * sizeof(Vertex),
                                           VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    model->indices = create_device_buffer(runner_, data->indices.data(), data->indices.size() * sizeof(std::uint32_t),
                                          VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    model->lods = std::move(lods);
    model->cones = part_cones(*data, model->lods);
    if (!model->lods.indices.empty()) {
        model->lod_indices = create_device_buffer(runner_, model->lods.indices.data(), model->lods.indices.size() * sizeof(std::uint32_t),
                                                  VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    }
    if (!data->vertex_skins.empty()) {
        model->vertex_skins = create_device_buffer(runner_, data->vertex_skins.data(), data->vertex_skins.size() * sizeof(VertexSkin),
                                                   VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
        model->rest_pose = pose_model(*data, rest_locals(*data));
    }
    model->first_texture = static_cast<std::uint32_t>(textures_.size());
    for (const TextureImage& texture : data->textures) {
        textures_.push_back(create_texture_rgba8(runner_, texture.rgba.data(), texture.width, texture.height));
        texture_sets_.push_back(make_set(textures_.back()));
    }
    model->data = std::move(data);
    models_.push_back(std::move(model));
    return static_cast<ModelHandle>(models_.size() - 1);
}

}  // namespace a4d
