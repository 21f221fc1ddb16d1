#include "attention4d/gaze/attention_texture.hpp"

#include "attention4d/core/error.hpp"

namespace a4d {

void AttentionAccumulator::add(const GazeHit& hit, double weight) {
    if (hit.status != GazeStatus::hit) {
        unattributed_ += weight;
        return;
    }
    objects_[hit.object_id][hit.texel] += weight;
    attributed_ += weight;
}

void AttentionAccumulator::add_shares(std::span<const AttentionShare> shares) {
    for (const AttentionShare& share : shares) {
        objects_[share.object_id][share.texel] += share.seconds;
        attributed_ += share.seconds;
    }
}

double AttentionAccumulator::texel(std::uint32_t object_id, std::uint32_t texel_id) const {
    const auto object = objects_.find(object_id);
    if (object == objects_.end()) return 0.0;
    const auto texel = object->second.find(texel_id);
    return texel == object->second.end() ? 0.0 : texel->second;
}

std::vector<float> AttentionAccumulator::page_image(std::uint32_t object_id, const SceneData& model, std::uint32_t page) const {
    if (page >= model.texel_pages.size()) throw Error(model.source + ": no ID-texture page " + std::to_string(page));
    const TexelPage& p = model.texel_pages[page];
    std::vector<float> image(std::size_t(p.width) * p.height, 0.0f);
    const auto object = objects_.find(object_id);
    if (object == objects_.end()) return image;
    for (const auto& [texel, seconds] : object->second) {
        if (texel >= p.base && texel < p.base + image.size()) image[texel - p.base] += static_cast<float>(seconds);
    }
    return image;
}

}  // namespace a4d
