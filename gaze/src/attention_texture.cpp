#include "attention4d/gaze/attention_texture.hpp"

#include <algorithm>

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "attention4d/core/error.hpp"

namespace a4d {

void AttentionAccumulator::add(const GazeHit& hit, double weight) {
    if (hit.status != GazeStatus::hit) {
        unattributed_ += weight;
        return;
    }
    add_shares(std::array{AttentionShare{hit.object_id, hit.texel, weight}});
}

void AttentionAccumulator::add_shares(std::span<const AttentionShare> shares) {
    for (const AttentionShare& share : shares) {
        pending_[std::uint64_t(share.object_id) << 32 | share.texel] += share.seconds;
        attributed_ += share.seconds;
        if (pending_.size() >= kPendingTexels) flush();
    }
}

void AttentionAccumulator::flush() const {
    for (const auto& [key, seconds] : pending_) {
        const auto object_id = static_cast<std::uint32_t>(key >> 32), texel = static_cast<std::uint32_t>(key);
        std::unique_ptr<Block>& block = objects_[object_id][texel / kBlockTexels];
        if (!block) block = std::make_unique<Block>();  // zeroed
        (*block)[texel % kBlockTexels] += static_cast<float>(seconds);
    }
    pending_.clear();
}

void AttentionAccumulator::erase(std::uint32_t object_id) {
    objects_.erase(object_id);
#ifdef __GLIBC__
    malloc_trim(0);
#endif
}

std::vector<std::uint32_t> AttentionAccumulator::object_ids() const {
    flush();
    std::vector<std::uint32_t> ids;
    for (const auto& [id, blocks] : objects_) ids.push_back(id);
    std::sort(ids.begin(), ids.end());
    return ids;
}

bool AttentionAccumulator::has_object(std::uint32_t object_id) const {
    flush();
    return objects_.count(object_id) > 0;
}

double AttentionAccumulator::texel(std::uint32_t object_id, std::uint32_t texel_id) const {
    flush();
    const auto object = objects_.find(object_id);
    if (object == objects_.end()) return 0.0;
    const auto block = object->second.find(texel_id / kBlockTexels);
    return block == object->second.end() ? 0.0 : (*block->second)[texel_id % kBlockTexels];
}

std::size_t AttentionAccumulator::texels_attended(std::uint32_t object_id) const {
    std::size_t count = 0;
    for_each_texel(object_id, [&](std::uint32_t, double) { ++count; });
    return count;
}

double AttentionAccumulator::object_seconds(std::uint32_t object_id) const {
    double sum = 0;
    for_each_texel(object_id, [&](std::uint32_t, double seconds) { sum += seconds; });
    return sum;
}

std::size_t AttentionAccumulator::bytes() const {
    // A hash node holds its key, value and the next pointer; a bucket is a pointer.
    std::size_t bytes = pending_.size() * 4 * sizeof(void*) + pending_.bucket_count() * sizeof(void*);
    for (const auto& [id, blocks] : objects_) bytes += blocks.size() * (sizeof(Block) + 3 * sizeof(void*)) + blocks.bucket_count() * sizeof(void*);
    return bytes;
}

std::vector<float> AttentionAccumulator::page_image(std::uint32_t object_id, const SceneData& model, std::uint32_t page) const {
    if (page >= model.texel_pages.size()) throw Error(model.source + ": no ID-texture page " + std::to_string(page));
    const TexelPage& p = model.texel_pages[page];
    std::vector<float> image(std::size_t(p.width) * p.height, 0.0f);
    for_each_texel(object_id, [&](std::uint32_t texel, double seconds) {
        if (texel >= p.base && texel - p.base < image.size()) image[texel - p.base] += static_cast<float>(seconds);
    });
    return image;
}

}  // namespace a4d
