#include "attention4d/objects/transfer_curve.hpp"

#include <array>
#include <cmath>
#include <cstdint>

#include "attention4d/core/error.hpp"
#include "attention4d/core/srgb.hpp"

namespace a4d {

const char* to_string(TransferCurve curve) {
    switch (curve) {
    case TransferCurve::srgb: return "srgb";
    case TransferCurve::linear: return "linear";
    }
    return "srgb";
}

TransferCurve transfer_curve_named(const std::string& name, const std::string& where) {
    if (name == "srgb") return TransferCurve::srgb;
    if (name == "linear") return TransferCurve::linear;
    throw Error(where + ": unknown transfer curve \"" + name + "\" (known: srgb, linear)");
}

cv::Mat linear_light(const cv::Mat& grey8, TransferCurve curve) {
    if (grey8.empty() || grey8.type() != CV_8UC1) throw Error("linear light: needs an 8-bit single-channel image");
    std::array<float, 256> table{};
    for (int v = 0; v < 256; ++v) {
        const double c = v / 255.0;
        const double l = curve == TransferCurve::linear ? c : srgb_to_linear(c);
        table[static_cast<std::size_t>(v)] = static_cast<float>(l);
    }
    cv::Mat out(grey8.rows, grey8.cols, CV_32FC1);
    for (int y = 0; y < grey8.rows; ++y) {
        const std::uint8_t* in = grey8.ptr<std::uint8_t>(y);
        float* o = out.ptr<float>(y);
        for (int x = 0; x < grey8.cols; ++x) o[x] = table[in[x]];
    }
    return out;
}

}  // namespace a4d
