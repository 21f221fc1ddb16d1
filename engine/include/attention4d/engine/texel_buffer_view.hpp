// A VkBufferView: a buffer read in shaders as a texel buffer (samplerBuffer) of one format.
// Move-only; destroys itself (the buffer must outlive it).
#pragma once

#include <vulkan/vulkan_core.h>

namespace a4d {

class Buffer;
class Context;

class TexelBufferView {
public:
    TexelBufferView() = default;
    // The whole buffer; it needs VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT. Throws a4d::Error when
    // the buffer holds more texels than the device's maxTexelBufferElements.
    TexelBufferView(Context& context, const Buffer& buffer, VkFormat format, VkDeviceSize texel_bytes);
    ~TexelBufferView();
    TexelBufferView(TexelBufferView&& other) noexcept;
    TexelBufferView& operator=(TexelBufferView&& other) noexcept;
    TexelBufferView(const TexelBufferView&) = delete;
    TexelBufferView& operator=(const TexelBufferView&) = delete;

    VkBufferView handle() const { return view_; }
    bool valid() const { return view_ != VK_NULL_HANDLE; }

private:
    void release();
    Context* context_ = nullptr;
    VkBufferView view_ = VK_NULL_HANDLE;
};

}  // namespace a4d
