#include "attention4d/engine/image.hpp"

#include <algorithm>
#include <bit>
#include <string>
#include <utility>

#include "attention4d/engine/context.hpp"
#include "attention4d/engine/error.hpp"

namespace a4d {

bool is_depth_format(VkFormat format) {
    return format == VK_FORMAT_D32_SFLOAT || format == VK_FORMAT_D16_UNORM || format == VK_FORMAT_D24_UNORM_S8_UINT ||
           format == VK_FORMAT_D32_SFLOAT_S8_UINT;
}

std::uint32_t format_texel_size(VkFormat format) {
    switch (format) {
    case VK_FORMAT_R8_UINT:
    case VK_FORMAT_R8_UNORM: return 1;
    case VK_FORMAT_R32_UINT:
    case VK_FORMAT_R32_SFLOAT:
    case VK_FORMAT_D32_SFLOAT:
    case VK_FORMAT_R8G8B8A8_UNORM:
    case VK_FORMAT_R8G8B8A8_SRGB: return 4;
    case VK_FORMAT_R32G32B32A32_SFLOAT: return 16;
    default: throw Error("format_texel_size: format " + std::to_string(format) + " is not used by the engine");
    }
}

std::uint32_t full_mip_chain(std::uint32_t width, std::uint32_t height) {
    return static_cast<std::uint32_t>(std::bit_width(std::max(width, height)));
}

Image::Image(Context& context, const ImageDesc& desc) : context_(&context), desc_(desc) {
    VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = desc.format;
    info.extent = {desc.width, desc.height, 1};
    info.mipLevels = desc.mip_levels;
    info.arrayLayers = 1;
    info.samples = VK_SAMPLE_COUNT_1_BIT;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = desc.usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    vk_check(context.vk().vkCreateImage(context.device(), &info, nullptr, &image_), "vkCreateImage");
    try {
        VkMemoryRequirements requirements{};
        context.vk().vkGetImageMemoryRequirements(context.device(), image_, &requirements);
        allocation_ = context.allocator().allocate(requirements, MemoryUsage::device_local, /*linear=*/false);
        vk_check(context.vk().vkBindImageMemory(context.device(), image_, allocation_.memory, allocation_.offset),
                 "vkBindImageMemory");
        VkImageViewCreateInfo view_info{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        view_info.image = image_;
        view_info.viewType = VK_IMAGE_VIEW_TYPE_2D;
        view_info.format = desc.format;
        view_info.subresourceRange = {aspect(), 0, desc.mip_levels, 0, 1};
        vk_check(context.vk().vkCreateImageView(context.device(), &view_info, nullptr, &view_), "vkCreateImageView");
    } catch (...) {
        release();
        throw;
    }
}

VkImageAspectFlags Image::aspect() const {
    return is_depth_format(desc_.format) ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
}

Image::~Image() { release(); }

Image::Image(Image&& other) noexcept { *this = std::move(other); }

Image& Image::operator=(Image&& other) noexcept {
    if (this != &other) {
        release();
        context_ = std::exchange(other.context_, nullptr);
        desc_ = other.desc_;
        image_ = std::exchange(other.image_, VK_NULL_HANDLE);
        view_ = std::exchange(other.view_, VK_NULL_HANDLE);
        allocation_ = std::exchange(other.allocation_, Allocation{});
    }
    return *this;
}

void Image::release() {
    if (!context_) return;
    if (view_) context_->vk().vkDestroyImageView(context_->device(), view_, nullptr);
    if (image_) context_->vk().vkDestroyImage(context_->device(), image_, nullptr);
    context_->allocator().free(allocation_);
    view_ = VK_NULL_HANDLE;
    image_ = VK_NULL_HANDLE;
    allocation_ = {};
    context_ = nullptr;
}

}  // namespace a4d
