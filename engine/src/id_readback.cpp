#include "attention4d/engine/id_readback.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "attention4d/engine/barriers.hpp"
#include "attention4d/core/camera.hpp"
#include "attention4d/engine/context.hpp"
#include "attention4d/core/error.hpp"
#include "attention4d/engine/id_targets.hpp"
#include "id_pass.h"

namespace a4d {

namespace {
constexpr int kTexel = 0, kObject = 1, kPrimitive = 2, kCategory = 3, kDepth = 4, kColour = 5;
constexpr std::uint32_t kTexelSize[6] = {4, 4, 4, 1, 4, 4};
}  // namespace

IdReadback::IdReadback(Context& context) : context_(context) {}

void IdReadback::record(VkCommandBuffer cmd, const IdTargets& targets, std::span<const PixelRect> rects, bool with_colour) {
    if (with_colour && !targets.colour_written) {
        throw Error("IdReadback: colour requested but the last pass did not write it (RenderView::colour was off)");
    }
    with_colour_ = with_colour;
    regions_.clear();
    VkDeviceSize total = 0;
    for (const PixelRect& rect : rects) {
        Region region{};
        region.requested = rect;
        const std::int64_t x0 = std::max<std::int64_t>(0, rect.x), y0 = std::max<std::int64_t>(0, rect.y);
        const std::int64_t x1 = std::min<std::int64_t>(targets.width(), std::int64_t(rect.x) + rect.width);
        const std::int64_t y1 = std::min<std::int64_t>(targets.height(), std::int64_t(rect.y) + rect.height);
        if (x1 > x0 && y1 > y0) {
            region.clipped = {static_cast<std::int32_t>(x0), static_cast<std::int32_t>(y0), static_cast<std::uint32_t>(x1 - x0),
                              static_cast<std::uint32_t>(y1 - y0)};
        }
        const VkDeviceSize pixels = VkDeviceSize(region.clipped.width) * region.clipped.height;
        for (int t = 0; t < 6; ++t) {
            region.offset[t] = total;
            if (t == kColour && !with_colour) continue;
            total += (pixels * kTexelSize[t] + 15) / 16 * 16;  // keep every copy 16-byte aligned
        }
        regions_.push_back(region);
    }
    if (!staging_.valid() || staging_.size() < total) {
        staging_ = Buffer(context_, std::max<VkDeviceSize>(total, 4096), VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::readback);
    }

    const Image* images[6] = {&targets.texel, &targets.object, &targets.primitive, &targets.category, &targets.depth,
                              with_colour ? &targets.colour : nullptr};
    const auto& vk = context_.vk();
    for (int t = 0; t < 6; ++t) {
        if (!images[t]) continue;
        std::vector<VkBufferImageCopy> copies;
        for (const Region& region : regions_) {
            if (region.clipped.width == 0) continue;
            VkBufferImageCopy copy{};
            copy.bufferOffset = region.offset[t];
            copy.imageSubresource = {images[t]->aspect(), 0, 0, 1};
            copy.imageOffset = {region.clipped.x, region.clipped.y, 0};
            copy.imageExtent = {region.clipped.width, region.clipped.height, 1};
            copies.push_back(copy);
        }
        if (copies.empty()) continue;
        vk.vkCmdCopyImageToBuffer(cmd, images[t]->handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, staging_.handle(),
                                  static_cast<std::uint32_t>(copies.size()), copies.data());
    }
    memory_barrier(context_, cmd, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
}

std::vector<IdPatch> IdReadback::results(double near) const {
    staging_.invalidate();
    const auto* bytes = static_cast<const std::uint8_t*>(staging_.mapped());
    std::vector<IdPatch> patches;
    patches.reserve(regions_.size());
    for (const Region& region : regions_) {
        IdPatch patch;
        patch.rect = region.requested;
        const std::size_t n = std::size_t(region.requested.width) * region.requested.height;
        patch.texel.assign(n, gpu::kNoId);
        patch.object.assign(n, gpu::kNoId);
        patch.primitive.assign(n, gpu::kNoId);
        patch.category.assign(n, 0);
        patch.depth_z.assign(n, INFINITY);
        if (with_colour_) patch.colour.assign(n, 0);
        const PixelRect& c = region.clipped;
        for (std::uint32_t row = 0; row < c.height; ++row) {
            for (std::uint32_t column = 0; column < c.width; ++column) {
                const std::size_t source = std::size_t(row) * c.width + column;
                const std::size_t target = patch.index(static_cast<std::uint32_t>(c.x - region.requested.x) + column,
                                                       static_cast<std::uint32_t>(c.y - region.requested.y) + row);
                std::memcpy(&patch.texel[target], bytes + region.offset[kTexel] + source * 4, 4);
                std::memcpy(&patch.object[target], bytes + region.offset[kObject] + source * 4, 4);
                std::memcpy(&patch.primitive[target], bytes + region.offset[kPrimitive] + source * 4, 4);
                patch.category[target] = bytes[region.offset[kCategory] + source];
                float depth = 0;
                std::memcpy(&depth, bytes + region.offset[kDepth] + source * 4, 4);
                patch.depth_z[target] = depth_to_z(depth, near);
                if (with_colour_) std::memcpy(&patch.colour[target], bytes + region.offset[kColour] + source * 4, 4);
            }
        }
        patches.push_back(std::move(patch));
    }
    return patches;
}

}  // namespace a4d
