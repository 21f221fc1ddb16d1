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
        write_attention_images(*m.attention, m.object_id, *m.model, folder, m.name, style);
        span.emplace(trace, "bake attention");
        baked.push_back(bake_attention(*m.model, *m.attention, m.object_id, style));
        span.emplace(trace, "write glb");
        std::vector<std::vector<std::uint8_t>> pngs = encode_textures(baked.back().textures);
        write_glb(baked.back(), folder + "/" + m.name + "_attention.glb", &pngs);
        if (!m.world_from_model) continue;
        placed.push_back({&baked.back(), *m.world_from_model, m.name});
        std::move(pngs.begin(), pngs.end(), std::back_inserter(merged_pngs));  // merge_scenes takes them in `placed`'s order
    }
    TraceScope span(trace, "write glb");
    write_glb(merge_scenes(placed), folder + "/attention.glb", &merged_pngs);
}

}  // namespace a4d
