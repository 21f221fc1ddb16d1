// A VkBuffer with its memory. Move-only; destroys itself.
#pragma once

#include <cstddef>

#include <vulkan/vulkan_core.h>

#include "attention4d/engine/memory_allocator.hpp"

namespace a4d {

class Context;

class Buffer {
public:
    Buffer() = default;
    Buffer(Context& context, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUsage memory);
    ~Buffer();
    Buffer(Buffer&& other) noexcept;
    Buffer& operator=(Buffer&& other) noexcept;
    Buffer(const Buffer&) = delete;
    Buffer& operator=(const Buffer&) = delete;

    VkBuffer handle() const { return buffer_; }
    VkDeviceSize size() const { return size_; }
    // Host pointer for upload/readback buffers; null for device-local ones.
    void* mapped() const { return allocation_.mapped; }
    bool valid() const { return buffer_ != VK_NULL_HANDLE; }

    // Host writes through mapped() become visible to the device (no-op on coherent memory).
    void flush() const;
    // Device writes become visible through mapped() (no-op on coherent memory).
    void invalidate() const;

private:
    void release();
    Context* context_ = nullptr;
    VkBuffer buffer_ = VK_NULL_HANDLE;
    VkDeviceSize size_ = 0;
    Allocation allocation_{};
};

}  // namespace a4d
