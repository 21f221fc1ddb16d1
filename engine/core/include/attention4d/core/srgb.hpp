// The sRGB transfer curve (IEC 61966-2-1): 8-bit video and base-colour textures hold code values,
// light adds and blurs linearly. Values in [0, 1]; outside, clamped.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace a4d {

inline double srgb_to_linear(double code) {
    code = std::clamp(code, 0.0, 1.0);
    return code <= 0.04045 ? code / 12.92 : std::pow((code + 0.055) / 1.055, 2.4);
}

// A value in [0, 1] as an 8-bit code value, rounded; outside clamped, NaN 0 (damaged files).
inline std::uint32_t code_value(double unit) { return unit >= 0 ? static_cast<std::uint32_t>(std::min(unit, 1.0) * 255.0 + 0.5) : 0u; }

inline double linear_to_srgb(double light) {
    light = std::clamp(light, 0.0, 1.0);
    return light <= 0.0031308 ? 12.92 * light : 1.055 * std::pow(light, 1.0 / 2.4) - 0.055;
}

}  // namespace a4d
