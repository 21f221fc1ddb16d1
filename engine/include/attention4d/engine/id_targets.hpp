// The render targets of the ID pass, all of one size:
//   texel     R32_UINT   ID-texture texel (v * width + u of the model's page), 0xFFFFFFFF = nothing
//   object    R32_UINT   object instance id
//   primitive R32_UINT   triangle index within the model
//   category  R8_UINT    map / object / human / ..., 0 = nothing
//   depth     D32_SFLOAT reversed infinite depth near / z, 0 = nothing
//   colour    R8G8B8A8_SRGB albedo, shaded in linear light and stored sRGB-encoded as a camera's
//             video is (optional: key frames need it, gaze lookups do not)
// Between engine operations every target is in VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL (ready to be
// copied); an operation that samples one moves it to a read-only layout and back.
#pragma once

#include <cstdint>

#include "attention4d/engine/image.hpp"

namespace a4d {

class Context;

class IdTargets {
public:
    static constexpr VkFormat kIdFormat = VK_FORMAT_R32_UINT;
    static constexpr VkFormat kCategoryFormat = VK_FORMAT_R8_UINT;
    static constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
    static constexpr VkFormat kColourFormat = VK_FORMAT_R8G8B8A8_SRGB;

    IdTargets(Context& context, std::uint32_t width, std::uint32_t height, bool with_colour);

    std::uint32_t width() const { return width_; }
    std::uint32_t height() const { return height_; }
    bool has_colour() const { return colour.valid(); }

    Image texel, object, primitive, category, depth, colour;
    // Whether the last pass wrote the colour target (a pass may skip it: gaze lookups do).
    bool colour_written = false;

private:
    std::uint32_t width_, height_;
};

}  // namespace a4d
