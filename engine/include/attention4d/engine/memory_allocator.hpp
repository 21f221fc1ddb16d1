// A small device-memory allocator (Debian has no VMA package). Buffers are sub-allocated from
// blocks of one memory type, first fit with coalescing on free; images and large buffers get
// dedicated allocations, which is what drivers prefer for render targets and textures anyway.
// Host-visible memory stays mapped for its whole life.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include <vulkan/vulkan_core.h>

namespace a4d {

class Context;

enum class MemoryUsage {
    device_local,  // GPU-only: render targets, textures, vertex data
    upload,        // host writes, GPU reads: staging, per-frame uniforms/draw data
    readback,      // GPU writes, host reads: histograms, ID pixels (cached when the device offers it)
};

struct Allocation {
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize offset = 0;
    VkDeviceSize size = 0;
    void* mapped = nullptr;  // at `offset`; null for device-local memory
    std::uint32_t memory_type = 0;
    std::int32_t block = -1;  // -1: dedicated allocation
    bool coherent = true;
};

struct MemoryStatistics {
    std::uint64_t block_count = 0;
    std::uint64_t block_bytes = 0;
    std::uint64_t dedicated_count = 0;
    std::uint64_t dedicated_bytes = 0;
    std::uint64_t live_allocations = 0;
};

class MemoryAllocator {
public:
    explicit MemoryAllocator(Context& context, VkDeviceSize block_size = 32ull << 20);
    ~MemoryAllocator();
    MemoryAllocator(const MemoryAllocator&) = delete;
    MemoryAllocator& operator=(const MemoryAllocator&) = delete;

    // `linear`: a buffer (or linear image); optimal-tiling images are never placed next to
    // buffers, so bufferImageGranularity never matters.
    Allocation allocate(const VkMemoryRequirements& requirements, MemoryUsage usage, bool linear, bool dedicated = false);
    void free(const Allocation& allocation);

    // For memory that is not host-coherent: make GPU writes visible to the host before reading.
    void invalidate(const Allocation& allocation) const;
    void flush(const Allocation& allocation) const;

    MemoryStatistics statistics() const;

private:
    struct Block {
        VkDeviceMemory memory = VK_NULL_HANDLE;
        VkDeviceSize size = 0;
        std::uint32_t memory_type = 0;
        bool linear = true;
        char* mapped = nullptr;
        std::map<VkDeviceSize, VkDeviceSize> free_ranges;  // offset -> size
        std::uint64_t live = 0;
    };

    std::uint32_t choose_memory_type(std::uint32_t type_bits, MemoryUsage usage) const;
    VkDeviceMemory allocate_memory(VkDeviceSize size, std::uint32_t memory_type, void** mapped);
    bool is_host_visible(std::uint32_t memory_type) const;

    Context& context_;
    VkDeviceSize block_size_;
    mutable std::mutex mutex_;
    std::vector<std::unique_ptr<Block>> blocks_;
    MemoryStatistics stats_{};
};

}  // namespace a4d
