#include "attention4d/engine/png_encoder.hpp"

#include <array>
#include <fstream>

#include <zlib.h>

#include "attention4d/core/error.hpp"

namespace a4d {

namespace {

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t value) {
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(value >> shift));
}

// A chunk: length, type, data, CRC of type and data (PNG spec §5.3).
void put_chunk(std::vector<std::uint8_t>& out, const char type[4], const std::uint8_t* data, std::size_t size) {
    put_u32(out, static_cast<std::uint32_t>(size));
    const std::size_t start = out.size();
    out.insert(out.end(), type, type + 4);
    if (size > 0) out.insert(out.end(), data, data + size);
    put_u32(out, static_cast<std::uint32_t>(crc32(0, out.data() + start, static_cast<uInt>(size + 4))));
}

}  // namespace

std::vector<std::uint8_t> encode_png_rgba(const std::uint8_t* rgba, std::uint32_t width, std::uint32_t height) {
    if (!rgba || width == 0 || height == 0) throw Error("PNG encoding: the image is empty");
    const std::size_t row = std::size_t(width) * 4;
    // Filtered rows, each led by its filter byte: "up" (2), the difference to the row above —
    // textures and heatmaps are smooth down their columns; the first row is unfiltered.
    std::vector<std::uint8_t> filtered((row + 1) * height);
    for (std::uint32_t y = 0; y < height; ++y) {
        std::uint8_t* out = filtered.data() + (row + 1) * y;
        const std::uint8_t* line = rgba + row * y;
        out[0] = y == 0 ? 0 : 2;
        if (y == 0) {
            std::copy(line, line + row, out + 1);
        } else {
            const std::uint8_t* above = line - row;
            for (std::size_t i = 0; i < row; ++i) out[1 + i] = static_cast<std::uint8_t>(line[i] - above[i]);
        }
    }
    uLongf packed_size = compressBound(static_cast<uLong>(filtered.size()));
    std::vector<std::uint8_t> packed(packed_size);
    // Level 3: within a few percent of level 9's size on these images at a fraction of the time.
    if (compress2(packed.data(), &packed_size, filtered.data(), static_cast<uLong>(filtered.size()), 3) != Z_OK) {
        throw Error("PNG encoding: zlib could not compress a " + std::to_string(width) + "x" + std::to_string(height) + " image");
    }
    std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    png.reserve(packed_size + 64);
    std::array<std::uint8_t, 13> header{};
    for (int i = 0; i < 4; ++i) {
        header[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(width >> (24 - 8 * i));
        header[static_cast<std::size_t>(4 + i)] = static_cast<std::uint8_t>(height >> (24 - 8 * i));
    }
    header[8] = 8;   // bits per channel
    header[9] = 6;   // colour type: RGBA
    put_chunk(png, "IHDR", header.data(), header.size());  // compression, filter method, interlace: 0
    put_chunk(png, "IDAT", packed.data(), packed_size);
    put_chunk(png, "IEND", nullptr, 0);
    return png;
}

void write_png_rgba(const std::string& path, const std::uint8_t* rgba, std::uint32_t width, std::uint32_t height) {
    const std::vector<std::uint8_t> png = encode_png_rgba(rgba, width, height);
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    out.close();
    if (!out) throw Error(path + ": could not write the PNG file");
}

}  // namespace a4d
