#include "attention4d/engine/texel_buffer_view.hpp"

#include <string>
#include <utility>

#include "attention4d/core/error.hpp"
#include "attention4d/engine/buffer.hpp"
#include "attention4d/engine/context.hpp"
#include "attention4d/engine/error.hpp"

namespace a4d {

TexelBufferView::TexelBufferView(Context& context, const Buffer& buffer, VkFormat format, VkDeviceSize texel_bytes)
    : context_(&context) {
    const VkDeviceSize texels = buffer.size() / texel_bytes;
    if (texels > context.properties().limits.maxTexelBufferElements) {
        throw Error("a texel buffer of " + std::to_string(texels) + " texels is more than " + context.properties().deviceName +
                    " allows (maxTexelBufferElements " + std::to_string(context.properties().limits.maxTexelBufferElements) + ")");
    }
    VkBufferViewCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
    info.buffer = buffer.handle();
    info.format = format;
    info.offset = 0;
    info.range = texels * texel_bytes;
    vk_check(context.vk().vkCreateBufferView(context.device(), &info, nullptr, &view_), "vkCreateBufferView");
}

TexelBufferView::~TexelBufferView() { release(); }

TexelBufferView::TexelBufferView(TexelBufferView&& other) noexcept
    : context_(other.context_), view_(std::exchange(other.view_, VK_NULL_HANDLE)) {}

TexelBufferView& TexelBufferView::operator=(TexelBufferView&& other) noexcept {
    if (this != &other) {
        release();
        context_ = other.context_;
        view_ = std::exchange(other.view_, VK_NULL_HANDLE);
    }
    return *this;
}

void TexelBufferView::release() {
    if (view_ != VK_NULL_HANDLE) context_->vk().vkDestroyBufferView(context_->device(), view_, nullptr);
    view_ = VK_NULL_HANDLE;
}

}  // namespace a4d
