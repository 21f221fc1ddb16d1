#include "attention4d/localization/blank_frame.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace a4d {

bool is_blank_frame(const GreyImage& frame, double min_spread) {
    if (frame.pixels.empty()) return true;
    std::array<std::uint64_t, 256> histogram{};
    for (const float v : frame.pixels) {
        const float clamped = std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f;
        ++histogram[static_cast<std::size_t>(std::lround(clamped * 255.0f))];
    }
    // The 2nd and the 98th percentile.
    const auto percentile = [&](double share) {
        const auto wanted = static_cast<std::uint64_t>(share * static_cast<double>(frame.pixels.size()));
        std::uint64_t seen = 0;
        for (std::size_t level = 0; level < histogram.size(); ++level) {
            seen += histogram[level];
            if (seen > wanted) return static_cast<double>(level) / 255.0;
        }
        return 1.0;
    };
    return percentile(0.98) - percentile(0.02) < min_spread;
}

}  // namespace a4d
