#include "attention4d/engine/barriers.hpp"

#include "attention4d/engine/context.hpp"

namespace a4d {

VkImageMemoryBarrier2 image_barrier(const ImageTransition& t) {
    VkImageMemoryBarrier2 barrier{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
    barrier.srcStageMask = t.src_stage;
    barrier.srcAccessMask = t.src_access;
    barrier.dstStageMask = t.dst_stage;
    barrier.dstAccessMask = t.dst_access;
    barrier.oldLayout = t.old_layout;
    barrier.newLayout = t.new_layout;
    barrier.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    barrier.image = t.image;
    barrier.subresourceRange = {t.aspect, t.base_mip, t.mip_count, 0, 1};
    return barrier;
}

void pipeline_barrier(const Context& context, VkCommandBuffer cmd, const VkImageMemoryBarrier2* images,
                      std::uint32_t image_count) {
    VkDependencyInfo dependency{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dependency.imageMemoryBarrierCount = image_count;
    dependency.pImageMemoryBarriers = images;
    context.vk().vkCmdPipelineBarrier2(cmd, &dependency);
}

void memory_barrier(const Context& context, VkCommandBuffer cmd, VkPipelineStageFlags2 src_stage,
                    VkAccessFlags2 src_access, VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access) {
    VkMemoryBarrier2 barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    barrier.srcStageMask = src_stage;
    barrier.srcAccessMask = src_access;
    barrier.dstStageMask = dst_stage;
    barrier.dstAccessMask = dst_access;
    VkDependencyInfo dependency{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dependency.memoryBarrierCount = 1;
    dependency.pMemoryBarriers = &barrier;
    context.vk().vkCmdPipelineBarrier2(cmd, &dependency);
}

}  // namespace a4d
