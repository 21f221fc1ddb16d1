// Tag poses on images formed as a camera forms them: the tag board rendered four times finer than
// the sensor, integrated over each pixel, smeared by motion and a lens's point spread in linear
// light, then sRGB-encoded with sensor noise to 8 bits. Edges found in the encoded values lie on
// the dark side of the true edges (the tags look small, the poses too far); fitted in linear light
// they do not. Distances 1–3 m, the error along the camera's ray as a fraction of the distance.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/objects/tag_board_model.hpp"
#include "attention4d/objects/tag_detector.hpp"
#include "attention4d/objects/tag_edge_refinement.hpp"
#include "attention4d/objects/tag_pose.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180;
constexpr int kSupersampling = 4;

struct Exposure {
    double ink = 0.03, paper = 0.8, wall = 0.25;  // linear light of black print, white print, the wall behind
    double motion_px = 0, motion_angle_deg = 0;   // a straight smear during the exposure
    double psf_sigma_px = 0.6;                    // the lens's point spread
    double noise_dn = 1.5;                        // sensor noise, 8-bit steps after encoding
};

// A smear of `length` pixels at `angle`: a normalised line kernel, the line's ends weighed by how
// much of them the length covers.
cv::Mat motion_kernel(double length, double angle_deg) {
    const int half = static_cast<int>(std::ceil(length / 2)) + 1;
    cv::Mat kernel = cv::Mat::zeros(2 * half + 1, 2 * half + 1, CV_32F);
    const int steps = 200;
    const double c = std::cos(angle_deg * kDegree), s = std::sin(angle_deg * kDegree);
    for (int i = 0; i < steps; ++i) {
        const double d = length * ((i + 0.5) / steps - 0.5);
        const double x = half + d * c, y = half + d * s;
        const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
        const double fx = x - x0, fy = y - y0;
        kernel.at<float>(y0, x0) += static_cast<float>((1 - fx) * (1 - fy));
        kernel.at<float>(y0, x0 + 1) += static_cast<float>(fx * (1 - fy));
        kernel.at<float>(y0 + 1, x0) += static_cast<float>((1 - fx) * fy);
        kernel.at<float>(y0 + 1, x0 + 1) += static_cast<float>(fx * fy);
    }
    return kernel / cv::sum(kernel)[0];
}

double srgb_encode(double linear) {
    linear = std::clamp(linear, 0.0, 1.0);
    return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
}

double srgb_decode(double code) { return code <= 0.04045 ? code / 12.92 : std::pow((code + 0.055) / 1.055, 2.4); }

