#include "attention4d/engine/gpu_scene.hpp"

#include <algorithm>

#include "attention4d/engine/command_runner.hpp"
#include "attention4d/engine/context.hpp"
#include "attention4d/engine/error.hpp"
#include "attention4d/engine/upload.hpp"

namespace a4d {

GpuScene::GpuScene(Context& context, CommandRunner& runner) : context_(context), runner_(runner) {
    const auto& vk = context.vk();
    const auto& limits = context.properties().limits;
    max_textures_ = std::min<std::uint32_t>({4096u, limits.maxPerStageDescriptorSamplers,
                                             limits.maxPerStageDescriptorSampledImages, limits.maxDescriptorSetSamplers,
                                             limits.maxDescriptorSetSampledImages});

    VkSamplerCreateInfo sampler_info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    sampler_info.magFilter = VK_FILTER_LINEAR;
    sampler_info.minFilter = VK_FILTER_LINEAR;
    sampler_info.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
    sampler_info.addressModeU = sampler_info.addressModeV = sampler_info.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    sampler_info.maxLod = VK_LOD_CLAMP_NONE;
    if (context.features().sampler_anisotropy) {
        sampler_info.anisotropyEnable = VK_TRUE;
        sampler_info.maxAnisotropy = std::min(8.0f, limits.maxSamplerAnisotropy);
    }
    vk_check(vk.vkCreateSampler(context.device(), &sampler_info, nullptr, &sampler_), "vkCreateSampler");

    VkDescriptorSetLayoutBinding binding{};
    binding.binding = 0;
    binding.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    binding.descriptorCount = max_textures_;
    binding.stageFlags = VK_SHADER_STAGE_FRAGMENT_BIT | VK_SHADER_STAGE_COMPUTE_BIT;
    const VkDescriptorBindingFlags flags =
        VK_DESCRIPTOR_BINDING_PARTIALLY_BOUND_BIT | VK_DESCRIPTOR_BINDING_VARIABLE_DESCRIPTOR_COUNT_BIT;
    VkDescriptorSetLayoutBindingFlagsCreateInfo binding_flags{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_BINDING_FLAGS_CREATE_INFO};
    binding_flags.bindingCount = 1;
    binding_flags.pBindingFlags = &flags;
    VkDescriptorSetLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    layout_info.pNext = &binding_flags;
    layout_info.bindingCount = 1;
    layout_info.pBindings = &binding;
    VkResult result = vk.vkCreateDescriptorSetLayout(context.device(), &layout_info, nullptr, &texture_layout_);
    if (result != VK_SUCCESS) {
        vk.vkDestroySampler(context.device(), sampler_, nullptr);
        throw VulkanError(result, "vkCreateDescriptorSetLayout (textures)");
    }
    rebuild_texture_set();
}

GpuScene::~GpuScene() {
    const auto& vk = context_.vk();
    if (texture_pool_) vk.vkDestroyDescriptorPool(context_.device(), texture_pool_, nullptr);
    vk.vkDestroyDescriptorSetLayout(context_.device(), texture_layout_, nullptr);
    vk.vkDestroySampler(context_.device(), sampler_, nullptr);
}

ModelHandle GpuScene::add_model(std::shared_ptr<const SceneData> data) {
    if (!data || data->parts.empty()) throw Error("GpuScene::add_model: the model has no parts");
    if (textures_.size() + data->textures.size() > max_textures_) {
        throw Error(data->source + ": the scene would hold " + std::to_string(textures_.size() + data->textures.size()) +
                    " textures; this device allows " + std::to_string(max_textures_));
    }
    auto model = std::make_unique<GpuModel>();
    model->vertices = create_device_buffer(runner_, data->vertices.data(), data->vertices.size() * sizeof(Vertex),
                                           VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    model->indices = create_device_buffer(runner_, data->indices.data(), data->indices.size() * sizeof(std::uint32_t),
                                          VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    model->first_texture = static_cast<std::uint32_t>(textures_.size());
    for (const TextureImage& texture : data->textures) {
        textures_.push_back(create_texture_rgba8(runner_, texture.rgba.data(), texture.width, texture.height));
    }
    model->data = std::move(data);
    models_.push_back(std::move(model));
    rebuild_texture_set();
    return static_cast<ModelHandle>(models_.size() - 1);
}

void GpuScene::rebuild_texture_set() {
    const auto& vk = context_.vk();
    if (texture_pool_) vk.vkDestroyDescriptorPool(context_.device(), texture_pool_, nullptr);
    texture_pool_ = VK_NULL_HANDLE;
    const std::uint32_t count = std::max<std::uint32_t>(1, static_cast<std::uint32_t>(textures_.size()));
    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, count};
    VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pool_info.maxSets = 1;
    pool_info.poolSizeCount = 1;
    pool_info.pPoolSizes = &size;
    vk_check(vk.vkCreateDescriptorPool(context_.device(), &pool_info, nullptr, &texture_pool_), "vkCreateDescriptorPool");

    VkDescriptorSetVariableDescriptorCountAllocateInfo variable{
        VK_STRUCTURE_TYPE_DESCRIPTOR_SET_VARIABLE_DESCRIPTOR_COUNT_ALLOCATE_INFO};
    variable.descriptorSetCount = 1;
    variable.pDescriptorCounts = &count;
    VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    alloc.pNext = &variable;
    alloc.descriptorPool = texture_pool_;
    alloc.descriptorSetCount = 1;
    alloc.pSetLayouts = &texture_layout_;
    vk_check(vk.vkAllocateDescriptorSets(context_.device(), &alloc, &texture_set_), "vkAllocateDescriptorSets (textures)");
    if (textures_.empty()) return;  // partially bound: the one slot stays unwritten and is never read

    std::vector<VkDescriptorImageInfo> infos(textures_.size());
    for (std::size_t i = 0; i < textures_.size(); ++i) {
        infos[i] = {sampler_, textures_[i].view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    }
    VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    write.dstSet = texture_set_;
    write.dstBinding = 0;
    write.descriptorCount = static_cast<std::uint32_t>(infos.size());
    write.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    write.pImageInfo = infos.data();
    vk.vkUpdateDescriptorSets(context_.device(), 1, &write, 0, nullptr);
}

}  // namespace a4d
