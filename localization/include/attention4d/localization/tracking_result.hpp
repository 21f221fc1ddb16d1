// What a localizer says about one live frame: its pose, whether to trust it, and how well it fit.
#pragma once

#include "attention4d/core/camera.hpp"
#include "attention4d/localization/visual_measurement.hpp"

namespace a4d {

enum class TrackingStatus { tracked, lost };

struct TrackingResult {
    double time = 0;  // the frame's time, as given
    TrackingStatus status = TrackingStatus::lost;
    bool recovered = false;  // lost from the guess, found by the recovery search
    Pose world_from_camera = Pose::Identity();
    TrackingQuality quality;
    bool new_key_frame = false;
    int evaluations = 0;  // NID + gradient evaluations over all levels (the NID tracker)
};

}  // namespace a4d
