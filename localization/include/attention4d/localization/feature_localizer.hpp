// The baseline the paper compares against (Paletta et al. 2013, "3D attention: measurement of
// visual saliency using eye tracking glasses"): indirect, feature-based localization. A key frame
// is rendered from the map at a known pose (colour and depth); ORB features of the key frame and
// of the live frame are matched (Hamming distance, Lowe's ratio test); the matched key features,
// back-projected with their rendered depth, are 3D points of the map, and PnP in RANSAC on the
// live features' pixels gives the live frame's pose, refined by Levenberg–Marquardt on the
// inliers. Where C* (nid_tracker.hpp) aligns every pixel's intensity directly, this uses only
// the corners both images agree on — the comparison the paper draws.
//
// A key frame is rendered at every guess (measured better than keeping it while the guess stays
// near, see the config); with the keeping policy, a frame lost against a stale key frame is
// tried once more against one rendered at the guess.
// A frame is lost when too few matches agree on one pose; there is no recovery search.
//
// Quality: `overlap` is the inlier share of the ratio-test matches. `final_nid` stays 0 (no NID
// is computed: the measurement-noise model then treats the pose as well tracked and scales its
// sigmas by the overlap alone); `iterations` and `evaluations` stay 0 (OpenCV's RANSAC and LM do
// not report theirs).
#pragma once

#include <cstddef>
#include <memory>

#include "attention4d/core/camera.hpp"
#include "attention4d/engine/draw_list.hpp"
#include "attention4d/localization/frame_localizer.hpp"

namespace a4d {

class Context;
class OffscreenRenderer;

struct FeatureLocalizerConfig {
    // ORB (OpenCV's defaults except the feature count, chosen for 320×240 tracking frames).
    int features = 1500;
    float scale_factor = 1.2f;
    int levels = 8;
    int fast_threshold = 20;
    double ratio = 0.8;  // Lowe's test: best Hamming distance below this share of the second best
    // RANSAC on the minimal P3P sets, then LM on the inliers.
    double reprojection_error = 2.0;  // pixels of the tracking frame
    int ransac_iterations = 300;
    double ransac_confidence = 0.999;
    int min_inliers = 20;  // fewer: lost
    // A key feature is used only where the rendered depth is smooth around it: at an occlusion
    // edge the corner's depth is either surface's, and half of them would be wrong.
    double max_relative_depth_step = 0.05;
    double near = 0.05;  // of the key-frame render, metres
    // Key-frame policy: a key frame rendered at every guess (the default), or kept while the
    // guess stays within a distance and angle of its pose, as NidTracker keeps them. On the
    // end-to-end test's 3 s walk (tests/apps/process_test.cpp, 320×240 from a 640×480 MP4) every
    // frame: mean 6.5 mm, worst 14.9 mm from the truth; kept within 10 cm / 5°: mean 38 mm,
    // worst 268 mm — the live frame then shares fewer corners, seen at other scales, with the
    // key frame, and the pose jumps from frame to frame.
    bool key_frame_every_frame = true;
    double key_frame_distance = 0.10;                         // metres
    double key_frame_angle = 5.0 * 3.14159265358979 / 180.0;  // radians
};

class FeatureLocalizer : public FrameLocalizer {
public:
    // The same inputs as NidTracker, so the two are interchangeable (the context is not needed:
    // the renderer does the GPU work).
    FeatureLocalizer(Context& context, OffscreenRenderer& renderer, DrawList map, PinholeIntrinsics intrinsics,
                     FeatureLocalizerConfig config = {});
    ~FeatureLocalizer() override;

    TrackingResult track(const GreyImage& live, double time, const Pose& initial_guess) override;

    const FeatureLocalizerConfig& config() const { return config_; }
    std::size_t key_frames_rendered() const { return key_frames_rendered_; }

private:
    struct KeyFeatures;  // the key frame's ORB features and their map points (OpenCV types)
    void render_key_frame_at(const Pose& pose);
    TrackingResult localize_against_key_frame(const GreyImage& live);

    OffscreenRenderer& renderer_;
    DrawList map_;
    PinholeIntrinsics intrinsics_;
    FeatureLocalizerConfig config_;
    std::unique_ptr<KeyFeatures> key_;
    std::size_t key_frames_rendered_ = 0;
};

}  // namespace a4d
