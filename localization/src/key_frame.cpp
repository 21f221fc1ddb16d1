#include "attention4d/localization/key_frame.hpp"

#include <cmath>

#include "attention4d/engine/offscreen_renderer.hpp"

namespace a4d {

float grey_of(std::uint32_t rgba) {
    const float r = float(rgba & 0xFF), g = float((rgba >> 8) & 0xFF), b = float((rgba >> 16) & 0xFF);
    return (0.299f * r + 0.587f * g + 0.114f * b) / 255.0f;
}

namespace {
GreyImage grey_image(const IdPatch& patch) {
    GreyImage image;
    image.width = patch.rect.width;
    image.height = patch.rect.height;
    image.pixels.resize(patch.colour.size());
    for (std::size_t i = 0; i < patch.colour.size(); ++i) image.pixels[i] = grey_of(patch.colour[i]);
    return image;
}
}  // namespace

GreyImage render_grey(OffscreenRenderer& renderer, const RenderView& view, const DrawList& draws) {
    RenderView v = view;
    v.colour = true;
    v.cull_back_faces = true;
    return grey_image(renderer.render_full(v, draws));
}

KeyFrame render_key_frame(OffscreenRenderer& renderer, const RenderView& view, const DrawList& draws,
                          const KeyFrameOptions& options) {
    RenderView v = view;
    v.near = options.near;
    v.colour = true;
    v.max_pixel_error = options.max_pixel_error;
    v.cull_back_faces = true;  // what a camera sees
    const IdPatch patch = renderer.render_full(v, draws);
    KeyFrame key;
    key.world_from_camera = view.world_from_camera;
    key.intrinsics = view.intrinsics;
    key.intensity = normalize_illumination(gaussian_blur(grey_image(patch), options.blur_sigma), options.illumination_sigma);
    const std::uint32_t w = key.intensity.width, h = key.intensity.height;
    const std::uint32_t border = std::max<std::uint32_t>(options.border, options.min_gradient > 0 ? 1 : 0);
    for (std::uint32_t y = border; y + border < h; y += options.stride) {
        for (std::uint32_t x = border; x + border < w; x += options.stride) {
            const double z = patch.depth_z[patch.index(x, y)];
            if (!std::isfinite(z)) continue;
            if (options.min_gradient > 0) {
                const float gx = 0.5f * (key.intensity.at(x + 1, y) - key.intensity.at(x - 1, y));
                const float gy = 0.5f * (key.intensity.at(x, y + 1) - key.intensity.at(x, y - 1));
                if (std::sqrt(gx * gx + gy * gy) < options.min_gradient) continue;
            }
            const Eigen::Vector3d point = pixel_direction(view.intrinsics, x, y) * z;
            key.points.points.push_back(point.cast<float>());
            key.points.intensities.push_back(key.intensity.at(x, y));
        }
    }
    return key;
}

}  // namespace a4d
