// The sRGB transfer curve (IEC 61966-2-1): 8-bit video and base-colour textures hold code values,
// light adds and blurs linearly. Values in [0, 1]; outside, clamped.
#pragma once

#include <algorithm>
#include <cmath>

namespace a4d {

inline double srgb_to_linear(double code) {
    code = std::clamp(code, 0.0, 1.0);
    return code <= 0.04045 ? code / 12.92 : std::pow((code + 0.055) / 1.055, 2.4);
}

inline double linear_to_srgb(double light) {
    light = std::clamp(light, 0.0, 1.0);
    return light <= 0.0031308 ? 12.92 * light : 1.055 * std::pow(light, 1.0 / 2.4) - 0.055;
}

}  // namespace a4d
