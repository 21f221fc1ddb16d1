// Staging uploads into device-local buffers and images.
#pragma once

#include <cstddef>
#include <cstdint>

#include <vulkan/vulkan_core.h>

#include "attention4d/engine/buffer.hpp"
#include "attention4d/engine/image.hpp"

namespace a4d {

class CommandRunner;

// A device-local buffer holding `bytes` bytes copied from `data` (through a staging buffer).
Buffer create_device_buffer(CommandRunner& runner, const void* data, std::size_t bytes, VkBufferUsageFlags usage);

// Base-colour textures hold sRGB-encoded values (glTF's baseColorTexture). Sampled through an sRGB
// format, every filter (bilinear, the mip blits, trilinear) averages light, not code values: an
// edge filtered in code values lies on its dark side in light, so a tag looks bigger than it is.
inline constexpr VkFormat kBaseColourTextureFormat = VK_FORMAT_R8G8B8A8_SRGB;

// A sampled RGBA8 base-colour texture with a full mip chain built on the GPU (linear blits), left
// in SHADER_READ_ONLY_OPTIMAL. Mipmaps matter: key frames rendered from afar must not alias, or NID
// sees noise the real camera never does.
Image create_texture_rgba8(CommandRunner& runner, const std::uint8_t* rgba, std::uint32_t width, std::uint32_t height,
                           bool generate_mips = true);

}  // namespace a4d
