#include "attention4d/engine/compute_pipeline.hpp"

#include "attention4d/engine/context.hpp"
#include "attention4d/engine/error.hpp"
#include "attention4d/engine/shader_module.hpp"

namespace a4d {

ComputePipeline::ComputePipeline(Context& context, const ComputePipelineDesc& desc)
    : context_(context), push_bytes_(desc.push_constant_bytes) {
    const auto& vk = context.vk();
    set_layout_ = create_descriptor_set_layout(context, desc.bindings, VK_SHADER_STAGE_COMPUTE_BIT, "compute");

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

}  // namespace a4d
