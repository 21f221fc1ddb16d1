// Attention out of the program: per-page float images (lossless, seconds per texel) for
// analysis, colour-mapped PNG heatmaps for looking at, and the model itself as a .glb with the
// heatmap baked over its base colour, so any glTF viewer shows where people looked.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "attention4d/engine/scene_data.hpp"
#include "attention4d/gaze/attention_texture.hpp"

namespace a4d {

struct HeatmapStyle {
    // Attention at the top of the colour map (more saturates); 0: the `top_percentile` of the
    // object's attended texels, so a handful of extreme texels do not wash the rest out.
    double max_seconds = 0;
    double top_percentile = 99;
    // Gaussian σ (texels) before colour mapping, for pictures: one ID sample per window pixel
    // leaves gaps between texels finer than the pixels, and hit counts are sparse.
    double blur_texels = 0;
    double opacity = 0.85;      // of the heat colour over the base colour at the top of the scale
    double min_opacity = 0.25;  // at the bottom (any attention at all stays visible)
};

// One page of attention as a float image, seconds per texel, row-major from the top.
struct AttentionPage {
    std::uint32_t page = 0;
    std::uint32_t width = 0, height = 0;
    std::vector<float> seconds;
};

// The pages of an object's model that received any attention.
std::vector<AttentionPage> attention_pages(const AttentionAccumulator& attention, std::uint32_t object_id, const SceneData& model);
// The same, then the object's attention gone from `attention` and its memory handed back (a map's
// pages are tens of millions of texels: not held twice through the outputs).
std::vector<AttentionPage> take_attention_pages(AttentionAccumulator& attention, std::uint32_t object_id, const SceneData& model);

// An object's attention as pictures show it: its pages, each as the style shows it (blurred
// once), and the value at the top of the colour map.
struct ShownAttention {
    std::vector<AttentionPage> pages;
    std::vector<std::vector<float>> shown;  // a page each
    double scale = 0;
};
ShownAttention shown_attention(std::vector<AttentionPage> pages, const HeatmapStyle& style);

// The value mapped to the top of the colour map for these pages under `style`.
double heatmap_scale(const std::vector<AttentionPage>& pages, const HeatmapStyle& style);

// RGBA8 heatmap (turbo colour map), transparent where a texel got nothing; `scale` seconds is the top.
std::vector<std::uint8_t> heatmap_rgba(const AttentionPage& page, double scale, const HeatmapStyle& style);

// Each throws a4d::Error naming the file when it cannot be written.
// A single-channel 32-bit float TIFF (lossless; read by OpenCV, Python's tifffile, ImageJ, GIMP).
void write_attention_tiff(const AttentionPage& page, const std::string& path);
// A page write_attention_tiff wrote (any single-channel 32-bit float TIFF); `page` is the page
// number to give it. Throws a4d::Error naming the file when it is not one.
AttentionPage read_attention_tiff(const std::string& path, std::uint32_t page);
void write_heatmap_png(const AttentionPage& page, double scale, const HeatmapStyle& style, const std::string& path);

// Writes <name>_page<N>.tiff and <name>_page<N>.png into `folder` for every page with attention;
// returns the files written.
std::vector<std::string> write_attention_images(const AttentionAccumulator& attention, std::uint32_t object_id,
                                                const SceneData& model, const std::string& folder, const std::string& name,
                                                const HeatmapStyle& style = {});
std::vector<std::string> write_attention_images(const ShownAttention& attention, const std::string& folder, const std::string& name,
                                                const HeatmapStyle& style);

// The model with the object's heatmap baked over its base colour: one texture per ID-texture
// page (the base texture × factor, resampled to the page, heat blended over it), and parts
// without UVs un-welded with a colour per triangle. Geometry, nodes and names are kept.
SceneData bake_attention(const SceneData& model, const AttentionAccumulator& attention, std::uint32_t object_id,
                         const HeatmapStyle& style = {});
// From the pages as shown (their `seconds` may have been released: only `shown` is read).
SceneData bake_attention(const SceneData& model, const ShownAttention& attention, const HeatmapStyle& style);

}  // namespace a4d
