// A scene-camera frame made ready for tracking: undistorted to the pinhole model the renderer
// uses (OpenCV's Brown model with 5 coefficients, or the rational model with 8), made grey.
#pragma once

#include <cstdint>
#include <vector>

#include "attention4d/core/camera.hpp"
#include "attention4d/core/lens_distortion.hpp"
#include "attention4d/localization/nid.hpp"

namespace a4d {

// Undistorts frames from one camera into `target` intrinsics; the remap tables are built once.
class LiveFrameUndistorter {
public:
    LiveFrameUndistorter(const CalibratedCamera& camera, const PinholeIntrinsics& target);
    ~LiveFrameUndistorter();
    LiveFrameUndistorter(const LiveFrameUndistorter&) = delete;
    LiveFrameUndistorter& operator=(const LiveFrameUndistorter&) = delete;

    // An 8-bit frame (1 channel grey, 3 channels BGR as OpenCV decodes video, or 4 channels
    // RGBA), row-major with `stride` bytes per row → the grey, undistorted frame in [0, 1].
    GreyImage undistort(const std::uint8_t* pixels, std::uint32_t width, std::uint32_t height, int channels,
                        std::size_t stride) const;
    // A grey frame in [0, 1] at the camera's size → undistorted.
    GreyImage undistort(const GreyImage& distorted) const;

    const PinholeIntrinsics& target() const { return target_; }

private:
    struct Maps;
    CalibratedCamera camera_;
    PinholeIntrinsics target_;
    Maps* maps_;
};

}  // namespace a4d
