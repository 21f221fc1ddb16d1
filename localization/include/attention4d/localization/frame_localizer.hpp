// The camera pose of one live frame against the map, whatever the method: the C* NID tracker
// (nid_tracker.hpp, the default) or the feature-based baseline (feature_localizer.hpp). The
// pipeline drives either through this interface.
#pragma once

#include "attention4d/engine/camera.hpp"
#include "attention4d/localization/nid.hpp"
#include "attention4d/localization/tracking_result.hpp"

namespace a4d {

class FrameLocalizer {
public:
    virtual ~FrameLocalizer() = default;

    // `live` is the undistorted grey frame at the localizer's intrinsics; `initial_guess` its
    // camera-to-world pose guess (the IMU filter's prediction, or the last pose).
    virtual TrackingResult track(const GreyImage& live, double time, const Pose& initial_guess) = 0;
};

}  // namespace a4d
