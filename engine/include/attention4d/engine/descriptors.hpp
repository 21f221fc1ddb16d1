// Descriptor sets: layouts from binding lists, an arena that hands out sets until it is reset,
// and a writer that fills a set in one vkUpdateDescriptorSets.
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

// Throws VulkanError naming `what`.
VkDescriptorSetLayout create_descriptor_set_layout(const Context& context, std::span<const DescriptorBinding> bindings,
                                                   VkShaderStageFlags stages, const char* what);

// A descriptor pool that hands out sets for one frame and is reset for the next.
class DescriptorArena {
public:
    explicit DescriptorArena(Context& context, std::uint32_t max_sets = 256);
    ~DescriptorArena();
    DescriptorArena(const DescriptorArena&) = delete;
    DescriptorArena& operator=(const DescriptorArena&) = delete;

    // Throws a4d::Error when more than max_sets were allocated since the last reset().
    VkDescriptorSet allocate(VkDescriptorSetLayout layout);
    // Only when no submission using the sets is in flight.
    void reset();

private:
    Context& context_;
    std::uint32_t max_sets_;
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
    DescriptorWriter& texel_buffer(std::uint32_t binding, VkBufferView view,
                                   VkDescriptorType type = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER);
    void update(const Context& context);

private:
    struct Entry {
        std::uint32_t binding;
        VkDescriptorType type;
        VkDescriptorBufferInfo buffer;
        VkDescriptorImageInfo image;
        VkBufferView texel_view;
    };
    VkDescriptorSet set_;
    std::vector<Entry> entries_;
};

}  // namespace a4d
