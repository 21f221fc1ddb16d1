// The PNG encoder against an independent decoder (OpenCV's libpng): every pixel back as written,
// whatever the size, including images one pixel wide or high, noise no filter predicts, and
// images large enough to be deflated in several stripes (over 4 MiB of rows).
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "attention4d/engine/png_encoder.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

std::vector<std::uint8_t> test_image(std::uint32_t width, std::uint32_t height, std::mt19937& rng) {
    std::vector<std::uint8_t> rgba(std::size_t(width) * height * 4);
    std::uniform_int_distribution<int> byte(0, 255);
    for (std::size_t i = 0; i < rgba.size(); ++i) {
        // Half smooth gradients (what textures and heatmaps are), half noise.
        const std::size_t pixel = i / 4;
        rgba[i] = (pixel / width) % 2 == 0 ? static_cast<std::uint8_t>(byte(rng)) : static_cast<std::uint8_t>((pixel % width) * 7 + i % 4 * 50);
    }
    return rgba;
}

// Opaque images are written as RGB (colour type 2) where asked, else (and the others) as RGBA.
TEST(PngEncoder, EveryPixelDecodesAsWrittenAtAnySize) {
    std::mt19937 rng(3);
    for (const OpaqueAlpha alpha : {OpaqueAlpha::keep, OpaqueAlpha::drop})
    for (const bool opaque : {false, true})
    for (const auto& [width, height] : std::vector<std::pair<std::uint32_t, std::uint32_t>>{{1, 1}, {1, 37}, {53, 1}, {17, 9}, {640, 480}, {1100, 1000}, {3, 400000}}) {
        std::vector<std::uint8_t> rgba = test_image(width, height, rng);
        if (opaque)
            for (std::size_t i = 3; i < rgba.size(); i += 4) rgba[i] = 255;
        const std::vector<std::uint8_t> png = encode_png_rgba(rgba.data(), width, height, alpha);
        const cv::Mat decoded = cv::imdecode(png, cv::IMREAD_UNCHANGED);
        const bool rgb = opaque && alpha == OpaqueAlpha::drop;
        ASSERT_EQ(decoded.cols, int(width));
        ASSERT_EQ(decoded.rows, int(height));
        ASSERT_EQ(decoded.type(), rgb ? CV_8UC3 : CV_8UC4);
        cv::Mat as_rgba;
        cv::cvtColor(decoded, as_rgba, rgb ? cv::COLOR_BGR2RGBA : cv::COLOR_BGRA2RGBA);
        std::size_t differing = 0;
        for (std::size_t i = 0; i < rgba.size(); ++i) differing += as_rgba.data[i] != rgba[i];
        EXPECT_EQ(differing, 0u) << width << "x" << height << (opaque ? ", opaque" : "") << (rgb ? ", as RGB" : "");
    }
}

TEST(PngEncoder, BadInputIsRefusedAndUnwritableFilesNamed) {
    EXPECT_NE(test::error_message([] { encode_png_rgba(nullptr, 4, 4); }).find("empty"), std::string::npos);
    const std::uint8_t pixel[4] = {1, 2, 3, 4};
    EXPECT_NE(test::error_message([&] { encode_png_rgba(pixel, 0, 1); }).find("empty"), std::string::npos);
    EXPECT_NE(test::error_message([&] { write_png_rgba("/dev/full", pixel, 1, 1); }).find("/dev/full"), std::string::npos);
}

}  // namespace
}  // namespace a4d
