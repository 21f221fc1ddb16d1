#include "attention4d/gaze/attention_export.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>

#include <tiffio.h>
#include <opencv2/imgproc.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/core/parallel_for.hpp"
#include "attention4d/core/srgb.hpp"
#include "attention4d/engine/png_encoder.hpp"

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

namespace {

// Pages filled from a visit of an object's texels (for_each_texel or take_each_texel).
template <class Visit>
std::vector<AttentionPage> pages_of(const SceneData& model, Visit&& visit) {
    std::map<std::uint32_t, AttentionPage> by_page;
    visit([&](std::uint32_t texel, double seconds) {
        // Pages are laid out in order of their bases.
        auto it = std::upper_bound(model.texel_pages.begin(), model.texel_pages.end(), texel,
                                   [](std::uint32_t t, const TexelPage& p) { return t < p.base; });
        if (it == model.texel_pages.begin()) return;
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
    });
    std::vector<AttentionPage> pages;
    for (auto& [index, page] : by_page) pages.push_back(std::move(page));
    return pages;
}

}  // namespace

std::vector<AttentionPage> attention_pages(const AttentionAccumulator& attention, std::uint32_t object_id, const SceneData& model) {
    return pages_of(model, [&](auto&& f) { attention.for_each_texel(object_id, f); });
}

std::vector<AttentionPage> take_attention_pages(AttentionAccumulator& attention, std::uint32_t object_id, const SceneData& model) {
    return pages_of(model, [&](auto&& f) { attention.take_each_texel(object_id, f); });
}

namespace {

// The value at the top of the colour map, from the pages as pictures show them.
double scale_of_shown(const std::vector<std::vector<float>>& shown, const HeatmapStyle& style) {
    if (style.max_seconds > 0) return style.max_seconds;
    std::vector<float> attended;
    for (const std::vector<float>& page : shown) {
        for (float seconds : page)
            if (seconds > 0) attended.push_back(seconds);
    }
    if (attended.empty()) return 0;
    const double fraction = std::clamp(style.top_percentile, 0.0, 100.0) / 100;
    const auto rank = static_cast<std::size_t>(std::llround(fraction * double(attended.size() - 1)));
    std::nth_element(attended.begin(), attended.begin() + static_cast<std::ptrdiff_t>(rank), attended.end());
    return attended[rank];
}

}  // namespace

ShownAttention shown_attention(std::vector<AttentionPage> pages, const HeatmapStyle& style) {
    ShownAttention out;
    out.pages = std::move(pages);
    out.shown.resize(out.pages.size());
    parallel_for(out.pages.size(), [&](std::size_t i) { out.shown[i] = displayed(out.pages[i], style); });
    out.scale = scale_of_shown(out.shown, style);
    return out;
}

namespace {

std::vector<std::uint8_t> heatmap_of_shown(const std::vector<float>& shown, double scale, const HeatmapStyle& style) {
    std::vector<std::uint8_t> rgba(shown.size() * 4, 0);
    for (std::size_t i = 0; i < shown.size(); ++i) {
        const Heat heat = heat_of(shown[i], scale, style);
        if (heat.alpha == 0) continue;
        for (int c = 0; c < 3; ++c) rgba[i * 4 + c] = heat.rgb[static_cast<std::size_t>(c)];
        rgba[i * 4 + 3] = to_byte(heat.alpha);
    }
    return rgba;
}

}  // namespace

double heatmap_scale(const std::vector<AttentionPage>& pages, const HeatmapStyle& style) {
    std::vector<std::vector<float>> shown;
    for (const AttentionPage& page : pages) shown.push_back(displayed(page, style));
    return scale_of_shown(shown, style);
}

