#include "attention4d/pipeline/synth_camera.hpp"

#include <algorithm>
#include <array>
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

double SensorNoise::sigma(double signal) const {
    return std::sqrt(read_noise * read_noise + (full_well > 0 ? std::max(signal, 0.0) / full_well : 0.0));
}

ExposureLight::ExposureLight(std::uint32_t width, std::uint32_t height)
    : sum_(static_cast<int>(height), static_cast<int>(width), CV_32FC3, cv::Scalar::all(0)) {}

void ExposureLight::add(const IdPatch& rendered) {
    if (rendered.colour.size() != std::size_t(sum_.cols) * sum_.rows || rendered.rect.width != std::uint32_t(sum_.cols))
        throw Error("synthetic camera: a sub-frame render without colour or of another size than the exposure");
    add_rgba(reinterpret_cast<const std::uint8_t*>(rendered.colour.data()));
}

void ExposureLight::add_rgba(const std::uint8_t* rgba) {
    // The render holds encoded values: averaging those would darken every blurred edge's bright
    // side (the mean of encoded values is not the encoding of the mean light).
    static const std::array<float, 256> decode = [] {
        std::array<float, 256> table{};
        for (int i = 0; i < 256; ++i) table[std::size_t(i)] = static_cast<float>(srgb_to_linear(i / 255.0));
        return table;
    }();
    for (int v = 0; v < sum_.rows; ++v) {
        cv::Vec3f* row = sum_.ptr<cv::Vec3f>(v);
        const std::uint8_t* in = rgba + std::size_t(v) * sum_.cols * 4;
        for (int u = 0; u < sum_.cols; ++u, in += 4) {
            row[u][0] += decode[in[2]], row[u][1] += decode[in[1]], row[u][2] += decode[in[0]];  // RGBA → BGR
        }
    }
    ++count_;
}

cv::Mat ExposureLight::mean() const {
    if (count_ == 0) throw Error("synthetic camera: no rendered sub-frame to expose");
    return sum_ / double(count_);
}

int motion_blur_sub_frames(double image_motion_px, double exposure_s, int most) {
    if (exposure_s <= 0) return 1;
    return std::clamp(static_cast<int>(std::ceil(image_motion_px)) + 1, 2, std::max(2, most));
}

LensRendering::LensRendering(const CalibratedCamera& camera, CameraOptics optics)
    : optics_(optics), width_(camera.intrinsics.width), height_(camera.intrinsics.height) {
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

cv::Mat LensRendering::camera_image(const ExposureLight& light, double exposure, std::mt19937& rng) const {
    const cv::Mat light_mean = light.mean();
    if (light_mean.cols != static_cast<int>(pinhole_.width) || light_mean.rows != static_cast<int>(pinhole_.height))
        throw Error("synthetic camera: the exposure's light is not of the lens's pinhole view");
    cv::Mat distorted;
    cv::remap(light_mean, distorted, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    // The lens's own blur (a sharp render is sharper than any lens), in pixels of the sensor.
    const double sigma = optics_.lens_blur_px_1080p * width_ / 1920.0;
    if (sigma > 0.05) cv::GaussianBlur(distorted, distorted, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
    const double cx = distorted.cols / 2.0, cy = distorted.rows / 2.0, r2max = cx * cx + cy * cy;
    for (int v = 0; v < distorted.rows; ++v) {
        cv::Vec3f* row = distorted.ptr<cv::Vec3f>(v);
        for (int u = 0; u < distorted.cols; ++u) {
            const double r2 = ((u + 0.5 - cx) * (u + 0.5 - cx) + (v + 0.5 - cy) * (v + 0.5 - cy)) / r2max;
            row[u] *= static_cast<float>(exposure * (1.0 - optics_.vignetting * r2 * r2));
        }
    }
    return develop(std::move(distorted), rng);
}

cv::Mat LensRendering::dark_image(std::mt19937& rng) const {
    return develop(cv::Mat(static_cast<int>(height_), static_cast<int>(width_), CV_32FC3, cv::Scalar::all(0)), rng);
}

cv::Mat LensRendering::develop(cv::Mat linear, std::mt19937& rng) const {
    // The noise goes in before the encoding, in linear light, because that is where the sensor
    // makes it: photon shot noise grows with the light gathered, read noise is there without
    // any. The camera's curve then shapes it as in real video: in code values the shadows are the
    // noisiest (the sRGB curve is steepest there), the highlights' noise is compressed.
    cv::Mat unit(linear.size(), CV_32FC3);
    cv::RNG sensor(static_cast<std::uint64_t>(rng()) << 32 | rng());
    sensor.fill(unit, cv::RNG::NORMAL, 0.0, 1.0);
    // The camera's encoding and 8-bit quantization (rounded), through a table fine enough that
    // its steps (1/20 of a code value where the curve is steepest) do not show.
    constexpr int kSteps = 65535;
    static const std::vector<std::uint8_t> encode = [] {
        std::vector<std::uint8_t> table(kSteps + 1);
        for (int i = 0; i <= kSteps; ++i) table[std::size_t(i)] = static_cast<std::uint8_t>(std::lround(255.0 * linear_to_srgb(double(i) / kSteps)));
        return table;
    }();
    const SensorNoise& noise = optics_.noise;
    cv::Mat frame(linear.size(), CV_8UC3);
    for (int v = 0; v < linear.rows; ++v) {
        const cv::Vec3f* in = linear.ptr<cv::Vec3f>(v);
        const cv::Vec3f* n = unit.ptr<cv::Vec3f>(v);
        cv::Vec3b* out = frame.ptr<cv::Vec3b>(v);
        for (int u = 0; u < linear.cols; ++u) {
            for (int c = 0; c < 3; ++c) {
                const double signal = in[u][c];
                const double exposed = std::clamp(signal + n[u][c] * noise.sigma(signal), 0.0, 1.0);  // the sensor saturates; no light is no light
                out[u][c] = encode[static_cast<std::size_t>(std::lround(exposed * kSteps))];
            }
        }
    }
    return frame;
}

}  // namespace a4d
