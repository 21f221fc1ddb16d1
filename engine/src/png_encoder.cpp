#include "attention4d/engine/png_encoder.hpp"

#include <algorithm>
#include <array>
#include <fstream>

#include <zlib.h>

#include "attention4d/core/error.hpp"
#include "attention4d/core/parallel_for.hpp"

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

// Level 1. On a 4096² baked floor page (opaque, "up"-filtered rows; one thread): RGBA at level 3
// 16.9 MB in 1.21 s, RGB at level 3 14.3 MB in 0.98 s, RGB at level 1 16.3 MB in 0.53 s.
constexpr int kLevel = 1;

// Raw deflate of one stripe of rows; all but the last end on a byte boundary with BFINAL clear
// (Z_SYNC_FLUSH), so the stripes' streams joined end to end are one deflate stream.
std::vector<std::uint8_t> deflate_stripe(const std::uint8_t* data, std::size_t size, bool last, std::uint32_t width, std::uint32_t height) {
    z_stream z{};
    const auto fail = [&] {
        return Error("PNG encoding: zlib could not compress a " + std::to_string(width) + "x" + std::to_string(height) + " image");
    };
    if (deflateInit2(&z, kLevel, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) throw fail();
    std::vector<std::uint8_t> out(deflateBound(&z, static_cast<uLong>(size)) + 16);
    z.next_in = const_cast<Bytef*>(data);
    z.avail_in = static_cast<uInt>(size);
    z.next_out = out.data();
    z.avail_out = static_cast<uInt>(out.size());
    const int status = deflate(&z, last ? Z_FINISH : Z_SYNC_FLUSH);
    const bool done = last ? status == Z_STREAM_END : status == Z_OK && z.avail_in == 0;
    out.resize(out.size() - z.avail_out);
    deflateEnd(&z);
    if (!done) throw fail();
    return out;
}

// The zlib stream of the filtered rows (RFC 1950: header, deflate data, Adler-32). A large image
// is deflated in stripes of rows over the cores, as pigz does: each stripe starts without the
// history before it, which costs a few hundred bytes a stripe.
std::vector<std::uint8_t> zlib_stream(const std::vector<std::uint8_t>& filtered, std::size_t row_bytes, std::uint32_t width,
                                      std::uint32_t height) {
    constexpr std::size_t kStripeBytes = std::size_t(1) << 22;
    const std::size_t rows_per_stripe = std::max<std::size_t>(1, kStripeBytes / row_bytes);
    const std::size_t stripes = (height + rows_per_stripe - 1) / rows_per_stripe;
    const std::size_t stripe_bytes = rows_per_stripe * row_bytes;
    const auto size_of = [&](std::size_t i) { return std::min(filtered.size() - i * stripe_bytes, stripe_bytes); };
    std::vector<std::vector<std::uint8_t>> deflated(stripes);
    std::vector<uLong> adler(stripes);
    parallel_for(stripes, [&](std::size_t i) {
        const std::uint8_t* begin = filtered.data() + i * stripe_bytes;
        deflated[i] = deflate_stripe(begin, size_of(i), i + 1 == stripes, width, height);
        adler[i] = adler32(adler32(0, nullptr, 0), begin, static_cast<uInt>(size_of(i)));
    });
    uLong checksum = adler32(0, nullptr, 0);
    for (std::size_t i = 0; i < stripes; ++i) checksum = adler32_combine(checksum, adler[i], static_cast<z_off_t>(size_of(i)));
    std::vector<std::uint8_t> out = {0x78, 0x5E};  // deflate, 32 KiB window, "default" level class; (0x785E % 31 == 0)
    for (const std::vector<std::uint8_t>& d : deflated) out.insert(out.end(), d.begin(), d.end());
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(checksum >> shift));
    return out;
}

}  // namespace

std::vector<std::uint8_t> encode_png_rgba(const std::uint8_t* rgba, std::uint32_t width, std::uint32_t height, OpaqueAlpha opaque_alpha) {
    if (!rgba || width == 0 || height == 0) throw Error("PNG encoding: the image is empty");
    const std::size_t texels = std::size_t(width) * height;
    bool opaque = opaque_alpha == OpaqueAlpha::drop;
    for (std::size_t i = 0; i < texels && opaque; ++i) opaque = rgba[4 * i + 3] == 255;
    const std::size_t channels = opaque ? 3 : 4, row = std::size_t(width) * channels;
    // Filtered rows, each led by its filter byte: "up" (2), the difference to the row above —
    // textures and heatmaps are smooth down their columns; the first row is unfiltered.
    std::vector<std::uint8_t> filtered((row + 1) * height);
    for (std::size_t y = 0; y < height; ++y) {
        std::uint8_t* out = filtered.data() + (row + 1) * y;
        const std::uint8_t* line = rgba + std::size_t(width) * 4 * y;
        const std::uint8_t* above = y == 0 ? nullptr : line - std::size_t(width) * 4;
        out[0] = y == 0 ? 0 : 2;
        for (std::size_t x = 0; x < width; ++x)
            for (std::size_t c = 0; c < channels; ++c)
                out[1 + x * channels + c] = static_cast<std::uint8_t>(line[4 * x + c] - (above ? above[4 * x + c] : 0));
    }
    const std::vector<std::uint8_t> packed = zlib_stream(filtered, row + 1, width, height);
    std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    png.reserve(packed.size() + 64);
    std::array<std::uint8_t, 13> header{};
    for (int i = 0; i < 4; ++i) {
        header[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(width >> (24 - 8 * i));
        header[static_cast<std::size_t>(4 + i)] = static_cast<std::uint8_t>(height >> (24 - 8 * i));
    }
    header[8] = 8;   // bits per channel
    header[9] = opaque ? 2 : 6;  // colour type: RGB or RGBA
    put_chunk(png, "IHDR", header.data(), header.size());  // compression, filter method, interlace: 0
    put_chunk(png, "IDAT", packed.data(), packed.size());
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
