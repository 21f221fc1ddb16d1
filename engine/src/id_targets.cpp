#include "attention4d/engine/id_targets.hpp"

#include "attention4d/core/error.hpp"

namespace a4d {

IdTargets::IdTargets(Context& context, std::uint32_t width, std::uint32_t height, bool with_colour)
    : width_(width), height_(height) {
    if (width == 0 || height == 0) throw Error("IdTargets: the size must not be zero");
    const VkImageUsageFlags colour_usage =
        VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
    texel = Image(context, {width, height, kIdFormat, colour_usage});
    object = Image(context, {width, height, kIdFormat, colour_usage});
    primitive = Image(context, {width, height, kIdFormat, colour_usage});
    category = Image(context, {width, height, kCategoryFormat, colour_usage});
    depth = Image(context, {width, height, kDepthFormat,
                            VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
                                VK_IMAGE_USAGE_SAMPLED_BIT});
    if (with_colour) colour = Image(context, {width, height, kColourFormat, colour_usage});
}

}  // namespace a4d
