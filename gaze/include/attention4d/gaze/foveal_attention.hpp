// Foveal attention: instead of crediting only the texel under the gaze ray, each sample's dwell
// is spread as a Gaussian in visual angle around the ray (σ ≈ the eye tracker's accuracy) over
// what the eye can see there. A small ID image is rendered around the ray, so a surface behind
// an occluder receives nothing, and a fixation on an edge is shared between the two sides in
// proportion to the angle each covers.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "attention4d/engine/draw_list.hpp"
#include "attention4d/gaze/attention_texture.hpp"
#include "attention4d/gaze/gaze_hit.hpp"

namespace a4d {

class OffscreenRenderer;

struct FovealWeighting {
    double sigma_deg = 1.0;      // one standard deviation of the Gaussian, degrees of visual angle
    double extent_sigmas = 3.0;  // the window reaches this many σ from the ray (98.9% of the mass)
    std::uint32_t window = 31;   // pixels across the square window (odd: the centre pixel is on the ray)
};

// Throws a4d::Error saying what is wrong with settings no window can be built from.
void validate(const FovealWeighting& weighting);

class FovealSplatter {
public:
    // The draw list's models must have been added to `renderer`. Windows are rendered
    // `windows_per_batch` at a time, side by side, in one submission.
    explicit FovealSplatter(OffscreenRenderer& renderer, FovealWeighting weighting = {}, double near = 0.02,
                            std::uint32_t windows_per_batch = 64);

    // Spreads the weight of every sample that hit something over the texels its window sees;
    // the weight of every other sample is unattributed. `hits` come from GazeHitLookup for the
    // same queries; `weights` are seconds of dwell, one per sample. Over each sample the shares
    // sum to its weight exactly, so the accumulator's books balance.
    void accumulate(std::span<const GazeQuery> queries, std::span<const GazeHit> hits, std::span<const double> weights,
                    const DrawList& draws, AttentionAccumulator& attention);

    // The shares of one batch of samples (for callers that keep their own books), in sample
    // order: shares[i] for sample i, empty when it did not hit.
    std::vector<std::vector<AttentionShare>> shares(std::span<const GazeQuery> queries, std::span<const GazeHit> hits,
                                                    std::span<const double> weights, const DrawList& draws);

    const FovealWeighting& weighting() const { return weighting_; }
    // The Gaussian × solid-angle weight of each window pixel (row-major, zero outside the disc).
    const std::vector<double>& pixel_weights() const { return pixel_weights_; }
    // Angle of a window pixel's ray from the window's centre ray, radians.
    double pixel_angle(std::uint32_t column, std::uint32_t row) const;

private:
    OffscreenRenderer& renderer_;
    FovealWeighting weighting_;
    double near_;
    std::uint32_t windows_per_batch_;
    double focal_ = 1;  // of the window's pinhole camera, pixels
    std::vector<double> pixel_weights_;
};

}  // namespace a4d
