// Attention accumulated on each object's ID texture: per texel, the seconds of gaze that hit it
// (hit counting as in the paper, each sample weighted by its duration).
//
// Held as 32-bit floats (what the TIFF pages hold) in blocks of neighbouring texel ids, a block
// allocated when gaze first reaches it: at most 4 bytes a texel of the models' ID textures,
// however long the recording. A hash entry a texel (40 bytes or more) grew with the recording
// without bound: on a minified texture the gaze's pixels fall on a sparse lattice of texels
// that head motion keeps filling in (a 10-minute walk of the demo room: 9 M entries, 313 MB).
// Shares are summed in double precision first and added to the floats in batches, so that a
// texel's total does not lose the small shares a foveal window gives it.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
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

    double attributed() const { return attributed_; }      // sum over all shares, in double precision
    double unattributed() const { return unattributed_; }  // weight of samples that hit nothing
    // The objects with attention on any texel, in increasing id.
    std::vector<std::uint32_t> object_ids() const;
    bool has_object(std::uint32_t object_id) const;
    double texel(std::uint32_t object_id, std::uint32_t texel_id) const;
    // Every texel of the object with attention: f(texel id, seconds), in increasing texel id
    // within a block, blocks in no particular order.
    template <class F>
    void for_each_texel(std::uint32_t object_id, F&& f) const {
        flush();
        const auto object = objects_.find(object_id);
        if (object == objects_.end()) return;
        for (const auto& [block, seconds] : object->second) {
            for (std::uint32_t i = 0; i < kBlockTexels; ++i)
                if ((*seconds)[i] != 0) f(block * kBlockTexels + i, double((*seconds)[i]));
        }
    }
    // The same visit, then the object gone from the store and its blocks handed back (for the
    // outputs at the end of a run, which then do not hold it beside the pages made from it).
    template <class F>
    void take_each_texel(std::uint32_t object_id, F&& f) {
        for_each_texel(object_id, f);
        erase(object_id);
    }
    // How many texels of the object have attention, and what they add up to.
    std::size_t texels_attended(std::uint32_t object_id) const;
    double object_seconds(std::uint32_t object_id) const;
    // Bytes the store holds (blocks, their index, the shares not yet added).
    std::size_t bytes() const;

    // One page of an object's ID texture as a row-major image (width × height of the page).
    std::vector<float> page_image(std::uint32_t object_id, const SceneData& model, std::uint32_t page) const;

private:
    static constexpr std::uint32_t kBlockTexels = 4096;
    // Distinct texels summed in double before they go to the floats (~6 MB): a flush every
    // 100–200 samples of foveal attention, so a texel's float takes a rounding at most that often.
    static constexpr std::size_t kPendingTexels = std::size_t(1) << 17;
    using Block = std::array<float, kBlockTexels>;
    void flush() const;
    // The object's index gone, and the freed blocks handed back to the system: 16 KB blocks
    // come from the heap, where freed memory stays resident, and the pages made from them
    // would count on top of it.
    void erase(std::uint32_t object_id);

    // Readers see every share: they add what is pending first, hence mutable.
    mutable std::unordered_map<std::uint64_t, double> pending_;  // object id << 32 | texel → seconds
    mutable std::unordered_map<std::uint32_t, std::unordered_map<std::uint32_t, std::unique_ptr<Block>>> objects_;  // id → block → texels
    double attributed_ = 0, unattributed_ = 0;
};

}  // namespace a4d