std::vector<std::uint8_t> heatmap_rgba(const AttentionPage& page, double scale, const HeatmapStyle& style) {
    return heatmap_of_shown(displayed(page, style), scale, style);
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

AttentionPage read_attention_tiff(const std::string& path, std::uint32_t page_number) {
    TIFF* tiff = TIFFOpen(path.c_str(), "r");
    if (!tiff) throw Error(path + ": cannot open the attention image");
    std::uint32_t width = 0, height = 0;
    std::uint16_t samples = 1, bits = 0, format = SAMPLEFORMAT_UINT, planar = PLANARCONFIG_CONTIG;
    TIFFGetField(tiff, TIFFTAG_IMAGEWIDTH, &width);
    TIFFGetField(tiff, TIFFTAG_IMAGELENGTH, &height);
    TIFFGetFieldDefaulted(tiff, TIFFTAG_SAMPLESPERPIXEL, &samples);
    TIFFGetFieldDefaulted(tiff, TIFFTAG_BITSPERSAMPLE, &bits);
    TIFFGetFieldDefaulted(tiff, TIFFTAG_SAMPLEFORMAT, &format);
    TIFFGetFieldDefaulted(tiff, TIFFTAG_PLANARCONFIG, &planar);
    if (width == 0 || height == 0 || samples != 1 || bits != 32 || format != SAMPLEFORMAT_IEEEFP || TIFFIsTiled(tiff)) {
        TIFFClose(tiff);
        throw Error(path + ": not an attention page (a single-channel 32-bit float TIFF in strips)");
    }
    AttentionPage page{page_number, width, height, std::vector<float>(std::size_t(width) * height)};
    bool ok = true;
    for (std::uint32_t y = 0; y < height && ok; ++y) {
        ok = TIFFReadScanline(tiff, page.seconds.data() + std::size_t(y) * width, y, 0) == 1;
    }
    TIFFClose(tiff);
    if (!ok) throw Error(path + ": the attention image is damaged (a row could not be read)");
    return page;
}

namespace {

void write_heatmap_of_shown(const AttentionPage& page, const std::vector<float>& shown, double scale, const HeatmapStyle& style,
                            const std::string& path) {
    ensure_parent(path);
    const std::vector<std::uint8_t> rgba = heatmap_of_shown(shown, scale, style);
    write_png_rgba(path, rgba.data(), page.width, page.height);
}

}  // namespace

void write_heatmap_png(const AttentionPage& page, double scale, const HeatmapStyle& style, const std::string& path) {
    write_heatmap_of_shown(page, displayed(page, style), scale, style, path);
}

std::vector<std::string> write_attention_images(const AttentionAccumulator& attention, std::uint32_t object_id,
                                                const SceneData& model, const std::string& folder, const std::string& name,
                                                const HeatmapStyle& style) {
    return write_attention_images(shown_attention(attention_pages(attention, object_id, model), style), folder, name, style);
}

std::vector<std::string> write_attention_images(const ShownAttention& pages, const std::string& folder, const std::string& name,
                                                const HeatmapStyle& style) {
    std::vector<std::string> files;
    for (const AttentionPage& page : pages.pages) {
        const std::string stem = folder + "/" + name + "_page" + std::to_string(page.page);
        files.push_back(stem + ".tiff");
        files.push_back(stem + ".png");
    }
    // Every file its own piece of work (zlib is most of the time): a map's floor page is most
    // of the texels, and its two files then go to two cores.
    parallel_for(files.size(), [&](std::size_t f) {
        const AttentionPage& page = pages.pages[f / 2];
        if (f % 2 == 0) {
            write_attention_tiff(page, files[f]);
        } else {
            write_heatmap_of_shown(page, pages.shown[f / 2], pages.scale, style, files[f]);
        }
    });
    return files;
}

SceneData bake_attention(const SceneData& model, const AttentionAccumulator& attention, std::uint32_t object_id,
                         const HeatmapStyle& style) {
    return bake_attention(model, shown_attention(attention_pages(attention, object_id, model), style), style);
}

SceneData bake_attention(const SceneData& model, const ShownAttention& pages, const HeatmapStyle& style) {
    const double scale = pages.scale;
    std::map<std::uint32_t, const std::vector<float>*> shown;
    for (std::size_t i = 0; i < pages.pages.size(); ++i) shown[pages.pages[i].page] = &pages.shown[i];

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
        const TextureImage* texture = material && material->base_color_texture >= 0
                                          ? &model.textures[static_cast<std::size_t>(material->base_color_texture)]
                                          : nullptr;
        // The base colour factored in linear light, as tables from the texture's sRGB bytes: in
        // [0, 1] for blending under heat, and as the byte written where there is none.
        std::array<std::array<double, 256>, 3> base_srgb{};
        std::array<std::array<std::uint8_t, 256>, 4> base_byte{};
        for (int b = 0; b < 256; ++b) {
            for (int c = 0; c < 3; ++c) {
                base_srgb[c][b] = linear_to_srgb(linear[static_cast<std::size_t>(b)] * factor[c]);
                base_byte[c][b] = to_byte(base_srgb[c][b]);
            }
            base_byte[3][b] = to_byte(b / 255.0 * factor[3]);
        }
        // The texture texel under each page column and row: the page spans uv_extent repeats of
        // the texture, sampled at texel centres (the texture's own texels when it is uncapped).
        const auto texel_of = [](double origin, double extent, std::uint32_t cells, std::uint32_t size) {
            std::vector<std::uint32_t> index(cells);
            for (std::uint32_t i = 0; i < cells; ++i) {
                const double t = origin + (i + 0.5) / cells * extent;
                index[i] = std::min<std::uint32_t>(size - 1, static_cast<std::uint32_t>((t - std::floor(t)) * size));
            }
            return index;
        };
        std::vector<std::uint32_t> texture_x, texture_y;
        if (texture) {
            texture_x = texel_of(page.uv_origin.x(), page.uv_extent.x(), page.width, texture->width);
            texture_y = texel_of(page.uv_origin.y(), page.uv_extent.y(), page.height, texture->height);
        }
        static const std::uint8_t white[4] = {255, 255, 255, 255};
        TextureImage out;
        out.name = (material ? material->name : std::string("untextured")) + " attention";
        out.width = page.width;
        out.height = page.height;
        out.rgba.resize(std::size_t(page.width) * page.height * 4);
        const auto found = shown.find(p);
        const std::vector<float>* heat_page = found == shown.end() ? nullptr : found->second;
        // Row by row over the cores: a map's pages are millions of texels.
        parallel_for(page.height, [&](std::size_t row) {
            const std::uint8_t* texture_row = texture ? texture->rgba.data() + std::size_t(texture_y[row]) * texture->width * 4 : nullptr;
            for (std::size_t column = 0; column < page.width; ++column) {
                const std::size_t i = row * page.width + column;
                const std::uint8_t* b = texture_row ? texture_row + std::size_t(texture_x[column]) * 4 : white;
                std::uint8_t* o = out.rgba.data() + i * 4;
                o[3] = base_byte[3][b[3]];
                const Heat heat = heat_page ? heat_of((*heat_page)[i], scale, style) : Heat{{0, 0, 0}, 0.0};
                if (heat.alpha == 0) {
                    for (int c = 0; c < 3; ++c) o[c] = base_byte[static_cast<std::size_t>(c)][b[c]];
                    continue;
                }
                for (int c = 0; c < 3; ++c) {
                    const double base = base_srgb[static_cast<std::size_t>(c)][b[c]];
                    o[c] = to_byte(base * (1 - heat.alpha) + heat.rgb[static_cast<std::size_t>(c)] / 255.0 * heat.alpha);
                }
            }
        });
        baked.textures.push_back(std::move(out));
        Material m;
        m.name = material ? material->name : "untextured";
        m.base_color_texture = static_cast<int>(baked.textures.size() - 1);
        m.double_sided = material && material->double_sided;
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
            m.double_sided = true;  // shared by the parts of every material without UVs
            baked.materials.push_back(m);
            plain = static_cast<int>(baked.materials.size() - 1);
        }
        const Material* material = part.material >= 0 ? &model.materials[static_cast<std::size_t>(part.material)] : nullptr;
        const Eigen::Vector4f factor = material ? material->base_color_factor : Eigen::Vector4f::Ones();
        const auto found = shown.find(part.texel_page);
        const std::vector<float>* heat_page = found == shown.end() ? nullptr : found->second;
        const std::uint32_t triangles = part.index_count / 3;
        const auto first_vertex = static_cast<std::uint32_t>(baked.vertices.size());
        const auto first_index = static_cast<std::uint32_t>(baked.indices.size());
        for (std::uint32_t t = 0; t < triangles; ++t) {
            const Heat heat = heat_page ? heat_of((*heat_page)[t], scale, style) : Heat{{0, 0, 0}, 0.0};
            for (int k = 0; k < 3; ++k) {
                Vertex v = model.vertices[model.indices[part.first_index + t * 3 + k] + static_cast<std::uint32_t>(part.vertex_offset)];
                std::uint32_t colour = 0;
                for (int c = 0; c < 3; ++c) {
                    const double base = srgb_to_linear(((v.color >> (8 * c)) & 0xFF) / 255.0) * factor[c];
                    const double mixed = base * (1 - heat.alpha) + srgb_to_linear(heat.rgb[static_cast<std::size_t>(c)] / 255.0) * heat.alpha;
                    colour |= std::uint32_t(to_byte(linear_to_srgb(mixed))) << (8 * c);  // Vertex::color holds code values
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
