// How a camera's 8-bit values encode light: video is gamma-encoded (sRGB for almost every 8-bit
// camera), while blur and exposure act on light itself. Whatever measures edges photometrically
// (tag_edge_refinement.hpp) decodes first.
#pragma once

#include <string>

#include <opencv2/core/mat.hpp>

namespace a4d {

enum class TransferCurve { srgb, linear };

const char* to_string(TransferCurve curve);
// "srgb" or "linear"; throws a4d::Error naming `where` and the choices otherwise.
TransferCurve transfer_curve_named(const std::string& name, const std::string& where);

// An 8-bit single-channel image decoded to linear light: 32-bit float, 0 (black) to 1 (white).
cv::Mat linear_light(const cv::Mat& grey8, TransferCurve curve);

}  // namespace a4d
