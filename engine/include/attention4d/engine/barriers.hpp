// synchronization2 barrier helpers: one call per transition, stages and accesses spelled out, so
// every hazard the engine handles is visible at the call site.
#pragma once

#include <cstdint>

#include <vulkan/vulkan_core.h>

namespace a4d {

class Context;

struct ImageTransition {
    VkImage image = VK_NULL_HANDLE;
    VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
    VkPipelineStageFlags2 src_stage = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 src_access = VK_ACCESS_2_NONE;
    VkImageLayout old_layout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkPipelineStageFlags2 dst_stage = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 dst_access = VK_ACCESS_2_NONE;
    VkImageLayout new_layout = VK_IMAGE_LAYOUT_UNDEFINED;
    std::uint32_t base_mip = 0;
    std::uint32_t mip_count = VK_REMAINING_MIP_LEVELS;
};

VkImageMemoryBarrier2 image_barrier(const ImageTransition& transition);

// Records the given image barriers in one vkCmdPipelineBarrier2.
void pipeline_barrier(const Context& context, VkCommandBuffer cmd, const VkImageMemoryBarrier2* images,
                      std::uint32_t image_count);

// A global memory barrier (buffers, or any memory) between two stages.
void memory_barrier(const Context& context, VkCommandBuffer cmd, VkPipelineStageFlags2 src_stage,
                    VkAccessFlags2 src_access, VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access);

}  // namespace a4d
