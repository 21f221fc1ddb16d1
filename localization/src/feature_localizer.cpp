#include "attention4d/localization/feature_localizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/features2d.hpp>

#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/localization/key_frame.hpp"

namespace a4d {

struct FeatureLocalizer::KeyFeatures {
    Pose world_from_camera = Pose::Identity();
    cv::Mat descriptors;                   // one row per usable key feature
    std::vector<cv::Point3f> world_points;  // the same rows' map points
};

namespace {

cv::Mat to_grey8(const GreyImage& image) {
    cv::Mat out(static_cast<int>(image.height), static_cast<int>(image.width), CV_8UC1);
    for (std::uint32_t y = 0; y < image.height; ++y) {
        auto* row = out.ptr<std::uint8_t>(static_cast<int>(y));
        for (std::uint32_t x = 0; x < image.width; ++x) row[x] = cv::saturate_cast<std::uint8_t>(image.at(x, y) * 255.0f);
    }
    return out;
}

cv::Matx33d camera_matrix(const PinholeIntrinsics& k) { return {k.fx, k.skew, k.cx, 0, k.fy, k.cy, 0, 0, 1}; }

// Camera-frame depth at a sub-pixel position: bilinear in inverse depth (exact on a plane, whose
// 1/z is affine in the image). Nothing where a neighbour has no depth or the depth jumps.
std::optional<double> smooth_depth(const IdPatch& patch, double u, double v, double max_relative_step) {
    const int x0 = static_cast<int>(std::floor(u)), y0 = static_cast<int>(std::floor(v));
    if (x0 < 1 || y0 < 1 || x0 + 2 >= int(patch.rect.width) || y0 + 2 >= int(patch.rect.height)) return std::nullopt;
    double lowest = std::numeric_limits<double>::infinity(), highest = 0;
    for (int y = y0 - 1; y <= y0 + 2; ++y) {
        for (int x = x0 - 1; x <= x0 + 2; ++x) {
            const double z = patch.depth_z[patch.index(std::uint32_t(x), std::uint32_t(y))];
            if (!std::isfinite(z)) return std::nullopt;
            lowest = std::min(lowest, z);
            highest = std::max(highest, z);
        }
    }
    if (highest - lowest > max_relative_step * lowest) return std::nullopt;
    const double fu = u - x0, fv = v - y0;
    const auto inverse = [&](int x, int y) { return 1.0 / patch.depth_z[patch.index(std::uint32_t(x), std::uint32_t(y))]; };
    const double top = (1 - fu) * inverse(x0, y0) + fu * inverse(x0 + 1, y0);
    const double bottom = (1 - fu) * inverse(x0, y0 + 1) + fu * inverse(x0 + 1, y0 + 1);
    return 1.0 / ((1 - fv) * top + fv * bottom);
}

}  // namespace

FeatureLocalizer::FeatureLocalizer(Context& /*context*/, OffscreenRenderer& renderer, DrawList map, PinholeIntrinsics intrinsics,
                                   FeatureLocalizerConfig config)
    : renderer_(renderer), map_(std::move(map)), intrinsics_(intrinsics), config_(config) {}

FeatureLocalizer::~FeatureLocalizer() = default;

void FeatureLocalizer::render_key_frame_at(const Pose& pose) {
    RenderView view;
    view.intrinsics = intrinsics_;
    view.world_from_camera = pose;
    view.near = config_.near;
    view.colour = true;
    const IdPatch patch = renderer_.render_full(view, map_);
    cv::Mat grey(static_cast<int>(intrinsics_.height), static_cast<int>(intrinsics_.width), CV_8UC1);
    cv::Mat has_depth(grey.size(), CV_8UC1);
    for (std::uint32_t y = 0; y < intrinsics_.height; ++y) {
        for (std::uint32_t x = 0; x < intrinsics_.width; ++x) {
            grey.at<std::uint8_t>(int(y), int(x)) = cv::saturate_cast<std::uint8_t>(grey_of(patch.colour[patch.index(x, y)]) * 255.0f);
            has_depth.at<std::uint8_t>(int(y), int(x)) = std::isfinite(patch.depth_z[patch.index(x, y)]) ? 255 : 0;
        }
    }
    auto orb = cv::ORB::create(config_.features, config_.scale_factor, config_.levels, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31,
                               config_.fast_threshold);
    std::vector<cv::KeyPoint> keypoints;
    cv::Mat descriptors;
    orb->detectAndCompute(grey, has_depth, keypoints, descriptors);
    auto key = std::make_unique<KeyFeatures>();
    key->world_from_camera = pose;
    for (std::size_t i = 0; i < keypoints.size(); ++i) {
        const cv::Point2f& p = keypoints[i].pt;
        const auto z = smooth_depth(patch, p.x, p.y, config_.max_relative_depth_step);
        if (!z) continue;
        const Eigen::Vector3d world = pose * (pixel_direction(intrinsics_, p.x, p.y) * *z);
        key->world_points.emplace_back(float(world.x()), float(world.y()), float(world.z()));
        key->descriptors.push_back(descriptors.row(int(i)));
    }
    key_ = std::move(key);
    ++key_frames_rendered_;
}

TrackingResult FeatureLocalizer::localize_against_key_frame(const GreyImage& live) {
    TrackingResult result;
    result.quality.final_nid = 0;
    result.quality.overlap = 0;
    if (key_->world_points.size() < std::size_t(config_.min_inliers)) return result;
    auto orb = cv::ORB::create(config_.features, config_.scale_factor, config_.levels, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31,
                               config_.fast_threshold);
    std::vector<cv::KeyPoint> keypoints;
    cv::Mat descriptors;
    orb->detectAndCompute(to_grey8(live), cv::noArray(), keypoints, descriptors);
    if (keypoints.size() < std::size_t(config_.min_inliers)) return result;

    std::vector<std::vector<cv::DMatch>> candidates;
    cv::BFMatcher(cv::NORM_HAMMING).knnMatch(descriptors, key_->descriptors, candidates, 2);
    std::vector<cv::Point3f> world;
    std::vector<cv::Point2f> pixels;
    for (const auto& pair : candidates) {
        if (pair.size() < 2 || pair[0].distance >= config_.ratio * pair[1].distance) continue;
        world.push_back(key_->world_points[std::size_t(pair[0].trainIdx)]);
        pixels.push_back(keypoints[std::size_t(pair[0].queryIdx)].pt);
    }
    if (world.size() < std::size_t(config_.min_inliers)) return result;

    // PnP gives camera_from_world; the key frame's pose starts it (only LM uses a start).
    const cv::Matx33d k = camera_matrix(intrinsics_);
    const Pose camera_from_world = key_->world_from_camera.inverse();
    cv::Mat rotation;
    cv::eigen2cv(Eigen::Matrix3d(camera_from_world.linear()), rotation);
    cv::Mat rvec, tvec;
    cv::Rodrigues(rotation, rvec);
    cv::eigen2cv(Eigen::Vector3d(camera_from_world.translation()), tvec);
    std::vector<int> inliers;
    const bool solved = cv::solvePnPRansac(world, pixels, k, cv::noArray(), rvec, tvec, false, config_.ransac_iterations,
                                           float(config_.reprojection_error), config_.ransac_confidence, inliers, cv::SOLVEPNP_AP3P);
    if (!solved || inliers.size() < std::size_t(config_.min_inliers)) return result;
    std::vector<cv::Point3f> inlier_world;
    std::vector<cv::Point2f> inlier_pixels;
    for (int i : inliers) {
        inlier_world.push_back(world[std::size_t(i)]);
        inlier_pixels.push_back(pixels[std::size_t(i)]);
    }
    cv::solvePnPRefineLM(inlier_world, inlier_pixels, k, cv::noArray(), rvec, tvec);
    cv::Rodrigues(rvec, rotation);
    Eigen::Matrix3d r;
    Eigen::Vector3d t;
    cv::cv2eigen(rotation, r);
    cv::cv2eigen(tvec, t);
    Pose solved_camera_from_world = Pose::Identity();
    solved_camera_from_world.linear() = r;
    solved_camera_from_world.translation() = t;
    if (!solved_camera_from_world.matrix().allFinite()) return result;
    result.world_from_camera = orthonormalized(solved_camera_from_world.inverse());
    result.status = TrackingStatus::tracked;
    result.quality.overlap = double(inliers.size()) / double(world.size());
    return result;
}

TrackingResult FeatureLocalizer::track(const GreyImage& live, double time, const Pose& guess) {
    const Pose initial_guess = orthonormalized(guess);
    bool rendered = false;
    if (!key_ || config_.key_frame_every_frame) {
        rendered = true;
    } else {
        const Eigen::Isometry3d key_from_guess = key_->world_from_camera.inverse() * initial_guess;
        rendered = key_from_guess.translation().norm() > config_.key_frame_distance ||
                   Eigen::AngleAxisd(key_from_guess.linear()).angle() > config_.key_frame_angle;
    }
    if (rendered) render_key_frame_at(initial_guess);
    TrackingResult result = localize_against_key_frame(live);
    if (result.status == TrackingStatus::lost && !rendered) {
        // The key frame may be stale (the view has changed more than the guess says): once more
        // from one rendered where the guess is.
        render_key_frame_at(initial_guess);
        rendered = true;
        result = localize_against_key_frame(live);
    }
    result.time = time;
    result.new_key_frame = rendered;
    return result;
}

}  // namespace a4d
