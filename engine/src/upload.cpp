#include "attention4d/engine/upload.hpp"

#include <algorithm>
#include <cstring>

#include "attention4d/engine/barriers.hpp"
#include "attention4d/engine/command_runner.hpp"
#include "attention4d/engine/context.hpp"
#include "attention4d/core/error.hpp"

namespace a4d {

namespace {
Buffer staging_copy(Context& context, const void* data, std::size_t bytes) {
    Buffer staging(context, std::max<std::size_t>(bytes, 4), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUsage::upload);
    std::memcpy(staging.mapped(), data, bytes);
    staging.flush();
    return staging;
}
}  // namespace

Buffer create_device_buffer(CommandRunner& runner, const void* data, std::size_t bytes, VkBufferUsageFlags usage) {
    Context& context = runner.context();
    const std::size_t size = std::max<std::size_t>(bytes, 4);  // zero-sized buffers are invalid
    Buffer buffer(context, size, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::device_local);
    if (bytes == 0) return buffer;
    Buffer staging = staging_copy(context, data, bytes);
    runner.run([&](VkCommandBuffer cmd) {
        VkBufferCopy region{0, 0, bytes};
        context.vk().vkCmdCopyBuffer(cmd, staging.handle(), buffer.handle(), 1, &region);
        // The submission's fence wait orders the copy before any later use on this queue.
    });
    return buffer;
}

Image create_texture_rgba8(CommandRunner& runner, const std::uint8_t* rgba, std::uint32_t width, std::uint32_t height,
                           bool generate_mips) {
    Context& context = runner.context();
    if (width == 0 || height == 0) throw Error("create_texture_rgba8: empty image");
    VkFormatProperties format_props{};
    context.vk().vkGetPhysicalDeviceFormatProperties(context.physical_device(), kBaseColourTextureFormat, &format_props);
    const bool can_blit = (format_props.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT) &&
                          (format_props.optimalTilingFeatures & VK_FORMAT_FEATURE_BLIT_SRC_BIT) &&
                          (format_props.optimalTilingFeatures & VK_FORMAT_FEATURE_BLIT_DST_BIT);
    const std::uint32_t mips = generate_mips && can_blit ? full_mip_chain(width, height) : 1;

    Image image(context, {width, height, kBaseColourTextureFormat,
                          VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                          mips});
    Buffer staging = staging_copy(context, rgba, std::size_t(width) * height * 4);
    const auto& vk = context.vk();
    runner.run([&](VkCommandBuffer cmd) {
        auto to_dst = image_barrier({image.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
                                     VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                                     VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL});
        pipeline_barrier(context, cmd, &to_dst, 1);
        VkBufferImageCopy copy{};
        copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        copy.imageExtent = {width, height, 1};
        vk.vkCmdCopyBufferToImage(cmd, staging.handle(), image.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);

        std::int32_t w = static_cast<std::int32_t>(width);
        std::int32_t h = static_cast<std::int32_t>(height);
        for (std::uint32_t level = 1; level < mips; ++level) {
            // Level-1 was just written (copy or blit): make it a blit source.
            auto to_src = image_barrier({image.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                                         VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                                         VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                                         VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, level - 1, 1});
            pipeline_barrier(context, cmd, &to_src, 1);
            const std::int32_t nw = std::max(1, w / 2);
            const std::int32_t nh = std::max(1, h / 2);
            VkImageBlit blit{};
            blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, level - 1, 0, 1};
            blit.srcOffsets[1] = {w, h, 1};
            blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, level, 0, 1};
            blit.dstOffsets[1] = {nw, nh, 1};
            vk.vkCmdBlitImage(cmd, image.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, image.handle(),
                              VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, VK_FILTER_LINEAR);
            w = nw;
            h = nh;
        }
        // Levels 0..mips-2 are TRANSFER_SRC, the last one TRANSFER_DST: both go to shader reads.
        VkImageMemoryBarrier2 to_read[2];
        std::uint32_t count = 0;
        if (mips > 1) {
            to_read[count++] = image_barrier({image.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_PIPELINE_STAGE_2_BLIT_BIT,
                                              VK_ACCESS_2_TRANSFER_READ_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                              VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                              VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                                              VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, 0, mips - 1});
        }
        to_read[count++] = image_barrier({image.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                                          VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                                          VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                          VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                                          VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, mips - 1, 1});
        pipeline_barrier(context, cmd, to_read, count);
    });
    return image;
}

}  // namespace a4d
