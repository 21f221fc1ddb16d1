#include "attention4d/engine/depth_to_z.hpp"

#include "attention4d/engine/barriers.hpp"
#include "attention4d/engine/buffer.hpp"
#include "attention4d/engine/context.hpp"
#include "attention4d/engine/error.hpp"
#include "attention4d/engine/id_targets.hpp"
#include "depth_to_z.h"
#include "depth_to_z_comp_spv.h"

namespace a4d {

DepthToZ::DepthToZ(Context& context, std::uint32_t group_size)
    : context_(context),
      group_size_(group_size),
      pipeline_(context, {depth_to_z_comp_spv,
                          {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER}, {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}},
                          sizeof(gpu::DepthToZPush),
                          {{0, group_size}, {1, group_size}}}) {
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = info.minFilter = VK_FILTER_NEAREST;
    info.addressModeU = info.addressModeV = info.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    vk_check(context.vk().vkCreateSampler(context.device(), &info, nullptr, &sampler_), "vkCreateSampler (depth)");
}

DepthToZ::~DepthToZ() { context_.vk().vkDestroySampler(context_.device(), sampler_, nullptr); }

void DepthToZ::record(VkCommandBuffer cmd, const IdTargets& targets, double near, const Buffer& out, DescriptorArena& arena) {
    const VkDeviceSize needed = VkDeviceSize(targets.width()) * targets.height() * sizeof(float);
    if (out.size() < needed) throw Error("DepthToZ: the output buffer holds fewer than width × height floats");
    const VkDescriptorSet set = arena.allocate(pipeline_.set_layout());
    DescriptorWriter(set)
        .sampled_image(0, sampler_, targets.depth.view(), VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL)
        .buffer(1, out.handle(), 0, needed)
        .update(context_);
    auto to_read = image_barrier({targets.depth.handle(), VK_IMAGE_ASPECT_DEPTH_BIT,
                                  VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                                  VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                                  VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL});
    pipeline_barrier(context_, cmd, &to_read, 1);
    const gpu::DepthToZPush push{targets.width(), targets.height(), static_cast<float>(near), 0};
    pipeline_.dispatch(cmd, set, &push, group_count(targets.width(), group_size_), group_count(targets.height(), group_size_));
    auto back = image_barrier({targets.depth.handle(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                               VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL,
                               VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                               VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL});
    pipeline_barrier(context_, cmd, &back, 1);
    memory_barrier(context_, cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                   VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_HOST_BIT,
                   VK_ACCESS_2_TRANSFER_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_HOST_READ_BIT);
}

}  // namespace a4d
