// The attention/ folder of a run or of a study's group: for every model its pages (float TIFF and
// heatmap PNG), the model with its heatmap baked in (NAME_attention.glb), and attention.glb with
// every placed model in one file. Each baked texture is encoded once, for both files it goes into.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "attention4d/core/chrome_trace.hpp"
#include "attention4d/engine/scene_data.hpp"
#include "attention4d/gaze/attention_texture.hpp"

namespace a4d {

struct AttentionModel {
    std::string name;  // NAME_pageN.tiff, NAME_pageN.png, NAME_attention.glb; its nodes' prefix in attention.glb
    const SceneData* model = nullptr;
    AttentionAccumulator* attention = nullptr;  // the model's attention is taken out of it (released as it is written)
    std::uint32_t object_id = 0;                // the model's id in `attention`
    std::optional<Eigen::Isometry3d> world_from_model;  // its place in attention.glb; none: left out of it
};

// Writes them into `folder` (heatmaps blurred by 2 texels), in order, each model's attention
// taken out of its accumulator; `trace` (may be null) gets a span for each model's images,
// baking and files. Throws a4d::Error naming a file it cannot write.
void write_attention_files(const std::vector<AttentionModel>& models, const std::string& folder, ChromeTrace* trace = nullptr);

}  // namespace a4d
