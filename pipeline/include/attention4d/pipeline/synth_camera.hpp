// What the synthetic recording's scene camera makes of the rendered world: the demo's Tobii-like
// calibration and mount, and an image formed as a camera forms it. The renderer's colour target
// holds the albedo as the glTF textures store it, sRGB-encoded (R8G8B8A8_UNORM: the bytes go
// through unconverted). Light adds up in linear light, not in encoded values, so the camera model
// decodes the renders first and then, in linear light: motion blur (sub-frames averaged over the
// exposure), the lens (distortion, a small blur, vignetting), the exposure; sensor noise that
// depends on the signal; the camera's sRGB encoding; 8-bit quantization.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "attention4d/core/camera.hpp"
#include "attention4d/engine/id_readback.hpp"
#include "attention4d/core/lens_distortion.hpp"
#include "attention4d/core/srgb.hpp"

namespace a4d {

// The demo's Tobii-like calibration (1920×1080, Brown distortion) scaled to the asked size.
CalibratedCamera synth_scene_camera(std::uint32_t width, std::uint32_t height);

// Glasses → camera as on a Tobii G3: glasses y up and x to the wearer's left, camera y down and
// x right, the camera a little above and in front of the glasses' origin.
Eigen::Isometry3d synth_camera_from_glasses();

// The sensor's noise in linear light, full scale = 1: photon shot noise (variance signal /
// full_well, the electrons a full pixel holds at this gain) and read noise (σ, signal-free).
struct SensorNoise {
    double full_well = 4000;
    double read_noise = 0.0006;
    double sigma(double signal) const;
};

// What the lens and sensor do besides the distortion. Defaults: a small glasses camera.
struct CameraOptics {
    // σ of the lens blur's Gaussian PSF in pixels at 1920 wide, scaled with the image width.
    double lens_blur_px_1080p = 0.65;
    double vignetting = 0.3;  // the gain falls as 1 − vignetting · r⁴ (r = 1 in the corners)
    SensorNoise noise;
};

// The light the sensor gathers over one exposure: sub-frame renders (of the pinhole view),
// decoded from sRGB to linear light and averaged.
class ExposureLight {
public:
    ExposureLight(std::uint32_t width, std::uint32_t height);
    void add(const IdPatch& rendered);  // its colour: the renderer's RGBA8, sRGB-encoded
    void add_rgba(const std::uint8_t* rgba);  // width·height RGBA8 pixels, sRGB-encoded
    std::size_t sub_frames() const { return count_; }
    cv::Mat mean() const;  // CV_32FC3, BGR, linear light

private:
    cv::Mat sum_;
    std::size_t count_ = 0;
};

// How many sub-frames an exposure needs so that averaging them draws a smooth streak rather
// than ghost copies: one per pixel the image moves during it (at least 2 where there is an
// exposure time, at most `most`).
int motion_blur_sub_frames(double image_motion_px, double exposure_s, int most = 32);

// A pinhole camera covering the distorted image (what the renderer draws), and the maps that
// take its pictures through the lens.
class LensRendering {
public:
    explicit LensRendering(const CalibratedCamera& camera, CameraOptics optics = {});
    const PinholeIntrinsics& pinhole() const { return pinhole_; }
    const CameraOptics& optics() const { return optics_; }

    // The exposure's light through the lens into the distorted camera image, blurred by the lens
    // PSF, vignetted, scaled by `exposure`, with the sensor's noise, sRGB-encoded; BGR, 8-bit.
    cv::Mat camera_image(const ExposureLight& light, double exposure, std::mt19937& rng) const;
    // The same for a covered lens: no light, the read noise only.
    cv::Mat dark_image(std::mt19937& rng) const;

private:
    cv::Mat develop(cv::Mat linear, std::mt19937& rng) const;

    CameraOptics optics_;
    std::uint32_t width_, height_;
    PinholeIntrinsics pinhole_;
    cv::Mat map_x_, map_y_;
};

}  // namespace a4d
