// Compute pipelines: a descriptor-set layout made from a binding list, push constants,
// specialization constants (workgroup size, bin counts, ...), and a dispatch helper. Descriptor
// sets come from a DescriptorArena that is reset per frame.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <vulkan/vulkan_core.h>

namespace a4d {

class Context;

struct DescriptorBinding {
    std::uint32_t binding = 0;
    VkDescriptorType type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    std::uint32_t count = 1;
};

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

// A descriptor pool that hands out sets for one frame and is reset for the next.
class DescriptorArena {
public:
    explicit DescriptorArena(Context& context, std::uint32_t max_sets = 256);
    ~DescriptorArena();
    DescriptorArena(const DescriptorArena&) = delete;
    DescriptorArena& operator=(const DescriptorArena&) = delete;

    VkDescriptorSet allocate(VkDescriptorSetLayout layout);
    // Only when no submission using the sets is in flight.
    void reset();

private:
    Context& context_;
    VkDescriptorPool pool_ = VK_NULL_HANDLE;
};

// Collects descriptor writes for one set and applies them in one vkUpdateDescriptorSets.
class DescriptorWriter {
public:
    explicit DescriptorWriter(VkDescriptorSet set) : set_(set) {}
    DescriptorWriter& buffer(std::uint32_t binding, VkBuffer buffer, VkDeviceSize offset = 0,
                             VkDeviceSize range = VK_WHOLE_SIZE, VkDescriptorType type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    DescriptorWriter& sampled_image(std::uint32_t binding, VkSampler sampler, VkImageView view, VkImageLayout layout);
    DescriptorWriter& storage_image(std::uint32_t binding, VkImageView view);
    void update(const Context& context);

private:
    struct Entry {
        std::uint32_t binding;
        VkDescriptorType type;
        VkDescriptorBufferInfo buffer;
        VkDescriptorImageInfo image;
    };
    VkDescriptorSet set_;
    std::vector<Entry> entries_;
};

// Workgroups needed to cover `items` with groups of `group_size`.
constexpr std::uint32_t group_count(std::uint32_t items, std::uint32_t group_size) {
    return (items + group_size - 1) / group_size;
}

}  // namespace a4d
