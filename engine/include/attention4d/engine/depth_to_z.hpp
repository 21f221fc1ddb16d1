// GPU conversion of the ID pass's reversed depth into a buffer of camera-frame z values (metres).
#pragma once

#include <cstdint>

#include <vulkan/vulkan_core.h>

#include "attention4d/engine/compute_pipeline.hpp"

namespace a4d {

class Context;
class Buffer;
class IdTargets;

class DepthToZ {
public:
    explicit DepthToZ(Context& context, std::uint32_t group_size = 8);
    ~DepthToZ();
    DepthToZ(const DepthToZ&) = delete;
    DepthToZ& operator=(const DepthToZ&) = delete;

    // Records the conversion of targets.depth into `out` (width * height floats, row-major),
    // after IdRenderer::record; `out` is ready for transfer and shader reads afterwards.
    void record(VkCommandBuffer cmd, const IdTargets& targets, double near, const Buffer& out, DescriptorArena& arena);

private:
    Context& context_;
    std::uint32_t group_size_;
    ComputePipeline pipeline_;
    VkSampler sampler_ = VK_NULL_HANDLE;
};

}  // namespace a4d
