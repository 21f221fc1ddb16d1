// The synthetic camera forms images as a camera does: light adds up in linear light (a blurred
// edge's half-way point in light is on the true edge; in encoded values it is not), the output is
// the sRGB encoding of the exposed light, and the sensor's noise grows with the signal.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "attention4d/pipeline/synth_camera.hpp"

namespace a4d {
namespace {

constexpr std::uint32_t kWidth = 256, kHeight = 192;

// A camera without distortion: its image is the pinhole render, shifted by the lens's margin.
CalibratedCamera plain_camera() { return {{200, 200, 127.5, 95.5, 0, kWidth, kHeight}, {}}; }

CameraOptics noiseless(double vignetting = 0) {
    CameraOptics optics;
    optics.vignetting = vignetting;
    optics.noise.full_well = 0;  // no shot noise
    optics.noise.read_noise = 0;
    return optics;
}

// An RGBA8 render of the pinhole view: pixels at columns ≥ `edge` have `bright`, the rest `dark`.
std::vector<std::uint8_t> edge_render(const PinholeIntrinsics& k, std::uint32_t edge, std::uint8_t dark, std::uint8_t bright) {
    std::vector<std::uint8_t> rgba(std::size_t(k.width) * k.height * 4, 255);
    for (std::uint32_t v = 0; v < k.height; ++v)
        for (std::uint32_t u = 0; u < k.width; ++u)
            for (int c = 0; c < 3; ++c) rgba[(std::size_t(v) * k.width + u) * 4 + c] = u >= edge ? bright : dark;
    return rgba;
}

// Where a rising row of values first reaches `level`, linearly between pixel centres.
double crossing(const std::vector<double>& row, double level) {
    for (std::size_t u = 1; u < row.size(); ++u)
        if (row[u - 1] < level && row[u] >= level) return double(u - 1) + (level - row[u - 1]) / (row[u] - row[u - 1]);
    ADD_FAILURE() << "the row never reaches " << level;
    return 0;
}

TEST(SynthCamera, TheSrgbCurveRoundTrips) {
    for (int i = 0; i <= 255; ++i) EXPECT_NEAR(255 * linear_to_srgb(srgb_to_linear(i / 255.0)), i, 1e-9);
    EXPECT_NEAR(srgb_to_linear(0.5), 0.2140, 1e-4);  // the curve's known value: half the code is a fifth of the light
    EXPECT_NEAR(linear_to_srgb(0.5), 0.7354, 1e-4);
}

// An edge that moves 8 pixels during the exposure: averaged in linear light, the streak's 50%
// light is where the edge was at mid-exposure; its half-way code value (what a detector's
// threshold halfway between black and white takes as the edge) lies on the dark side, by as much
// as the sRGB curve predicts.
TEST(SynthCamera, MotionBlurAddsLightNotCodeValues) {
    const CalibratedCamera camera = plain_camera();
    const LensRendering lens(camera, noiseless());
    const PinholeIntrinsics& k = lens.pinhole();
    const double offset = k.cx - camera.intrinsics.cx;  // pinhole column of output column 0
    ExposureLight light(k.width, k.height);
    const int steps = 8;
    const std::uint32_t first_edge = 120;
    for (int s = 0; s < steps; ++s) light.add_rgba(edge_render(k, first_edge + s, 0, 255).data());
    // The boundary of sub-frame s is at column first_edge + s − ½; its mean, in output columns:
    const double true_edge = first_edge - 0.5 + (steps - 1) / 2.0 - offset;
    const double exposure = 0.8;
    std::mt19937 rng(1);
    const cv::Mat image = lens.camera_image(light, exposure, rng);
    ASSERT_EQ(image.cols, int(kWidth));
    std::vector<double> codes, linear;
    for (int u = 0; u < image.cols; ++u) {
        const double code = image.at<cv::Vec3b>(int(kHeight) / 2, u)[1];
        codes.push_back(code);
        linear.push_back(srgb_to_linear(code / 255.0));
    }
    EXPECT_EQ(codes.front(), 0);
    EXPECT_NEAR(codes.back(), 255 * linear_to_srgb(exposure), 1.0);
    const double dark = linear.front(), bright = linear.back();
    const double half_light = crossing(linear, (dark + bright) / 2);
    EXPECT_NEAR(half_light, true_edge, 0.1);
    const double half_code_level = (codes.front() + codes.back()) / 2;
    const double half_code = crossing(codes, half_code_level);
    // The light at the half-way code is srgb_to_linear(½ code) of the bright side's; on the
    // ramp that is this far from its dark end:
    const double predicted = true_edge + steps * (srgb_to_linear(half_code_level / 255) / bright - 0.5);
    EXPECT_LT(half_code, true_edge - 1.5) << "the half-way code value should lie on the dark side";
    EXPECT_NEAR(half_code, predicted, 0.3);
}

// Flat patches come out as the sRGB encoding of albedo × exposure in linear light, within the
// rounding to 8 bits.
TEST(SynthCamera, FlatPatchesFollowTheSrgbCurve) {
    const CalibratedCamera camera = plain_camera();
    const LensRendering lens(camera, noiseless());
    const PinholeIntrinsics& k = lens.pinhole();
    std::mt19937 rng(1);
    for (const int albedo : {10, 50, 128, 200, 250}) {
        for (const double exposure : {1.0, 0.5}) {
            ExposureLight light(k.width, k.height);
            const std::vector<std::uint8_t> flat = edge_render(k, 0, 0, static_cast<std::uint8_t>(albedo));
            light.add_rgba(flat.data());
            const cv::Mat image = lens.camera_image(light, exposure, rng);
            const double expected = 255 * linear_to_srgb(exposure * srgb_to_linear(albedo / 255.0));
            for (const cv::Point at : {cv::Point(5, 5), cv::Point(128, 96), cv::Point(250, 180)})
                EXPECT_NEAR(image.at<cv::Vec3b>(at)[0], expected, 0.5 + 1e-9) << "albedo " << albedo << " × " << exposure;
        }
    }
    // Half the light is not half the code value: 128 at half exposure is 92, not 64.
    ExposureLight light(k.width, k.height);
    light.add_rgba(edge_render(k, 0, 0, 128).data());
    EXPECT_EQ(lens.camera_image(light, 0.5, rng).at<cv::Vec3b>(96, 128)[2], 92);
}

// Shot noise: the noise (in light) grows with the signal as the model says, within what the
// 8-bit rounding adds.
TEST(SynthCamera, SensorNoiseGrowsWithTheSignal) {
    const CalibratedCamera camera = plain_camera();
    CameraOptics optics;
    optics.vignetting = 0;
    const LensRendering lens(camera, optics);
    const PinholeIntrinsics& k = lens.pinhole();
    const std::vector<std::uint8_t> white = edge_render(k, 0, 0, 255);
    std::mt19937 rng(7);
    double previous = 0;
    for (const double signal : {0.01, 0.05, 0.2, 0.5, 0.8}) {
        ExposureLight light(k.width, k.height);
        light.add_rgba(white.data());
        const cv::Mat image = lens.camera_image(light, signal, rng);
        double sum = 0, sum2 = 0;
        std::size_t n = 0;
        for (int v = 20; v < image.rows - 20; ++v)
            for (int u = 20; u < image.cols - 20; ++u)
                for (int c = 0; c < 3; ++c) {
                    const double l = srgb_to_linear(image.at<cv::Vec3b>(v, u)[c] / 255.0);
                    sum += l, sum2 += l * l, ++n;
                }
        const double mean = sum / n, std = std::sqrt(sum2 / n - mean * mean);
        // One code value's step in light at this level, and the rounding's σ (step / √12).
        const double code = 255 * linear_to_srgb(signal);
        const double step = srgb_to_linear((code + 0.5) / 255) - srgb_to_linear((code - 0.5) / 255);
        const double expected = std::hypot(optics.noise.sigma(signal), step / std::sqrt(12.0));
        EXPECT_NEAR(mean, signal, 3 * expected / std::sqrt(double(n)) + step / 2) << "signal " << signal;
        EXPECT_NEAR(std, expected, 0.15 * expected) << "signal " << signal;
        EXPECT_GT(std, previous) << "signal " << signal;
        previous = std;
    }
}

TEST(SynthCamera, TheSubFramesFollowTheImageMotion) {
    EXPECT_EQ(motion_blur_sub_frames(5.0, 0.0), 1);   // no exposure time: one sharp render
    EXPECT_EQ(motion_blur_sub_frames(0.2, 0.008), 2);
    EXPECT_EQ(motion_blur_sub_frames(7.5, 0.008), 9); // a sub-frame per pixel of motion: a streak without gaps
    EXPECT_EQ(motion_blur_sub_frames(400, 0.008), 32);
}

TEST(SynthCamera, ACoveredLensGivesReadNoiseOnly) {
    const LensRendering lens(plain_camera());
    std::mt19937 rng(3);
    const cv::Mat dark = lens.dark_image(rng);
    double most = 0;
    cv::minMaxLoc(dark.reshape(1), nullptr, &most);
    EXPECT_GT(most, 0);  // noise, not black
    EXPECT_LT(cv::mean(dark)[0], 3.0);
}

}  // namespace
}  // namespace a4d