// The 8-bit image a camera would record of `fine` (rendered kSupersampling times finer).
cv::Mat camera_image(const IdPatch& fine, const Exposure& e, std::mt19937& rng) {
    cv::Mat light(static_cast<int>(fine.rect.height), static_cast<int>(fine.rect.width), CV_32F);
    for (std::size_t i = 0; i < fine.colour.size(); ++i) {
        const std::uint32_t rgba = fine.colour[i];
        const double reflectance = srgb_decode((rgba & 0xFF) / 255.0);  // the render holds code values
        light.at<float>(static_cast<int>(i)) =
            static_cast<float>((rgba >> 24) == 0 ? e.wall : e.ink + (e.paper - e.ink) * reflectance);
    }
    cv::Mat pixels;
    cv::resize(light, pixels, cv::Size(light.cols / kSupersampling, light.rows / kSupersampling), 0, 0, cv::INTER_AREA);
    if (e.motion_px > 0) cv::filter2D(pixels, pixels, -1, motion_kernel(e.motion_px, e.motion_angle_deg), cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
    if (e.psf_sigma_px > 0) cv::GaussianBlur(pixels, pixels, cv::Size(0, 0), e.psf_sigma_px, e.psf_sigma_px, cv::BORDER_REPLICATE);
    std::normal_distribution<double> noise(0, e.noise_dn);
    cv::Mat out(pixels.size(), CV_8UC1);
    for (int i = 0; i < static_cast<int>(pixels.total()); ++i) {
        const double value = 255 * srgb_encode(pixels.at<float>(i)) + noise(rng);
        out.at<std::uint8_t>(i) = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
    }
    return out;
}

struct Errors {
    double board_depth = 0;  // signed, fraction of the distance (positive: too far)
    double board_deg = 0;
    double tag_depth_mean = 0, tag_depth_worst = 0;  // single tags (signed mean, worst magnitude)
    int tags = 0;
    bool found = false;
};

Errors pose_errors(const std::vector<TagDetection>& detections, const TagBoardModel& board, const CalibratedCamera& camera,
                   const Pose& camera_from_board) {
    Errors e;
    const auto pose = estimate_board_pose(detections, board.layout, camera);
    if (!pose || pose->tags_used != 4) return e;
    e.found = true;
    const double truth = camera_from_board.translation().norm();
    e.board_depth = (pose->camera_from_tag.translation().norm() - truth) / truth;
    e.board_deg = Eigen::AngleAxisd(pose->camera_from_tag.linear().transpose() * camera_from_board.linear()).angle() / kDegree;
    for (const TagDetection& d : detections) {
        const Pose truth_tag = camera_from_board * board.layout.board_from_tag.at(d.id);
        const TagPose single = estimate_tag_pose(d, camera, board.layout.tag_size);
        const double error = (single.camera_from_tag.translation().norm() - truth_tag.translation().norm()) / truth_tag.translation().norm();
        e.tag_depth_mean += error;
        e.tag_depth_worst = std::max(e.tag_depth_worst, std::abs(error));
        ++e.tags;
    }
    e.tag_depth_mean /= std::max(e.tags, 1);
    return e;
}

using BlurredSrgbBoard = test::RenderingTest;

TEST_F(BlurredSrgbBoard, DepthIsUnbiasedWithin0p3PercentFrom1To3Metres) {
    const TagFamily family("tag36h11");
    // Tags of 0.24 m, as on a carried board.
    const TagBoardModel board = make_tag_board_model(family, 0.6);
    DrawInstance instance;
    instance.model = renderer_->add_model(board.model);
    // A 640 × 360 scene camera.
    const CalibratedCamera camera{{500, 500, 319.5, 179.5, 0, 640, 360}, {}};
    RenderView view;
    view.intrinsics = {500.0 * kSupersampling, 500.0 * kSupersampling, 319.5 * kSupersampling + 1.5, 179.5 * kSupersampling + 1.5, 0,
                       640 * kSupersampling, 360 * kSupersampling};
    view.colour = true;
    TagDetectorOptions old_options;
    old_options.linear_edges = false;
    const TagDetector detector, libapriltag_only(old_options);
    std::mt19937 rng(11);
    double worst_new = 0, worst_new_tag = 0, worst_deg = 0, sum_old = 0, sum_new = 0;
    int poses = 0;
    const double distances[] = {1.0, 1.4, 1.8, 2.2, 2.6, 3.0};
    for (int k = 0; k < 6; ++k) {
        const double z = distances[k];
        Pose camera_from_board = Pose::Identity();
        camera_from_board.linear() = (Eigen::AngleAxisd((k % 2 ? 1 : -1) * (12 + 5 * k) * kDegree, Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd((-12 + 5 * k) * kDegree, Eigen::Vector3d::UnitX()))
                                         .toRotationMatrix();
        camera_from_board.translation() = Eigen::Vector3d((k % 3 - 1) * 0.06 * z, (k % 2 ? 0.03 : -0.03) * z, z);
        instance.world_from_model = camera_from_board;
        const IdPatch fine = renderer_->render_full(view, {instance});
        Exposure exposure;
        exposure.motion_px = 2.0 + 0.6 * k;
        exposure.motion_angle_deg = 25.0 * k;
        exposure.paper = 0.85 - 0.06 * k;  // exposure drift
        const cv::Mat image = camera_image(fine, exposure, rng);
        const auto found = detector.detect(image);
        const auto found_old = libapriltag_only.detect(image);
        ASSERT_EQ(found.size(), 4u) << "at " << z << " m";
        ASSERT_EQ(found_old.size(), 4u) << "at " << z << " m";
        for (const TagDetection& d : found) EXPECT_TRUE(d.linear_edges) << "tag " << d.id << " at " << z << " m";
        const Errors now = pose_errors(found, board, camera, camera_from_board);
        const Errors old = pose_errors(found_old, board, camera, camera_from_board);
        ASSERT_TRUE(now.found && old.found);
        std::printf("%.1f m, smear %.1f px: board depth %+.2f %% (libapriltag alone %+.2f %%), %.2f deg; single tags mean %+.2f %% "
                    "worst %.2f %% (alone: mean %+.2f %%)\n",
                    z, exposure.motion_px, 100 * now.board_depth, 100 * old.board_depth, now.board_deg, 100 * now.tag_depth_mean,
                    100 * now.tag_depth_worst, 100 * old.tag_depth_mean);
        worst_new = std::max(worst_new, std::abs(now.board_depth));
        worst_new_tag = std::max(worst_new_tag, now.tag_depth_worst);
        worst_deg = std::max(worst_deg, now.board_deg);
        sum_old += old.board_depth;
        sum_new += now.board_depth;
        ++poses;
    }
    std::printf("board depth: worst %.3f %% (mean %+.3f %%; libapriltag alone mean %+.3f %%); single tags worst %.3f %%; worst rotation %.2f deg\n",
                100 * worst_new, 100 * sum_new / poses, 100 * sum_old / poses, 100 * worst_new_tag, worst_deg);
    // The board (16 corners) and every tag alone (a carried board often shows one).
    EXPECT_LT(worst_new, 0.003);
    EXPECT_LT(worst_new_tag, 0.0035);
    EXPECT_LT(worst_deg, 0.5);
    // The images show the bias this fixes: edges in encoded values put the board too far.
    EXPECT_GT(sum_old / poses, 0.005);
}

TEST(LinearLight, SrgbDecodingFollowsTheStandardCurve) {
    cv::Mat grey(1, 256, CV_8UC1);
    for (int v = 0; v < 256; ++v) grey.at<std::uint8_t>(v) = static_cast<std::uint8_t>(v);
    const cv::Mat srgb = linear_light(grey, TransferCurve::srgb), linear = linear_light(grey, TransferCurve::linear);
    EXPECT_FLOAT_EQ(srgb.at<float>(0), 0.0f);
    EXPECT_FLOAT_EQ(srgb.at<float>(255), 1.0f);
    EXPECT_NEAR(srgb.at<float>(128), 0.2158605, 1e-6);  // mid-grey code is a fifth of the light
    EXPECT_NEAR(srgb.at<float>(10), 10 / 255.0 / 12.92, 1e-7);  // the linear toe
    EXPECT_NEAR(linear.at<float>(128), 128 / 255.0, 1e-7);
    EXPECT_EQ(transfer_curve_named("linear", "here"), TransferCurve::linear);
    EXPECT_THROW(transfer_curve_named("gamma", "here"), Error);
}

}  // namespace
}  // namespace a4d
