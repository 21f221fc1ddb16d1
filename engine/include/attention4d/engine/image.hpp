// A 2D VkImage with its memory and a view of all its mip levels. Move-only; destroys itself.
#pragma once

#include <cstdint>

#include <vulkan/vulkan_core.h>

#include "attention4d/engine/memory_allocator.hpp"

namespace a4d {

class Context;

struct ImageDesc {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkImageUsageFlags usage = 0;
    std::uint32_t mip_levels = 1;
};

class Image {
public:
    Image() = default;
    Image(Context& context, const ImageDesc& desc);
    ~Image();
    Image(Image&& other) noexcept;
    Image& operator=(Image&& other) noexcept;
    Image(const Image&) = delete;
    Image& operator=(const Image&) = delete;

    VkImage handle() const { return image_; }
    VkImageView view() const { return view_; }
    const ImageDesc& desc() const { return desc_; }
    VkImageAspectFlags aspect() const;
    bool valid() const { return image_ != VK_NULL_HANDLE; }

private:
    void release();
    Context* context_ = nullptr;
    ImageDesc desc_{};
    VkImage image_ = VK_NULL_HANDLE;
    VkImageView view_ = VK_NULL_HANDLE;
    Allocation allocation_{};
};

// Number of mip levels of a full chain down to 1×1.
std::uint32_t full_mip_chain(std::uint32_t width, std::uint32_t height);
// Bytes per texel of the formats the engine uses (throws for others).
std::uint32_t format_texel_size(VkFormat format);
bool is_depth_format(VkFormat format);

}  // namespace a4d
