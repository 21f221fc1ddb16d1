#include "attention4d/engine/buffer.hpp"

#include <utility>

#include "attention4d/engine/context.hpp"
#include "attention4d/engine/error.hpp"

namespace a4d {

Buffer::Buffer(Context& context, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUsage memory)
    : context_(&context), size_(size) {
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = size;
    info.usage = usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    vk_check(context.vk().vkCreateBuffer(context.device(), &info, nullptr, &buffer_), "vkCreateBuffer");
    VkMemoryRequirements requirements{};
    context.vk().vkGetBufferMemoryRequirements(context.device(), buffer_, &requirements);
    try {
        allocation_ = context.allocator().allocate(requirements, memory, /*linear=*/true);
        vk_check(context.vk().vkBindBufferMemory(context.device(), buffer_, allocation_.memory, allocation_.offset),
                 "vkBindBufferMemory");
    } catch (...) {
        release();
        throw;
    }
}

Buffer::~Buffer() { release(); }

Buffer::Buffer(Buffer&& other) noexcept { *this = std::move(other); }

Buffer& Buffer::operator=(Buffer&& other) noexcept {
    if (this != &other) {
        release();
        context_ = std::exchange(other.context_, nullptr);
        buffer_ = std::exchange(other.buffer_, VK_NULL_HANDLE);
        size_ = std::exchange(other.size_, 0);
        allocation_ = std::exchange(other.allocation_, Allocation{});
    }
    return *this;
}

void Buffer::release() {
    if (!context_) return;
    if (buffer_) context_->vk().vkDestroyBuffer(context_->device(), buffer_, nullptr);
    context_->allocator().free(allocation_);
    buffer_ = VK_NULL_HANDLE;
    allocation_ = {};
    context_ = nullptr;
}

void Buffer::flush() const {
    if (context_) context_->allocator().flush(allocation_);
}

void Buffer::invalidate() const {
    if (context_) context_->allocator().invalidate(allocation_);
}

}  // namespace a4d
