#include "attention4d/gaze/attention_export.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>

#include <opencv2/imgcodecs.hpp>
#include <tiffio.h>
#include <opencv2/imgproc.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/core/srgb.hpp"

namespace a4d {

namespace {

// The turbo colour map (perceptually ordered, readable in grey) as 256 RGB entries.
const std::array<std::array<std::uint8_t, 3>, 256>& turbo() {
    static const auto table = [] {
        cv::Mat ramp(1, 256, CV_8UC1);
        for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
        cv::Mat colours;
        cv::applyColorMap(ramp, colours, cv::COLORMAP_TURBO);
        std::array<std::array<std::uint8_t, 3>, 256> out{};
        for (int i = 0; i < 256; ++i) {
            const cv::Vec3b bgr = colours.at<cv::Vec3b>(0, i);
            out[static_cast<std::size_t>(i)] = {bgr[2], bgr[1], bgr[0]};
        }
        return out;
    }();
    return table;
}

std::uint8_t to_byte(double unit) { return static_cast<std::uint8_t>(std::lround(std::clamp(unit, 0.0, 1.0) * 255)); }

// The page as pictures show it: blurred when the style asks.
std::vector<float> displayed(const AttentionPage& page, const HeatmapStyle& style) {
    if (style.blur_texels <= 0) return page.seconds;
    cv::Mat image(static_cast<int>(page.height), static_cast<int>(page.width), CV_32F, const_cast<float*>(page.seconds.data()));
    cv::Mat blurred;
    // Attention is periodic like the UVs only by accident; edges are replicated, not wrapped.
    cv::GaussianBlur(image, blurred, cv::Size(), style.blur_texels, style.blur_texels, cv::BORDER_REPLICATE);
    return {blurred.begin<float>(), blurred.end<float>()};
}

struct Heat {
    std::array<std::uint8_t, 3> rgb;
    double alpha;  // 0: no attention
};

Heat heat_of(float seconds, double scale, const HeatmapStyle& style) {
    if (!(seconds > 0) || !(scale > 0)) return {{0, 0, 0}, 0.0};
    const double t = std::min(1.0, seconds / scale);
    return {turbo()[static_cast<std::size_t>(std::lround(t * 255))], style.min_opacity + (style.opacity - style.min_opacity) * t};
}

void ensure_parent(const std::string& path) {
    const auto parent = std::filesystem::path(path).parent_path();
    std::error_code ignored;
    if (!parent.empty()) std::filesystem::create_directories(parent, ignored);
}

}  // namespace

std::vector<AttentionPage> attention_pages(const AttentionAccumulator& attention, std::uint32_t object_id, const SceneData& model) {
    std::vector<AttentionPage> pages;
    const auto object = attention.objects().find(object_id);
    if (object == attention.objects().end()) return pages;
    std::map<std::uint32_t, AttentionPage> by_page;
    for (const auto& [texel, seconds] : object->second) {
        // Pages are laid out in order of their bases.
        auto it = std::upper_bound(model.texel_pages.begin(), model.texel_pages.end(), texel,
                                   [](std::uint32_t t, const TexelPage& p) { return t < p.base; });
        if (it == model.texel_pages.begin()) continue;
        const TexelPage& p = *std::prev(it);
        const auto index = static_cast<std::uint32_t>(std::prev(it) - model.texel_pages.begin());
        if (texel - p.base >= std::uint64_t(p.width) * p.height) {
            throw Error(model.source + ": attention on texel " + std::to_string(texel) + ", beyond the model's ID texture");
        }
        AttentionPage& page = by_page[index];
        if (page.seconds.empty()) {
            page = {index, p.width, p.height, std::vector<float>(std::size_t(p.width) * p.height, 0.0f)};
        }
        page.seconds[texel - p.base] += static_cast<float>(seconds);
    }
    for (auto& [index, page] : by_page) pages.push_back(std::move(page));
    return pages;
}

double heatmap_scale(const std::vector<AttentionPage>& pages, const HeatmapStyle& style) {
    if (style.max_seconds > 0) return style.max_seconds;
    std::vector<float> attended;
    for (const AttentionPage& page : pages) {
        for (float seconds : displayed(page, style))
            if (seconds > 0) attended.push_back(seconds);
    }
    if (attended.empty()) return 0;
    const double fraction = std::clamp(style.top_percentile, 0.0, 100.0) / 100;
    const auto rank = static_cast<std::size_t>(std::llround(fraction * double(attended.size() - 1)));
    std::nth_element(attended.begin(), attended.begin() + static_cast<std::ptrdiff_t>(rank), attended.end());
    return attended[rank];
}

std::vector<std::uint8_t> heatmap_rgba(const AttentionPage& page, double scale, const HeatmapStyle& style) {
    const std::vector<float> shown = displayed(page, style);
    std::vector<std::uint8_t> rgba(shown.size() * 4, 0);
    for (std::size_t i = 0; i < shown.size(); ++i) {
        const Heat heat = heat_of(shown[i], scale, style);
        if (heat.alpha == 0) continue;
        for (int c = 0; c < 3; ++c) rgba[i * 4 + c] = heat.rgb[static_cast<std::size_t>(c)];
        rgba[i * 4 + 3] = to_byte(heat.alpha);
    }
    return rgba;
}

void write_attention_tiff(const AttentionPage& page, const std::string& path) {
    // libtiff directly: OpenCV writes 32-bit float TIFFs uncompressed (a floor page of 12 M
    // texels would be 50 MB). Deflate with the floating-point predictor is lossless and shrinks
    // a mostly-zero page to almost nothing.
    ensure_parent(path);
    TIFF* tiff = TIFFOpen(path.c_str(), "w");
    if (!tiff) throw Error(path + ": could not open the attention image for writing");
    TIFFSetField(tiff, TIFFTAG_IMAGEWIDTH, page.width);
    TIFFSetField(tiff, TIFFTAG_IMAGELENGTH, page.height);
    TIFFSetField(tiff, TIFFTAG_SAMPLESPERPIXEL, 1);
    TIFFSetField(tiff, TIFFTAG_BITSPERSAMPLE, 32);
    TIFFSetField(tiff, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_IEEEFP);
    TIFFSetField(tiff, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
    TIFFSetField(tiff, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(tiff, TIFFTAG_COMPRESSION, COMPRESSION_ADOBE_DEFLATE);
    TIFFSetField(tiff, TIFFTAG_PREDICTOR, PREDICTOR_FLOATINGPOINT);
    TIFFSetField(tiff, TIFFTAG_ROWSPERSTRIP, std::min<std::uint32_t>(page.height, 64));
    TIFFSetField(tiff, TIFFTAG_IMAGEDESCRIPTION, "attention4d attention page: seconds of gaze per ID-texture texel");
    std::vector<float> row(page.width);
    bool ok = true;
    for (std::uint32_t y = 0; y < page.height && ok; ++y) {
        // libtiff's predictor works in place on the buffer it is given: hand it a copy.
        std::copy_n(page.seconds.begin() + static_cast<std::ptrdiff_t>(std::size_t(y) * page.width), page.width, row.begin());
        ok = TIFFWriteScanline(tiff, row.data(), y, 0) == 1;
    }
    TIFFClose(tiff);
    if (!ok) throw Error(path + ": could not write the attention image (disk full?)");
}

void write_heatmap_png(const AttentionPage& page, double scale, const HeatmapStyle& style, const std::string& path) {
    ensure_parent(path);
    std::vector<std::uint8_t> rgba = heatmap_rgba(page, scale, style);
    cv::Mat image(static_cast<int>(page.height), static_cast<int>(page.width), CV_8UC4, rgba.data());
    cv::Mat bgra;
    cv::cvtColor(image, bgra, cv::COLOR_RGBA2BGRA);
    bool written = false;
    try {
        written = cv::imwrite(path, bgra);
    } catch (const cv::Exception& e) {
        throw Error(path + ": could not write the heatmap (" + e.what() + ")");
    }
    if (!written) throw Error(path + ": could not write the heatmap");
}

std::vector<std::string> write_attention_images(const AttentionAccumulator& attention, std::uint32_t object_id,
                                                const SceneData& model, const std::string& folder, const std::string& name,
                                                const HeatmapStyle& style) {
    const std::vector<AttentionPage> pages = attention_pages(attention, object_id, model);
    const double scale = heatmap_scale(pages, style);
    std::vector<std::string> files;
    for (const AttentionPage& page : pages) {
        const std::string stem = folder + "/" + name + "_page" + std::to_string(page.page);
        write_attention_tiff(page, stem + ".tiff");
        write_heatmap_png(page, scale, style, stem + ".png");
        files.push_back(stem + ".tiff");
        files.push_back(stem + ".png");
    }
    return files;
}

SceneData bake_attention(const SceneData& model, const AttentionAccumulator& attention, std::uint32_t object_id,
                         const HeatmapStyle& style) {
    const std::vector<AttentionPage> pages = attention_pages(attention, object_id, model);
    const double scale = heatmap_scale(pages, style);
    std::map<std::uint32_t, const AttentionPage*> page_of;
    for (const AttentionPage& page : pages) page_of[page.page] = &page;
    std::map<std::uint32_t, std::vector<float>> shown;
    for (const AttentionPage& page : pages) shown[page.page] = displayed(page, style);

    SceneData baked = model;
    baked.textures.clear();
    baked.materials.clear();
    std::array<double, 256> linear{};
    for (int i = 0; i < 256; ++i) linear[static_cast<std::size_t>(i)] = srgb_to_linear(i / 255.0);

    // One texture and material per UV page: base colour (texture × factor, in linear light)
    // resampled to the page's grid, heat over it.
    std::map<std::uint32_t, int> material_of_page;
    for (std::uint32_t p = 0; p < model.texel_pages.size(); ++p) {
        const TexelPage& page = model.texel_pages[p];
        if (page.per_triangle) continue;
        const Material* material = page.material >= 0 ? &model.materials[static_cast<std::size_t>(page.material)] : nullptr;
        const Eigen::Vector4f factor = material ? material->base_color_factor : Eigen::Vector4f::Ones();
        // The base colour under each page texel: the page spans uv_extent repeats of the texture,
        // sampled at texel centres (exactly the texture's own texels when the page is uncapped).
        const TextureImage* texture = material && material->base_color_texture >= 0
                                          ? &model.textures[static_cast<std::size_t>(material->base_color_texture)]
                                          : nullptr;
        // The base colour factored in linear light, as a table from the texture's sRGB bytes.
        std::array<std::array<double, 256>, 3> base_srgb{};
        for (int c = 0; c < 3; ++c)
            for (int b = 0; b < 256; ++b) base_srgb[c][b] = linear_to_srgb(linear[static_cast<std::size_t>(b)] * factor[c]);
        auto base_at = [&](std::uint32_t column, std::uint32_t row) -> const std::uint8_t* {
            static const std::uint8_t white[4] = {255, 255, 255, 255};
            if (!texture) return white;
            const double u = page.uv_origin.x() + (column + 0.5) / page.width * page.uv_extent.x();
            const double v = page.uv_origin.y() + (row + 0.5) / page.height * page.uv_extent.y();
            const auto x = std::min<std::uint32_t>(texture->width - 1, static_cast<std::uint32_t>((u - std::floor(u)) * texture->width));
            const auto y = std::min<std::uint32_t>(texture->height - 1, static_cast<std::uint32_t>((v - std::floor(v)) * texture->height));
            return texture->rgba.data() + (std::size_t(y) * texture->width + x) * 4;
        };
        TextureImage out;
        out.name = (material ? material->name : std::string("untextured")) + " attention";
        out.width = page.width;
        out.height = page.height;
        out.rgba.resize(std::size_t(page.width) * page.height * 4);
        const auto found = shown.find(p);
        for (std::size_t i = 0; i < std::size_t(page.width) * page.height; ++i) {
            const std::uint8_t* b = base_at(static_cast<std::uint32_t>(i % page.width), static_cast<std::uint32_t>(i / page.width));
            double rgb[3];
            for (int c = 0; c < 3; ++c) rgb[c] = base_srgb[static_cast<std::size_t>(c)][b[c]];
            const Heat heat = found == shown.end() ? Heat{{0, 0, 0}, 0.0} : heat_of(found->second[i], scale, style);
            for (int c = 0; c < 3; ++c) {
                out.rgba[i * 4 + c] = to_byte(rgb[c] * (1 - heat.alpha) + heat.rgb[static_cast<std::size_t>(c)] / 255.0 * heat.alpha);
            }
            out.rgba[i * 4 + 3] = to_byte(b[3] / 255.0 * factor[3]);
        }
        baked.textures.push_back(std::move(out));
        Material m;
        m.name = material ? material->name : "untextured";
        m.base_color_texture = static_cast<int>(baked.textures.size() - 1);
        baked.materials.push_back(m);
        material_of_page[p] = static_cast<int>(baked.materials.size() - 1);
    }

    // Parts without UVs: every triangle its own three vertices, coloured base × heat. COLOR_0
    // is linear light in glTF, so the blend is done there.
    int plain = -1;
    std::vector<bool> remapped(baked.vertices.size(), false);
    for (Part& part : baked.parts) {
        const TexelPage& page = model.texel_pages[part.texel_page];
        if (!page.per_triangle) {
            // The baked texture covers the page's whole UV range once: UVs map into [0, 1].
            part.material = material_of_page.at(part.texel_page);
            for (std::uint32_t v = 0; v < part.vertex_count; ++v) {
                const std::size_t index = static_cast<std::size_t>(part.vertex_offset) + v;
                if (remapped[index]) continue;
                remapped[index] = true;
                for (int c = 0; c < 2; ++c) {
                    baked.vertices[index].uv[c] = (baked.vertices[index].uv[c] - page.uv_origin[c]) / page.uv_extent[c];
                }
            }
            continue;
        }
        if (plain < 0) {
            Material m;
            m.name = "attention per triangle";
            baked.materials.push_back(m);
            plain = static_cast<int>(baked.materials.size() - 1);
        }
        const Material* material = part.material >= 0 ? &model.materials[static_cast<std::size_t>(part.material)] : nullptr;
        const Eigen::Vector4f factor = material ? material->base_color_factor : Eigen::Vector4f::Ones();
        const auto found = shown.find(part.texel_page);
        const std::uint32_t triangles = part.index_count / 3;
        const auto first_vertex = static_cast<std::uint32_t>(baked.vertices.size());
        const auto first_index = static_cast<std::uint32_t>(baked.indices.size());
        for (std::uint32_t t = 0; t < triangles; ++t) {
            const Heat heat = found == shown.end() ? Heat{{0, 0, 0}, 0.0} : heat_of(found->second[t], scale, style);
            for (int k = 0; k < 3; ++k) {
                Vertex v = model.vertices[model.indices[part.first_index + t * 3 + k] + static_cast<std::uint32_t>(part.vertex_offset)];
                std::uint32_t colour = 0;
                for (int c = 0; c < 3; ++c) {
                    const double base = ((v.color >> (8 * c)) & 0xFF) / 255.0 * factor[c];
                    const double mixed = base * (1 - heat.alpha) + srgb_to_linear(heat.rgb[static_cast<std::size_t>(c)] / 255.0) * heat.alpha;
                    colour |= std::uint32_t(to_byte(mixed)) << (8 * c);
                }
                colour |= std::uint32_t(to_byte(((v.color >> 24) & 0xFF) / 255.0 * factor[3])) << 24;
                v.color = colour;
                baked.vertices.push_back(v);
                baked.indices.push_back(t * 3 + static_cast<std::uint32_t>(k));
            }
        }
        part.first_index = first_index;
        part.vertex_offset = static_cast<std::int32_t>(first_vertex);
        part.vertex_count = triangles * 3;
        part.material = plain;
    }
    // Its own ID texture, laid out for the remapped UVs (a viewer never sees it; a4d renders
    // the baked model for pictures).
    assign_texel_pages(baked);
    return baked;
}

}  // namespace a4d
