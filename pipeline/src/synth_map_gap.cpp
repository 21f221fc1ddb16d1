#include "attention4d/pipeline/synth_map_gap.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>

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

double longest_edge(const SceneData& model, const Part& part) {
    double longest = 0;
    for (std::uint32_t i = 0; i + 2 < part.index_count; i += 3) {
        for (int k = 0; k < 3; ++k) {
            const float* a = model.vertices[static_cast<std::size_t>(part.vertex_offset) + model.indices[part.first_index + i + k]].position;
            const float* b = model.vertices[static_cast<std::size_t>(part.vertex_offset) + model.indices[part.first_index + i + (k + 1) % 3]].position;
            longest = std::max(longest, std::sqrt(double(a[0] - b[0]) * (a[0] - b[0]) + double(a[1] - b[1]) * (a[1] - b[1]) +
                                                  double(a[2] - b[2]) * (a[2] - b[2])));
        }
    }
    return longest;
}

// The cuts of each part's edges for an edge length: ceil(longest edge / length), at least 1.
std::vector<std::uint32_t> cuts_for(const std::vector<double>& longest, double length) {
    std::vector<std::uint32_t> cuts;
    for (double l : longest) cuts.push_back(static_cast<std::uint32_t>(std::clamp(std::ceil(l / length), 1.0, 4096.0)));
    return cuts;
}

// The vertex at barycentric (1 − s − t, s, t) of three vertices: position, UV and colour.
Vertex blend(const Vertex& a, const Vertex& b, const Vertex& c, double s, double t) {
    Vertex out{};
    const double r = 1 - s - t;
    for (int k = 0; k < 3; ++k) out.position[k] = static_cast<float>(r * a.position[k] + s * b.position[k] + t * c.position[k]);
    for (int k = 0; k < 2; ++k) out.uv[k] = static_cast<float>(r * a.uv[k] + s * b.uv[k] + t * c.uv[k]);
    for (int k = 0; k < 4; ++k) {
        const auto channel = [&](const Vertex& v) { return double((v.color >> (8 * k)) & 0xFF); };
        out.color |= static_cast<std::uint32_t>(std::lround(r * channel(a) + s * channel(b) + t * channel(c))) << (8 * k);
    }
    return out;
}

}  // namespace

