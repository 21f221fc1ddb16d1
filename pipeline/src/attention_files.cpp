#include "attention4d/pipeline/attention_files.hpp"

#include <iterator>

#include "attention4d/engine/gltf_writer.hpp"
#include "attention4d/engine/scene_merge.hpp"
#include "attention4d/gaze/attention_export.hpp"

namespace a4d {

void write_attention_files(const std::vector<AttentionModel>& models, const std::string& folder, ChromeTrace* trace) {
    HeatmapStyle style;
    style.blur_texels = 2;
    std::vector<SceneData> baked;
    baked.reserve(models.size());  // never reallocated: `placed` points into it
    std::vector<PlacedScene> placed;
    std::vector<std::vector<std::uint8_t>> merged_pngs;
    for (const AttentionModel& m : models) {
        std::optional<TraceScope> span(std::in_place, trace, "attention images");
        {
            // Shown once for the pictures and the baked model; the raw pages dropped once
            // written, the shown ones once baked: a map's pages are tens of millions of texels.
            ShownAttention shown = shown_attention(take_attention_pages(*m.attention, m.object_id, *m.model), style);
            write_attention_images(shown, folder, m.name, style);
            for (AttentionPage& page : shown.pages) std::vector<float>().swap(page.seconds);
            span.emplace(trace, "bake attention");
            baked.push_back(bake_attention(*m.model, shown, style));
        }
        span.emplace(trace, "write glb");
        std::vector<std::vector<std::uint8_t>> pngs = encode_textures(baked.back().textures);
        // The glb files take the encoded textures: their pixels are not needed again.
        for (TextureImage& texture : baked.back().textures) std::vector<std::uint8_t>().swap(texture.rgba);
        write_glb(baked.back(), folder + "/" + m.name + "_attention.glb", &pngs);
        if (!m.world_from_model) continue;
        placed.push_back({&baked.back(), *m.world_from_model, m.name});
        std::move(pngs.begin(), pngs.end(), std::back_inserter(merged_pngs));  // merge_scenes takes them in `placed`'s order
    }
    TraceScope span(trace, "write glb");
    write_glb(merge_scenes(placed), folder + "/attention.glb", &merged_pngs);
}

}  // namespace a4d
