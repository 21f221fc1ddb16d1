// C* direct tracking: the live frame's pose is found by minimizing NID against a key frame
// rendered from the map at a known pose, with Ceres' BFGS line search on a left SE(3) increment
// and coarse-to-fine over an image pyramid. Key frames are re-rendered when the tracked pose
// leaves the key frame's neighbourhood.
//
// Loss: a frame is lost when its final NID is far above the key frame's NID against its own
// image (what a perfect match scores), or above an absolute bound no true match of a textured
// scene reaches (a key frame of a bland view scores high against itself, and the relative test
// alone would pass nearly anything there), or too few key pixels land in it.
//
// Recovery: a lost frame is tried again from a search over perturbations of the guess (the last
// good pose or the IMU's), bounded: every start is first solved on the coarsest level alone
// (a quarter of the pixels with two levels), and only the best few go on to the finer levels; the search
// stops at a budget of evaluations a frame (counted at full resolution: a coarse evaluation is a
// fraction of one). A search that fails waits before the next: 1, 2, 4, then 8 frames — the IMU
// (or the last pose) carries the guess meanwhile, and a plain attempt is still made on every frame.
//
// Live frames come undistorted to the tracker's intrinsics (LiveFrameUndistorter) and grey.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "attention4d/core/camera.hpp"
#include "attention4d/engine/draw_list.hpp"
#include "attention4d/localization/frame_localizer.hpp"
#include "attention4d/localization/key_frame.hpp"
#include "attention4d/localization/nid.hpp"
#include "attention4d/localization/nid_evaluator.hpp"

namespace a4d {

class Context;
class OffscreenRenderer;

struct NidTrackerConfig {
    int bins = 16;
    std::optional<NidKernel> kernel;  // where NID is computed (nid_evaluator.hpp); none: the device's default
    int pyramid_levels = 2;           // level 0 is full resolution; each level halves the size
    double blur_sigma = 0.0;          // Gaussian blur of key and live frames at every level (pixels)
    // normalize_illumination() of key and live frames (full-resolution pixels; 0: off). Measured
    // on re-lit renders: 8 px loses the basin, 16 px most of it, 32 px converges everywhere
    // (worst 3.1 mm instead of 10.7 mm without).
    double illumination_sigma = 32;
    int max_iterations = 30;          // per solve
    int max_rounds = 1;               // solves per level, each re-centred on the last result
    double converged_step = 1e-4;     // a round moving less than this (m / rad) ends the level
    // Relative change of the NID that ends a solve, at full resolution and on the coarser levels
    // (which only have to bring the pose into the full level's basin). On the end-to-end test's
    // 3 s walk at 320×240: 1e-6 everywhere took 16 + 15 evaluations per frame (coarse + full),
    // 1e-4 / 1e-5 take 5.4 + 9.7 with the same accuracy (mean 1.26 mm, worst 2.88 mm vs 1.18 /
    // 3.57 mm); 1e-4 at full resolution doubled the error.
    double function_tolerance = 1e-5;
    double coarse_function_tolerance = 1e-4;
    // ... and in the recovery search, on every level: from 34 cm / 14° off with the looser ones the
    // search settled 4 cm from the truth (NID 0.778), with 1e-6 1.0 mm (NID 0.727).
    double recovery_function_tolerance = 1e-6;
    double gradient_tolerance = 1e-10;
    double parameter_tolerance = 1e-6;
    bool equalize = true;             // histogram-equalize key and live intensities (monotone invariance)
    // Key-frame policy: re-render when the pose moved this far from the key frame's pose.
    double key_frame_distance = 0.10;        // metres
    double key_frame_angle = 5.0 * 3.14159265358979 / 180.0;  // radians
    double min_overlap = 0.6;                 // below this share of key pixels in view: new key frame next time
    double lost_overlap = 0.3;                // below this: lost
    double lost_nid_margin = 0.25;            // final NID this far above the key frame's own: lost
    // ... or above this, whatever the key frame's own: with 16 equalized bins, NID of unrelated
    // images is ~0.99; a true match on real footage scores 0.86–0.87 where a wrong pose beside it
    // scored 0.96–0.98 and passed the relative test.
    double lost_nid_absolute = 0.95;
    // Recovery after loss: the guess perturbed by ± these along each axis (12 more starts).
    bool recover = true;
    double recovery_translation = 0.06;       // metres
    double recovery_rotation = 3.5 * 3.14159265358979 / 180.0;  // radians
    int recovery_refined = 2;                 // starts taken on from the coarsest level to the finer ones
    double recovery_budget = 80;              // evaluations a frame for the search (full-resolution equivalents)
    int recovery_max_wait = 8;                // frames a failed search waits at most before the next
    KeyFrameOptions key_frame;
};

class NidTracker : public FrameLocalizer {
public:
    NidTracker(Context& context, OffscreenRenderer& renderer, DrawList map, PinholeIntrinsics intrinsics,
               NidTrackerConfig config = {});
    ~NidTracker() override;

    // `live` is the undistorted grey frame at the tracker's intrinsics; `initial_guess` its
    // camera-to-world pose guess (the IMU filter's prediction, or the last pose).
    TrackingResult track(const GreyImage& live, double time, const Pose& initial_guess) override;
    LocalizerState state() const override;
    void restore(const LocalizerState& state) override;

    const NidTrackerConfig& config() const { return config_; }
    std::size_t key_frames_rendered() const { return key_frames_rendered_; }

private:
    struct Level;
    void render_key_frame_at(const Pose& pose);
    // One tracking attempt from a guess against the current key frame, coarse to fine; `levels`:
    // how many of the coarsest levels to solve (all: the whole pyramid; fewer: the result is the
    // pose and NID of the finest level solved). `cost`, when given, gets what the attempt cost
    // (full-resolution equivalents).
    // `searching`: a start of the recovery search (solved to recovery_function_tolerance).
    TrackingResult track_from(const std::vector<GreyImage>& pyramid, const Pose& guess, bool searching = false, double* cost = nullptr,
                              int levels = 1 << 30);
    // The recovery search around `guess`, within what is left of this frame's recovery budget.
    TrackingResult search(const std::vector<GreyImage>& pyramid, const Pose& guess);


    OffscreenRenderer& renderer_;
    DrawList map_;
    PinholeIntrinsics intrinsics_;
    NidTrackerConfig config_;
    std::vector<std::unique_ptr<Level>> levels_;
    Pose key_pose_ = Pose::Identity();
    bool has_key_frame_ = false;
    bool key_frame_due_ = false;       // the last frame saw too little of the key frame
    double key_frame_self_nid_ = 0.0;  // the key frame's NID against its own image
    std::size_t key_frames_rendered_ = 0;
    // The recovery budget of the frame at budget_time_, and the wait after a failed search.
    double budget_time_ = -1e300, budget_spent_ = 0;
    std::uint64_t frame_count_ = 0, next_search_frame_ = 0;
    int recovery_wait_ = 0;
};

// Half-size image by 2×2 box averaging (the pyramid's step).
GreyImage half_size(const GreyImage& image);
// Intrinsics of the half-size image (pixel centres at integers: c' = (c − 0.5) / 2).
PinholeIntrinsics half_size(const PinholeIntrinsics& intrinsics);

}  // namespace a4d
