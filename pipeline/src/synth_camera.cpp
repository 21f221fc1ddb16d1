#include "attention4d/pipeline/synth_camera.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "attention4d/core/error.hpp"

namespace a4d {

CalibratedCamera synth_scene_camera(std::uint32_t width, std::uint32_t height) {
    const double sx = width / 1920.0, sy = height / 1080.0;
    return {{911.3 * sx, 910.8 * sy, (961.2 + 0.5) * sx - 0.5, (541.7 + 0.5) * sy - 0.5, 0, width, height},
            {-0.052, 0.083, 0.0006, -0.0003, -0.041}};
}

Eigen::Isometry3d synth_camera_from_glasses() {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::Vector3d(-1, -1, 1).asDiagonal();
    t.translation() = Eigen::Vector3d(0.0, -0.021, 0.012);
    return t;
}

LensRendering::LensRendering(const CalibratedCamera& camera) {
    const PinholeIntrinsics& k = camera.intrinsics;
    double left = 0, right = 0, top = 0, bottom = 0;
    const auto extend = [&](double u, double v) {
        const Eigen::Vector3d ray = pixel_to_ray(camera, {u, v});
        left = std::min(left, ray.x()), right = std::max(right, ray.x());
        top = std::min(top, ray.y()), bottom = std::max(bottom, ray.y());
    };
    for (std::uint32_t u = 0; u < k.width; u += 8) extend(u, -0.5), extend(u, k.height - 0.5);
    for (std::uint32_t v = 0; v < k.height; v += 8) extend(-0.5, v), extend(k.width - 0.5, v);
    extend(k.width - 0.5, k.height - 0.5);
    const double margin = 2.0;  // pixels, for bilinear sampling at the edges
    pinhole_.fx = k.fx, pinhole_.fy = k.fy, pinhole_.skew = 0;
    pinhole_.cx = -left * k.fx + margin, pinhole_.cy = -top * k.fy + margin;
    pinhole_.width = static_cast<std::uint32_t>(std::ceil((right - left) * k.fx + 2 * margin));
    pinhole_.height = static_cast<std::uint32_t>(std::ceil((bottom - top) * k.fy + 2 * margin));
    map_x_.create(static_cast<int>(k.height), static_cast<int>(k.width), CV_32F);
    map_y_.create(static_cast<int>(k.height), static_cast<int>(k.width), CV_32F);
    for (int v = 0; v < map_x_.rows; ++v) {
        for (int u = 0; u < map_x_.cols; ++u) {
            const Eigen::Vector3d ray = pixel_to_ray(camera, {double(u), double(v)});
            map_x_.at<float>(v, u) = static_cast<float>(pinhole_.fx * ray.x() + pinhole_.cx);
            map_y_.at<float>(v, u) = static_cast<float>(pinhole_.fy * ray.y() + pinhole_.cy);
        }
    }
}

cv::Mat LensRendering::camera_image(const std::vector<IdPatch>& sub_frames, double exposure, std::mt19937& rng) const {
    if (sub_frames.empty()) throw Error("synthetic camera: no rendered sub-frame to expose");
    cv::Mat sum(static_cast<int>(pinhole_.height), static_cast<int>(pinhole_.width), CV_32FC3, cv::Scalar::all(0));
    for (const IdPatch& rendered : sub_frames) {
        cv::Mat rgba(static_cast<int>(rendered.rect.height), static_cast<int>(rendered.rect.width), CV_8UC4,
                     const_cast<std::uint32_t*>(rendered.colour.data()));
        cv::Mat bgr;
        cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
        cv::accumulate(bgr, sum);
    }
    cv::Mat distorted;
    cv::remap(sum, distorted, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    const double cx = distorted.cols / 2.0, cy = distorted.rows / 2.0, r2max = cx * cx + cy * cy;
    const double scale = exposure / double(sub_frames.size());
    std::normal_distribution<float> noise(0, 2.0f);
    for (int v = 0; v < distorted.rows; ++v) {
        cv::Vec3f* row = distorted.ptr<cv::Vec3f>(v);
        for (int u = 0; u < distorted.cols; ++u) {
            const double r2 = ((u - cx) * (u - cx) + (v - cy) * (v - cy)) / r2max;
            const float gain = static_cast<float>(scale * (1.0 - 0.3 * r2 * r2));
            for (int c = 0; c < 3; ++c) row[u][c] = row[u][c] * gain + noise(rng);
        }
    }
    cv::Mat frame;
    distorted.convertTo(frame, CV_8UC3);  // saturating
    return frame;
}

}  // namespace a4d
