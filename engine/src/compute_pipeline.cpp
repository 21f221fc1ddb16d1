#include "attention4d/engine/compute_pipeline.hpp"

#include "attention4d/engine/context.hpp"
#include "attention4d/engine/error.hpp"
#include "attention4d/engine/shader_module.hpp"

namespace a4d {

ComputePipeline::ComputePipeline(Context& context, const ComputePipelineDesc& desc)
    : context_(context), push_bytes_(desc.push_constant_bytes) {
    const auto& vk = context.vk();
    std::vector<VkDescriptorSetLayoutBinding> bindings;
    for (const auto& b : desc.bindings) {
        bindings.push_back({b.binding, b.type, b.count, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
    }
    VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    set_info.bindingCount = static_cast<std::uint32_t>(bindings.size());
    set_info.pBindings = bindings.data();
    vk_check(vk.vkCreateDescriptorSetLayout(context.device(), &set_info, nullptr, &set_layout_),
             "vkCreateDescriptorSetLayout (compute)");

    VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, desc.push_constant_bytes};
    VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layout_info.setLayoutCount = 1;
    layout_info.pSetLayouts = &set_layout_;
    layout_info.pushConstantRangeCount = desc.push_constant_bytes ? 1 : 0;
    layout_info.pPushConstantRanges = &push;
    VkResult result = vk.vkCreatePipelineLayout(context.device(), &layout_info, nullptr, &layout_);
    if (result != VK_SUCCESS) {
        vk.vkDestroyDescriptorSetLayout(context.device(), set_layout_, nullptr);
        throw VulkanError(result, "vkCreatePipelineLayout (compute)");
    }

    std::vector<VkSpecializationMapEntry> entries;
    std::vector<std::uint32_t> values;
    for (const auto& constant : desc.specialization) {
        entries.push_back({constant.id, static_cast<std::uint32_t>(values.size() * 4), 4});
        values.push_back(constant.value);
    }
    VkSpecializationInfo specialization{static_cast<std::uint32_t>(entries.size()), entries.data(), values.size() * 4,
                                        values.data()};
    try {
        ShaderModule module(context, desc.spirv);
        VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
        info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
        info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
        info.stage.module = module.handle();
        info.stage.pName = "main";
        info.stage.pSpecializationInfo = entries.empty() ? nullptr : &specialization;
        info.layout = layout_;
        vk_check(vk.vkCreateComputePipelines(context.device(), VK_NULL_HANDLE, 1, &info, nullptr, &pipeline_),
                 "vkCreateComputePipelines");
    } catch (...) {
        vk.vkDestroyPipelineLayout(context.device(), layout_, nullptr);
        vk.vkDestroyDescriptorSetLayout(context.device(), set_layout_, nullptr);
        throw;
    }
}

ComputePipeline::~ComputePipeline() {
    const auto& vk = context_.vk();
    vk.vkDestroyPipeline(context_.device(), pipeline_, nullptr);
    vk.vkDestroyPipelineLayout(context_.device(), layout_, nullptr);
    vk.vkDestroyDescriptorSetLayout(context_.device(), set_layout_, nullptr);
}

void ComputePipeline::dispatch(VkCommandBuffer cmd, VkDescriptorSet set, const void* push, std::uint32_t groups_x,
                               std::uint32_t groups_y, std::uint32_t groups_z) const {
    const auto& vk = context_.vk();
    vk.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
    if (set) vk.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set, 0, nullptr);
    if (push_bytes_) vk.vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes_, push);
    vk.vkCmdDispatch(cmd, groups_x, groups_y, groups_z);
}

DescriptorArena::DescriptorArena(Context& context, std::uint32_t max_sets) : context_(context) {
    const VkDescriptorPoolSize sizes[] = {
        {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, max_sets * 8},
        {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, max_sets * 2},
        {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, max_sets * 4},
        {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, max_sets * 2},
    };
    VkDescriptorPoolCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    info.maxSets = max_sets;
    info.poolSizeCount = 4;
    info.pPoolSizes = sizes;
    vk_check(context.vk().vkCreateDescriptorPool(context.device(), &info, nullptr, &pool_), "vkCreateDescriptorPool");
}

DescriptorArena::~DescriptorArena() { context_.vk().vkDestroyDescriptorPool(context_.device(), pool_, nullptr); }

VkDescriptorSet DescriptorArena::allocate(VkDescriptorSetLayout layout) {
    VkDescriptorSetAllocateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    info.descriptorPool = pool_;
    info.descriptorSetCount = 1;
    info.pSetLayouts = &layout;
    VkDescriptorSet set = VK_NULL_HANDLE;
    vk_check(context_.vk().vkAllocateDescriptorSets(context_.device(), &info, &set), "vkAllocateDescriptorSets");
    return set;
}

void DescriptorArena::reset() {
    vk_check(context_.vk().vkResetDescriptorPool(context_.device(), pool_, 0), "vkResetDescriptorPool");
}

DescriptorWriter& DescriptorWriter::buffer(std::uint32_t binding, VkBuffer buffer, VkDeviceSize offset, VkDeviceSize range,
                                           VkDescriptorType type) {
    entries_.push_back({binding, type, {buffer, offset, range}, {}});
    return *this;
}

DescriptorWriter& DescriptorWriter::sampled_image(std::uint32_t binding, VkSampler sampler, VkImageView view,
                                                  VkImageLayout layout) {
    entries_.push_back({binding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, {}, {sampler, view, layout}});
    return *this;
}

DescriptorWriter& DescriptorWriter::storage_image(std::uint32_t binding, VkImageView view) {
    entries_.push_back({binding, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, {}, {VK_NULL_HANDLE, view, VK_IMAGE_LAYOUT_GENERAL}});
    return *this;
}

void DescriptorWriter::update(const Context& context) {
    std::vector<VkWriteDescriptorSet> writes;
    writes.reserve(entries_.size());
    for (const Entry& e : entries_) {
        VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        write.dstSet = set_;
        write.dstBinding = e.binding;
        write.descriptorCount = 1;
        write.descriptorType = e.type;
        const bool is_image = e.type == VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER || e.type == VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
        if (is_image) write.pImageInfo = &e.image;
        else write.pBufferInfo = &e.buffer;
        writes.push_back(write);
    }
    context.vk().vkUpdateDescriptorSets(context.device(), static_cast<std::uint32_t>(writes.size()), writes.data(), 0, nullptr);
}

}  // namespace a4d
