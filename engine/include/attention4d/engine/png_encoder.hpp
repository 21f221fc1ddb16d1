// PNG encoding of 8-bit RGBA images on zlib: what attention outputs and baked GLBs store their
// pictures in. stb's encoder (the previous one) runs its own deflate and tries every row filter;
// on the demo map's pages it took ~1.7 s of a 3 s recording's processing. zlib at a fast level
// with the "up" filter on every row writes the same pixels several times faster, and a large
// image (a map's floor page is 12 M texels) is deflated in stripes over the cores.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace a4d {

// What becomes of an image whose every texel is opaque: kept RGBA (what a reader of packed ids
// expects), or stored as RGB — a quarter fewer bytes to deflate, for textures.
enum class OpaqueAlpha { keep, drop };

// PNG bytes of a width × height RGBA image (rows top to bottom, `rgba` width·height·4 bytes).
// Throws a4d::Error when the image is empty.
std::vector<std::uint8_t> encode_png_rgba(const std::uint8_t* rgba, std::uint32_t width, std::uint32_t height,
                                          OpaqueAlpha opaque_alpha = OpaqueAlpha::keep);

// encode_png_rgba() written to `path`; throws a4d::Error naming the file when it cannot be written.
void write_png_rgba(const std::string& path, const std::uint8_t* rgba, std::uint32_t width, std::uint32_t height);

}  // namespace a4d