SceneData densified(const SceneData& model, std::uint64_t triangles) {
    std::vector<double> longest;
    std::uint64_t source = 0;
    for (const Part& part : model.parts) {
        longest.push_back(part.skin >= 0 ? 0.0 : longest_edge(model, part));
        source += part.index_count / 3;
    }
    if (triangles <= source) return model;
    const auto total = [&](const std::vector<std::uint32_t>& cuts) {
        std::uint64_t sum = 0;
        for (std::size_t p = 0; p < model.parts.size(); ++p) sum += std::uint64_t(model.parts[p].index_count / 3) * cuts[p] * cuts[p];
        return sum;
    };
    // The longest edge length that still gives enough triangles (bisection: fewer as it grows).
    double lo = 1e-6, hi = *std::max_element(longest.begin(), longest.end());
    for (int i = 0; i < 60; ++i) {
        const double mid = std::sqrt(lo * hi);
        (total(cuts_for(longest, mid)) >= triangles ? lo : hi) = mid;
    }
    const std::vector<std::uint32_t> cuts = cuts_for(longest, lo);

    SceneData out = model;
    out.vertices.clear();
    out.indices.clear();
    out.vertex_skins.clear();
    for (std::size_t p = 0; p < model.parts.size(); ++p) {
        const Part& part = model.parts[p];
        Part& cut = out.parts[p];
        const auto source_vertex = [&](std::uint32_t local) -> const Vertex& {
            return model.vertices[static_cast<std::size_t>(part.vertex_offset) + local];
        };
        cut.vertex_offset = static_cast<std::int32_t>(out.vertices.size());
        cut.first_index = static_cast<std::uint32_t>(out.indices.size());
        const std::uint32_t n = part.skin >= 0 ? 1 : cuts[p];
        // The part's own vertices first, then one vertex per point an edge is cut at (keyed by
        // the edge's lower vertex, its upper one and the step from the lower), then interiors.
        std::vector<std::uint32_t> local;  // grid point → part-local vertex, per triangle
        std::map<std::array<std::uint32_t, 3>, std::uint32_t> edge_points;
        std::vector<Vertex> vertices;
        for (std::uint32_t v = 0; v < part.vertex_count; ++v) vertices.push_back(source_vertex(v));
        std::vector<std::uint32_t> indices;
        for (std::uint32_t i = 0; i + 2 < part.index_count; i += 3) {
            const std::uint32_t corner[3] = {model.indices[part.first_index + i], model.indices[part.first_index + i + 1],
                                             model.indices[part.first_index + i + 2]};
            // Grid point (a, b) is corner0 + a/n along edge 0→1 and b/n along edge 0→2.
            const auto point = [&](std::uint32_t a, std::uint32_t b) -> std::uint32_t {
                const std::uint32_t c = n - a - b;  // weight of corner 0
                if (a == n) return corner[1];
                if (b == n) return corner[2];
                if (c == n) return corner[0];
                // On an edge when one weight is 0: the same vertex for both triangles of the edge,
                // placed from the edge's lower vertex so that both compute it alike.
                std::uint32_t u = 0, w = 0, step = 0;
                if (b == 0) u = corner[0], w = corner[1], step = a;
                else if (a == 0) u = corner[0], w = corner[2], step = b;
                else if (c == 0) u = corner[1], w = corner[2], step = b;
                else {
                    vertices.push_back(blend(source_vertex(corner[0]), source_vertex(corner[1]), source_vertex(corner[2]), double(a) / n, double(b) / n));
                    return static_cast<std::uint32_t>(vertices.size() - 1);
                }
                if (u > w) std::swap(u, w), step = n - step;
                const std::array<std::uint32_t, 3> key{u, w, step};
                const auto found = edge_points.find(key);
                if (found != edge_points.end()) return found->second;
                vertices.push_back(blend(source_vertex(u), source_vertex(w), source_vertex(w), double(step) / n, 0.0));
                const auto index = static_cast<std::uint32_t>(vertices.size() - 1);
                edge_points.emplace(key, index);
                return index;
            };
            local.assign(std::size_t(n + 1) * (n + 1), 0);
            for (std::uint32_t b = 0; b <= n; ++b)
                for (std::uint32_t a = 0; a + b <= n; ++a) local[b * (n + 1) + a] = point(a, b);
            const auto at = [&](std::uint32_t a, std::uint32_t b) { return local[b * (n + 1) + a]; };
            for (std::uint32_t b = 0; b < n; ++b) {
                for (std::uint32_t a = 0; a + b < n; ++a) {
                    indices.insert(indices.end(), {at(a, b), at(a + 1, b), at(a, b + 1)});
                    if (a + b + 1 < n) indices.insert(indices.end(), {at(a + 1, b), at(a + 1, b + 1), at(a, b + 1)});
                }
            }
        }
        if (!model.vertex_skins.empty()) {
            for (std::uint32_t v = 0; v < part.vertex_count; ++v) {
                out.vertex_skins.push_back(model.vertex_skins[static_cast<std::size_t>(part.vertex_offset) + v]);
            }
            out.vertex_skins.resize(out.vertices.size() + vertices.size());  // cut points (rigid parts only) follow no joint
        }
        out.vertices.insert(out.vertices.end(), vertices.begin(), vertices.end());
        out.indices.insert(out.indices.end(), indices.begin(), indices.end());
        cut.vertex_count = static_cast<std::uint32_t>(vertices.size());
        cut.index_count = static_cast<std::uint32_t>(indices.size());
    }
    finalize_parts(out);
    assign_texel_pages(out);
    return out;
}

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
    if (gap.triangles > 0) map = densified(map, gap.triangles);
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
            {"triangles", gap.triangles},
            {"missing", missing}};
}

}  // namespace a4d
