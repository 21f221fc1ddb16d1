// What the synthetic recording's scene camera makes of the rendered world: the demo's Tobii-like
// calibration and mount, and an image that differs from the map's albedo as a real camera's does
// — motion blur over the exposure, the lens distortion, vignetting, exposure drift, sensor noise.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "attention4d/core/camera.hpp"
#include "attention4d/engine/id_readback.hpp"
#include "attention4d/core/lens_distortion.hpp"

namespace a4d {

// The demo's Tobii-like calibration (1920×1080, Brown distortion) scaled to the asked size.
CalibratedCamera synth_scene_camera(std::uint32_t width, std::uint32_t height);

// Glasses → camera as on a Tobii G3: glasses y up and x to the wearer's left, camera y down and
// x right, the camera a little above and in front of the glasses' origin.
Eigen::Isometry3d synth_camera_from_glasses();

// A pinhole camera covering the distorted image (what the renderer draws), and the maps that
// take its pictures through the lens.
class LensRendering {
public:
    explicit LensRendering(const CalibratedCamera& camera);
    const PinholeIntrinsics& pinhole() const { return pinhole_; }

    // Averages sub-frame renders (the exposure's motion blur: one is none) into the distorted
    // camera image, vignetted (to 70% in the corners), scaled by `exposure` and with sensor noise
    // (σ = 2 of 255); BGR, 8-bit, the values linear in light (no gamma encoding: objects.json
    // tells a4d process so, "transfer": "linear").
    cv::Mat camera_image(const std::vector<IdPatch>& sub_frames, double exposure, std::mt19937& rng) const;

private:
    PinholeIntrinsics pinhole_;
    cv::Mat map_x_, map_y_;
};

}  // namespace a4d
