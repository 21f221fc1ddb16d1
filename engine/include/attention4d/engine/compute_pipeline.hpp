// Compute pipelines: a descriptor-set layout made from a binding list, push constants,
// specialization constants (workgroup size, bin counts, ...), and a dispatch helper. Descriptor
// sets come from a DescriptorArena (descriptors.hpp) that is reset per frame.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <vulkan/vulkan_core.h>

#include "attention4d/engine/descriptors.hpp"

namespace a4d {

class Context;

struct SpecializationConstant {
    std::uint32_t id = 0;
    std::uint32_t value = 0;  // GLSL int/uint/bool constants; floats via std::bit_cast
};

struct ComputePipelineDesc {
    std::span<const std::uint32_t> spirv;
    std::vector<DescriptorBinding> bindings;  // set 0
    std::uint32_t push_constant_bytes = 0;
    std::vector<SpecializationConstant> specialization;
};

class ComputePipeline {
public:
    ComputePipeline(Context& context, const ComputePipelineDesc& desc);
    ~ComputePipeline();
    ComputePipeline(const ComputePipeline&) = delete;
    ComputePipeline& operator=(const ComputePipeline&) = delete;

    VkPipeline handle() const { return pipeline_; }
    VkPipelineLayout layout() const { return layout_; }
    VkDescriptorSetLayout set_layout() const { return set_layout_; }

    // Binds the pipeline and set, pushes the constants, dispatches `groups` workgroups.
    void dispatch(VkCommandBuffer cmd, VkDescriptorSet set, const void* push, std::uint32_t groups_x,
                  std::uint32_t groups_y = 1, std::uint32_t groups_z = 1) const;

private:
    Context& context_;
    std::uint32_t push_bytes_;
    VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
    VkPipelineLayout layout_ = VK_NULL_HANDLE;
    VkPipeline pipeline_ = VK_NULL_HANDLE;
};

// Workgroups needed to cover `items` with groups of `group_size`.
constexpr std::uint32_t group_count(std::uint32_t items, std::uint32_t group_size) {
    return (items + group_size - 1) / group_size;
}

}  // namespace a4d
