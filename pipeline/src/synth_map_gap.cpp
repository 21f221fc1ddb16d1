#include "attention4d/pipeline/synth_map_gap.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "attention4d/pipeline/synth_camera.hpp"

namespace a4d {

namespace {

std::uint64_t mix(std::uint64_t x) {  // splitmix64's finalizer
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

// A displacement that depends only on where the vertex is (to 0.01 mm) and the seed: the copies
// of a corner that a box's faces each have move as one.
Eigen::Vector3d displacement(const float position[3], std::uint32_t seed, double sigma) {
    std::uint64_t h = mix(seed);
    for (int c = 0; c < 3; ++c) h = mix(h ^ static_cast<std::uint64_t>(std::llround(position[c] * 1e5)));
    Eigen::Vector3d d;
    for (int c = 0; c < 3; ++c) {
        h = mix(h);
        const double u1 = (double(h >> 11) + 0.5) / 9007199254740992.0;
        h = mix(h);
        const double u2 = double(h >> 11) / 9007199254740992.0;
        d[c] = sigma * std::sqrt(-2 * std::log(u1)) * std::cos(2 * 3.14159265358979323846 * u2);  // Box–Muller
    }
    return d;
}

// An sRGB-encoded byte as the scan's camera would have recorded it: another gain per channel in
// linear light.
std::uint8_t regraded(std::uint8_t encoded, double gain) {
    return static_cast<std::uint8_t>(std::lround(255.0 * linear_to_srgb(gain * srgb_to_linear(encoded / 255.0))));
}

void regrade_texture(TextureImage& texture, const SynthMapGap& gap) {
    const int w = static_cast<int>(texture.width), h = static_cast<int>(texture.height);
    cv::Mat linear(h, w, CV_32FC3);
    for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u)
            for (int c = 0; c < 3; ++c)
                linear.at<cv::Vec3f>(v, u)[c] = static_cast<float>(srgb_to_linear(texture.rgba[(std::size_t(v) * w + u) * 4 + c] / 255.0));
    if (gap.texture_blur_texels > 0) {
        // Textures repeat: blur across their seams as they are drawn.
        const int pad = static_cast<int>(std::ceil(4 * gap.texture_blur_texels));
        cv::Mat wrapped, blurred;
        cv::copyMakeBorder(linear, wrapped, pad, pad, pad, pad, cv::BORDER_WRAP);
        cv::GaussianBlur(wrapped, blurred, cv::Size(0, 0), gap.texture_blur_texels);
        linear = blurred(cv::Rect(pad, pad, w, h)).clone();
    }
    for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u)
            for (int c = 0; c < 3; ++c) {
                const double l = gap.exposure * gap.white_balance[c] * linear.at<cv::Vec3f>(v, u)[c];
                texture.rgba[(std::size_t(v) * w + u) * 4 + c] = static_cast<std::uint8_t>(std::lround(255.0 * linear_to_srgb(l)));
            }
}

}  // namespace

SceneData scanned_map(const SceneData& world, const SynthMapGap& gap) {
    SceneData map = world;
    for (TextureImage& texture : map.textures) regrade_texture(texture, gap);
    for (Vertex& vertex : map.vertices) {
        // Vertex colours (the untextured painted furniture) came out of the same camera.
        std::array<std::uint8_t, 4> rgba;
        std::memcpy(rgba.data(), &vertex.color, 4);
        for (int c = 0; c < 3; ++c) rgba[std::size_t(c)] = regraded(rgba[std::size_t(c)], gap.exposure * gap.white_balance[c]);
        std::memcpy(&vertex.color, rgba.data(), 4);
    }
    // The missing objects first (from the true positions), then the noise.
    std::vector<std::uint32_t> indices;
    std::vector<Part> parts;
    for (Part part : world.parts) {
        const std::uint32_t first = static_cast<std::uint32_t>(indices.size());
        for (std::uint32_t i = 0; i + 2 < part.index_count; i += 3) {
            const auto corner = [&](std::uint32_t k) {
                const Vertex& v = world.vertices[static_cast<std::size_t>(part.vertex_offset + std::int64_t(world.indices[part.first_index + i + k]))];
                return Eigen::Vector3d((part.model_from_part * Eigen::Vector4d(v.position[0], v.position[1], v.position[2], 1)).head<3>());
            };
            const bool missing = std::any_of(gap.missing.begin(), gap.missing.end(), [&](const SynthMapGap::Missing& m) {
                return m.region.contains(corner(0)) && m.region.contains(corner(1)) && m.region.contains(corner(2));
            });
            if (!missing) indices.insert(indices.end(), world.indices.begin() + part.first_index + i, world.indices.begin() + part.first_index + i + 3);
        }
        part.first_index = first;
        part.index_count = static_cast<std::uint32_t>(indices.size()) - first;
        if (part.index_count > 0) parts.push_back(part);
    }
    map.indices = std::move(indices);
    map.parts = std::move(parts);
    if (gap.geometry_noise_m > 0) {
        for (Vertex& vertex : map.vertices) {
            const Eigen::Vector3d d = displacement(vertex.position, gap.seed, gap.geometry_noise_m);
            for (int c = 0; c < 3; ++c) vertex.position[c] += static_cast<float>(d[c]);
        }
    }
    finalize_parts(map);
    return map;
}

nlohmann::json describe(const SynthMapGap& gap) {
    nlohmann::json missing = nlohmann::json::array();
    for (const SynthMapGap::Missing& m : gap.missing) {
        missing.push_back({{"name", m.name},
                           {"min", {m.region.min().x(), m.region.min().y(), m.region.min().z()}},
                           {"max", {m.region.max().x(), m.region.max().y(), m.region.max().z()}}});
    }
    return {{"exposure", gap.exposure},
            {"white_balance_rgb", {gap.white_balance.x(), gap.white_balance.y(), gap.white_balance.z()}},
            {"texture_blur_texels", gap.texture_blur_texels},
            {"geometry_noise_m", gap.geometry_noise_m},
            {"geometry_noise_seed", gap.seed},
            {"missing", missing}};
}

}  // namespace a4d
