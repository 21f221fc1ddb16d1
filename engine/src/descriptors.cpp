#include "attention4d/engine/descriptors.hpp"

#include <iterator>
#include <string>

#include "attention4d/engine/context.hpp"
#include "attention4d/engine/error.hpp"

namespace a4d {

VkDescriptorSetLayout create_descriptor_set_layout(const Context& context, std::span<const DescriptorBinding> bindings,
                                                   VkShaderStageFlags stages, const char* what) {
    std::vector<VkDescriptorSetLayoutBinding> vk_bindings;
    for (const auto& b : bindings) vk_bindings.push_back({b.binding, b.type, b.count, stages, nullptr});
    VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    info.bindingCount = static_cast<std::uint32_t>(vk_bindings.size());
    info.pBindings = vk_bindings.data();
    VkDescriptorSetLayout layout = VK_NULL_HANDLE;
    vk_check(context.vk().vkCreateDescriptorSetLayout(context.device(), &info, nullptr, &layout),
             (std::string("vkCreateDescriptorSetLayout (") + what + ")").c_str());
    return layout;
}

DescriptorArena::DescriptorArena(Context& context, std::uint32_t max_sets) : context_(context), max_sets_(max_sets) {
    const VkDescriptorPoolSize sizes[] = {
        {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, max_sets * 8},
        {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, max_sets * 2},
        {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, max_sets * 4},
        {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, max_sets * 2},
        {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, max_sets * 4},
    };
    VkDescriptorPoolCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    info.maxSets = max_sets;
    info.poolSizeCount = static_cast<std::uint32_t>(std::size(sizes));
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
    const VkResult result = context_.vk().vkAllocateDescriptorSets(context_.device(), &info, &set);
    if (result == VK_ERROR_OUT_OF_POOL_MEMORY || result == VK_ERROR_FRAGMENTED_POOL) {
        throw Error("descriptor arena exhausted: more than " + std::to_string(max_sets_) +
                    " sets allocated since its last reset()");
    }
    vk_check(result, "vkAllocateDescriptorSets");
    return set;
}

void DescriptorArena::reset() {
    vk_check(context_.vk().vkResetDescriptorPool(context_.device(), pool_, 0), "vkResetDescriptorPool");
}

DescriptorWriter& DescriptorWriter::buffer(std::uint32_t binding, VkBuffer buffer, VkDeviceSize offset, VkDeviceSize range,
                                           VkDescriptorType type) {
    entries_.push_back({binding, type, {buffer, offset, range}, {}, VK_NULL_HANDLE});
    return *this;
}

DescriptorWriter& DescriptorWriter::sampled_image(std::uint32_t binding, VkSampler sampler, VkImageView view,
                                                  VkImageLayout layout) {
    entries_.push_back({binding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, {}, {sampler, view, layout}, VK_NULL_HANDLE});
    return *this;
}

DescriptorWriter& DescriptorWriter::storage_image(std::uint32_t binding, VkImageView view) {
    entries_.push_back({binding, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, {}, {VK_NULL_HANDLE, view, VK_IMAGE_LAYOUT_GENERAL}, VK_NULL_HANDLE});
    return *this;
}

DescriptorWriter& DescriptorWriter::texel_buffer(std::uint32_t binding, VkBufferView view, VkDescriptorType type) {
    entries_.push_back({binding, type, {}, {}, view});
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
        const bool is_texel_buffer = e.type == VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER || e.type == VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER;
        if (is_image) write.pImageInfo = &e.image;
        else if (is_texel_buffer) write.pTexelBufferView = &e.texel_view;
        else write.pBufferInfo = &e.buffer;
        writes.push_back(write);
    }
    context.vk().vkUpdateDescriptorSets(context.device(), static_cast<std::uint32_t>(writes.size()), writes.data(), 0, nullptr);
}

}  // namespace a4d
