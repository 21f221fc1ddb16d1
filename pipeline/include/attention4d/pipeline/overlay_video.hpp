// overlay.mp4, for checking a run by eye (the paper's Fig. 1): the scene video with, on each
// frame, what the ID pass sees at the tracked pose tinted by category (map, object, human, …),
// the frame's gaze samples as circles (green: hit, red: miss, grey: no gaze or no pose) and the
// label of what the latest one hit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "attention4d/core/lens_distortion.hpp"
#include "attention4d/objects/object_scene.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"

namespace a4d {
class OffscreenRenderer;
}

namespace a4d {

struct OverlaySample {
    double time = 0;
    float x = 0, y = 0;  // pixel in the distorted scene image
    std::uint8_t status = 0;  // GazeStatus
    std::string label;        // "object / aoi" of a hit
};

// Re-reads `video` (frame times: its timestamps, or `frame_times` when given) and writes
// `path`. `tracked` holds the tracked frames' poses by time; frames without one are drawn
// untinted with "lost". Throws a4d::Error naming the file when it cannot be written.
void write_overlay_video(const std::string& video, const std::vector<double>& frame_times, const std::string& path,
                         const CalibratedCamera& camera, const PinholeIntrinsics& render_intrinsics, const Trajectory& tracked,
                         const ObjectScene& scene, OffscreenRenderer& renderer, const std::vector<OverlaySample>& samples);

}  // namespace a4d
