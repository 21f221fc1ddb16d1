#include "attention4d/engine/image_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <filesystem>
#include <vector>


#include "attention4d/core/error.hpp"
#include "attention4d/engine/png_encoder.hpp"
#include "id_pass.h"

namespace a4d {

namespace {

void write_rgba(const std::vector<std::uint8_t>& rgba, std::uint32_t width, std::uint32_t height, const std::string& path) {
    write_png_rgba(path, rgba.data(), width, height);
}

}  // namespace

// A well-spread colour per id (integer hash), so neighbouring ids look different.
void id_colour(std::uint32_t id, std::uint8_t* out) {
    if (id == gpu::kNoId) {
        out[0] = out[1] = out[2] = 0;
        out[3] = 255;
        return;
    }
    std::uint32_t h = id * 2654435761u;
    h ^= h >> 15;
    h *= 2246822519u;
    h ^= h >> 13;
    out[0] = static_cast<std::uint8_t>(64 + (h & 0xFF) % 192);
    out[1] = static_cast<std::uint8_t>(64 + ((h >> 8) & 0xFF) % 192);
    out[2] = static_cast<std::uint8_t>(64 + ((h >> 16) & 0xFF) % 192);
    out[3] = 255;
}

void write_colour_png(const IdPatch& patch, const std::string& path) {
    if (patch.colour.empty()) throw Error(path + ": no colour was read back to write");
    std::vector<std::uint8_t> rgba(patch.colour.size() * 4);
    std::memcpy(rgba.data(), patch.colour.data(), rgba.size());
    write_rgba(rgba, patch.rect.width, patch.rect.height, path);
}

void write_id_png(const IdPatch& patch, IdChannel channel, const std::string& path) {
    const auto& ids = channel == IdChannel::texel ? patch.texel : channel == IdChannel::object ? patch.object : patch.primitive;
    std::vector<std::uint8_t> rgba(ids.size() * 4);
    for (std::size_t i = 0; i < ids.size(); ++i) id_colour(ids[i], &rgba[i * 4]);
    write_rgba(rgba, patch.rect.width, patch.rect.height, path);
}

const std::uint8_t* category_colour(std::uint8_t category) {
    static const std::uint8_t palette[8][3] = {{0, 0, 0},     {90, 160, 90},  {230, 150, 40}, {220, 60, 160},
                                               {60, 140, 230}, {240, 230, 70}, {150, 90, 200}, {200, 200, 200}};
    return palette[category % 8];
}

void write_category_png(const IdPatch& patch, const std::string& path) {
    std::vector<std::uint8_t> rgba(patch.category.size() * 4);
    for (std::size_t i = 0; i < patch.category.size(); ++i) {
        const auto* c = category_colour(patch.category[i]);
        rgba[i * 4] = c[0];
        rgba[i * 4 + 1] = c[1];
        rgba[i * 4 + 2] = c[2];
        rgba[i * 4 + 3] = 255;
    }
    write_rgba(rgba, patch.rect.width, patch.rect.height, path);
}

void write_depth_png(const IdPatch& patch, const std::string& path) {
    double lo = INFINITY, hi = 0;
    for (double z : patch.depth_z) {
        if (!std::isfinite(z)) continue;
        lo = std::min(lo, z);
        hi = std::max(hi, z);
    }
    std::vector<std::uint8_t> rgba(patch.depth_z.size() * 4, 0);
    for (std::size_t i = 0; i < patch.depth_z.size(); ++i) {
        const double z = patch.depth_z[i];
        std::uint8_t grey = 0;
        if (std::isfinite(z)) {
            // Inverse depth spreads near detail; 255 at the nearest, 32 at the farthest.
            const double t = hi > lo ? (1.0 / z - 1.0 / hi) / (1.0 / lo - 1.0 / hi) : 1.0;
            grey = static_cast<std::uint8_t>(32 + 223 * std::clamp(t, 0.0, 1.0));
        }
        rgba[i * 4] = rgba[i * 4 + 1] = rgba[i * 4 + 2] = grey;
        rgba[i * 4 + 3] = 255;
    }
    write_rgba(rgba, patch.rect.width, patch.rect.height, path);
}

void write_id_pictures(const IdPatch& patch, const std::string& directory, const std::string& prefix) {
    std::error_code error;
    std::filesystem::create_directories(directory, error);
    if (error) throw Error(directory + ": cannot create the output folder (" + error.message() + ")");
    const std::string base = (std::filesystem::path(directory) / prefix).string();
    if (!patch.colour.empty()) write_colour_png(patch, base + "colour.png");
    write_id_png(patch, IdChannel::texel, base + "texel_id.png");
    write_id_png(patch, IdChannel::object, base + "object_id.png");
    write_id_png(patch, IdChannel::primitive, base + "primitive_id.png");
    write_category_png(patch, base + "category.png");
    write_depth_png(patch, base + "depth.png");
}

}  // namespace a4d
