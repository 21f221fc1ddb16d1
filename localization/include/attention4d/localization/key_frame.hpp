// A key frame for direct tracking: rendered by the engine at a known pose, its intensity image
// and the pixels (with depth) used as 3D points.
#pragma once

#include <cstdint>

#include "attention4d/core/camera.hpp"
#include "attention4d/engine/draw_list.hpp"
#include "attention4d/engine/id_renderer.hpp"
#include "attention4d/localization/nid.hpp"

namespace a4d {

class OffscreenRenderer;

struct KeyFrame {
    Pose world_from_camera = Pose::Identity();
    PinholeIntrinsics intrinsics;
    GreyImage intensity;      // the rendered colour as grey, [0, 1]
    KeyFramePoints points;    // the tracking pixels, back-projected with the rendered depth
};

struct KeyFrameOptions {
    double near = 0.05;
    // Pixels used: every `stride`-th pixel with depth, keeping those whose intensity gradient
    // (central differences, per pixel) is at least `min_gradient`; 0 keeps all with depth.
    std::uint32_t stride = 1;
    float min_gradient = 0.0f;
    std::uint32_t border = 0;  // pixels this close to the image border are left out
    double blur_sigma = 0.0;   // Gaussian blur of the intensities before they are sampled (pixels)
    double illumination_sigma = 0.0;  // normalize_illumination() before sampling (pixels; 0: off)
    // Large maps are drawn from their simplified nodes where these are within this many pixels
    // of the full mesh (RenderView::max_pixel_error): a key frame needs the image, not the
    // triangles, and half a pixel is below what the key frame's blur already smooths.
    double max_pixel_error = 0.5;
};

// Rec. 601 luma of an RGBA8 pixel (R in the low byte), in [0, 1].
float grey_of(std::uint32_t rgba);

KeyFrame render_key_frame(OffscreenRenderer& renderer, const RenderView& view, const DrawList& draws,
                          const KeyFrameOptions& options = {});

// The grey image of a rendered view (a "live" frame from the map, for tests and synthesis).
GreyImage render_grey(OffscreenRenderer& renderer, const RenderView& view, const DrawList& draws);

}  // namespace a4d
