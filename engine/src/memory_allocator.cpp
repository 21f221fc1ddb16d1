#include "attention4d/engine/memory_allocator.hpp"

#include <string>

#include "attention4d/engine/context.hpp"
#include "attention4d/engine/error.hpp"
#include "attention4d/core/fault_injection.hpp"

namespace a4d {

namespace {
VkDeviceSize align_up(VkDeviceSize value, VkDeviceSize alignment) {
    return alignment <= 1 ? value : (value + alignment - 1) / alignment * alignment;
}
}  // namespace

MemoryAllocator::MemoryAllocator(Context& context, VkDeviceSize block_size)
    : context_(context), block_size_(block_size) {}

MemoryAllocator::~MemoryAllocator() {
    for (auto& block : blocks_) {
        if (block && block->memory) context_.vk().vkFreeMemory(context_.device(), block->memory, nullptr);
    }
}

std::uint32_t MemoryAllocator::choose_memory_type(std::uint32_t type_bits, MemoryUsage usage) const {
    const auto& props = context_.memory_properties();
    VkMemoryPropertyFlags required = 0;
    VkMemoryPropertyFlags preferred = 0;
    switch (usage) {
    case MemoryUsage::device_local: preferred = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT; break;
    case MemoryUsage::upload:
        required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
        preferred = VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
        break;
    case MemoryUsage::readback:
        required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
        preferred = VK_MEMORY_PROPERTY_HOST_CACHED_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
        break;
    }
    int best = -1;
    int best_score = -1;
    for (std::uint32_t i = 0; i < props.memoryTypeCount; ++i) {
        if (!(type_bits & (1u << i))) continue;
        const auto flags = props.memoryTypes[i].propertyFlags;
        if ((flags & required) != required) continue;
        int score = __builtin_popcount(flags & preferred) * 2;
        // Upload memory that is also device-local (ReBAR, UMA) is best for per-frame data.
        if (usage != MemoryUsage::device_local && (flags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)) score += 1;
        if (score > best_score) {
            best_score = score;
            best = static_cast<int>(i);
        }
    }
    if (best < 0) throw Error("no Vulkan memory type fits the request (type bits " + std::to_string(type_bits) + ")");
    return static_cast<std::uint32_t>(best);
}

bool MemoryAllocator::is_host_visible(std::uint32_t memory_type) const {
    return context_.memory_properties().memoryTypes[memory_type].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
}

VkDeviceMemory MemoryAllocator::allocate_memory(VkDeviceSize size, std::uint32_t memory_type, void** mapped) {
    VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    info.allocationSize = size;
    info.memoryTypeIndex = memory_type;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    const std::string what = "vkAllocateMemory (" + std::to_string(size) + " bytes)";
    if (fault_injection::fail_now(fault_injection::Site::device_allocation)) {
        throw VulkanError(VK_ERROR_OUT_OF_DEVICE_MEMORY, what + fault_injection::kInjectedNote);
    }
    vk_check(context_.vk().vkAllocateMemory(context_.device(), &info, nullptr, &memory), what.c_str());
    *mapped = nullptr;
    if (is_host_visible(memory_type)) {
        const VkResult result = context_.vk().vkMapMemory(context_.device(), memory, 0, VK_WHOLE_SIZE, 0, mapped);
        if (result != VK_SUCCESS) {
            context_.vk().vkFreeMemory(context_.device(), memory, nullptr);
            throw VulkanError(result, "vkMapMemory");
        }
    }
    return memory;
}

Allocation MemoryAllocator::allocate(const VkMemoryRequirements& requirements, MemoryUsage usage, bool linear,
                                     bool dedicated) {
    const std::uint32_t memory_type = choose_memory_type(requirements.memoryTypeBits, usage);
    const bool coherent =
        context_.memory_properties().memoryTypes[memory_type].propertyFlags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    std::lock_guard lock(mutex_);

    if (dedicated || !linear || requirements.size > block_size_ / 4) {
        Allocation a;
        a.memory = allocate_memory(requirements.size, memory_type, &a.mapped);
        a.size = requirements.size;
        a.memory_type = memory_type;
        a.coherent = coherent;
        ++stats_.dedicated_count;
        stats_.dedicated_bytes += a.size;
        ++stats_.live_allocations;
        return a;
    }

    auto try_block = [&](std::size_t index, Allocation& out) -> bool {
        Block& block = *blocks_[index];
        for (auto it = block.free_ranges.begin(); it != block.free_ranges.end(); ++it) {
            const VkDeviceSize start = align_up(it->first, requirements.alignment);
            const VkDeviceSize end = it->first + it->second;
            if (start + requirements.size > end) continue;
            const VkDeviceSize range_offset = it->first;
            block.free_ranges.erase(it);
            if (start > range_offset) block.free_ranges[range_offset] = start - range_offset;
            if (start + requirements.size < end) block.free_ranges[start + requirements.size] = end - start - requirements.size;
            out.memory = block.memory;
            out.offset = start;
            out.size = requirements.size;
            out.mapped = block.mapped ? block.mapped + start : nullptr;
            out.memory_type = memory_type;
            out.block = static_cast<std::int32_t>(index);
            out.coherent = coherent;
            ++block.live;
            ++stats_.live_allocations;
            return true;
        }
        return false;
    };

    Allocation a;
    for (std::size_t i = 0; i < blocks_.size(); ++i) {
        if (blocks_[i] && blocks_[i]->memory_type == memory_type && blocks_[i]->linear == linear && try_block(i, a)) {
            return a;
        }
    }
    auto block = std::make_unique<Block>();
    void* mapped = nullptr;
    block->memory = allocate_memory(block_size_, memory_type, &mapped);
    block->mapped = static_cast<char*>(mapped);
    block->size = block_size_;
    block->memory_type = memory_type;
    block->linear = linear;
    block->free_ranges[0] = block_size_;
    blocks_.push_back(std::move(block));
    ++stats_.block_count;
    stats_.block_bytes += block_size_;
    if (!try_block(blocks_.size() - 1, a)) throw Error("memory allocator: a fresh block could not hold the request");
    return a;
}

void MemoryAllocator::free(const Allocation& allocation) {
    if (!allocation.memory) return;
    std::lock_guard lock(mutex_);
    --stats_.live_allocations;
    if (allocation.block < 0) {
        context_.vk().vkFreeMemory(context_.device(), allocation.memory, nullptr);
        --stats_.dedicated_count;
        stats_.dedicated_bytes -= allocation.size;
        return;
    }
    Block& block = *blocks_[static_cast<std::size_t>(allocation.block)];
    VkDeviceSize offset = allocation.offset;
    VkDeviceSize size = allocation.size;
    // Merge with the free neighbours on both sides, so the block does not fragment over time.
    auto next = block.free_ranges.lower_bound(offset);
    if (next != block.free_ranges.end() && next->first == offset + size) {
        size += next->second;
        next = block.free_ranges.erase(next);
    }
    if (next != block.free_ranges.begin()) {
        auto previous = std::prev(next);
        if (previous->first + previous->second == offset) {
            offset = previous->first;
            size += previous->second;
            block.free_ranges.erase(previous);
        }
    }
    block.free_ranges[offset] = size;
    --block.live;
    // Blocks are kept when empty: the next frame usually needs the same memory again.
}

namespace {
// Whole-memory ranges avoid rounding each end to nonCoherentAtomSize inside a shared block.
VkMappedMemoryRange whole_memory(const Allocation& allocation) {
    VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE};
    range.memory = allocation.memory;
    range.offset = 0;
    range.size = VK_WHOLE_SIZE;
    return range;
}
}  // namespace

void MemoryAllocator::invalidate(const Allocation& allocation) const {
    if (allocation.coherent || !allocation.mapped) return;
    const VkMappedMemoryRange range = whole_memory(allocation);
    vk_check(context_.vk().vkInvalidateMappedMemoryRanges(context_.device(), 1, &range), "vkInvalidateMappedMemoryRanges");
}

void MemoryAllocator::flush(const Allocation& allocation) const {
    if (allocation.coherent || !allocation.mapped) return;
    const VkMappedMemoryRange range = whole_memory(allocation);
    vk_check(context_.vk().vkFlushMappedMemoryRanges(context_.device(), 1, &range), "vkFlushMappedMemoryRanges");
}

MemoryStatistics MemoryAllocator::statistics() const {
    std::lock_guard lock(mutex_);
    return stats_;
}

}  // namespace a4d
