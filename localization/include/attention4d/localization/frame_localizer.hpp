// The camera pose of one live frame against the map, whatever the method: the C* NID tracker
// (nid_tracker.hpp, the default) or the feature-based baseline (feature_localizer.hpp). The
// pipeline drives either through this interface.
#pragma once

#include <optional>

#include "attention4d/core/camera.hpp"
#include "attention4d/localization/nid.hpp"
#include "attention4d/localization/tracking_result.hpp"

namespace a4d {

// What a localizer carries from one frame to the next: the pose its key frame was rendered at
// (none yet: nullopt) and whether the next frame must render a new one. A resumed run restores
// it, so that it goes on as the run it continues would have.
struct LocalizerState {
    std::optional<Pose> key_frame_pose;
    bool key_frame_due = false;
};

class FrameLocalizer {
public:
    virtual ~FrameLocalizer() = default;

    // `live` is the undistorted grey frame at the localizer's intrinsics; `initial_guess` its
    // camera-to-world pose guess (the IMU filter's prediction, or the last pose).
    virtual TrackingResult track(const GreyImage& live, double time, const Pose& initial_guess) = 0;

    // The state after the last track(); a localizer that keeps none (it renders a key frame for
    // every frame) returns the default.
    virtual LocalizerState state() const { return {}; }
    // Takes a state back (its key frame rendered again at the pose).
    virtual void restore(const LocalizerState& state) { (void)state; }
};

}  // namespace a4d
