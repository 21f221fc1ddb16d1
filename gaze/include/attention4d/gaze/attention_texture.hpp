// Attention accumulated on each object's ID texture: per texel, the seconds of gaze that hit it
// (hit counting as in the paper, each sample weighted by its duration). Sparse, since a session
// looks at a small part of a map; pages of it can be read out as images.
#pragma once

#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "attention4d/engine/scene_data.hpp"
#include "attention4d/gaze/gaze_hit.hpp"

namespace a4d {

// One share of a sample's dwell: the seconds credited to one texel of one object.
struct AttentionShare {
    std::uint32_t object_id = 0;
    std::uint32_t texel = 0;
    double seconds = 0;
};

class AttentionAccumulator {
public:
    // Hit counting: adds `weight` (seconds of dwell) to the texel a hit names; non-hits add
    // nothing and are counted as unattributed weight, so the books always balance.
    void add(const GazeHit& hit, double weight);
    // A sample's dwell already divided among texels (foveal weighting).
    void add_shares(std::span<const AttentionShare> shares);
    // A sample's dwell that lands on nothing.
    void add_unattributed(double weight) { unattributed_ += weight; }

    double attributed() const { return attributed_; }      // sum over all texels of all objects
    double unattributed() const { return unattributed_; }  // weight of samples that hit nothing
    // Per object id: texel id → seconds.
    const std::unordered_map<std::uint32_t, std::unordered_map<std::uint32_t, double>>& objects() const { return objects_; }
    double texel(std::uint32_t object_id, std::uint32_t texel_id) const;

    // One page of an object's ID texture as a row-major image (width × height of the page).
    std::vector<float> page_image(std::uint32_t object_id, const SceneData& model, std::uint32_t page) const;

private:
    std::unordered_map<std::uint32_t, std::unordered_map<std::uint32_t, double>> objects_;
    double attributed_ = 0, unattributed_ = 0;
};

}  // namespace a4d
