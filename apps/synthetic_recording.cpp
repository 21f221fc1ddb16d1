#include "synthetic_recording.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "attention4d/engine/context.hpp"
#include "attention4d/engine/error.hpp"
#include "attention4d/engine/gltf_writer.hpp"
#include "attention4d/engine/lens_distortion.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/gaze/gaze_hit.hpp"
#include "attention4d/recordings/tobii_writer.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"

namespace fs = std::filesystem;

namespace a4d::app {

namespace {

constexpr double kPi = 3.14159265358979323846;
const Eigen::Vector3d kGravity(0, -9.81, 0);  // the demo room is y-up

// The demo's Tobii-like calibration (1920×1080, Brown distortion) scaled to the asked size.
CalibratedCamera scene_camera(std::uint32_t width, std::uint32_t height) {
    const double sx = width / 1920.0, sy = height / 1080.0;
    return {{911.3 * sx, 910.8 * sy, (961.2 + 0.5) * sx - 0.5, (541.7 + 0.5) * sy - 0.5, 0, width, height},
            {-0.052, 0.083, 0.0006, -0.0003, -0.041}};
}

// Glasses → camera as on a Tobii G3: glasses y up and x to the wearer's left, camera y down and
// x right, the camera a little above and in front of the glasses' origin.
Eigen::Isometry3d camera_from_glasses() {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::Vector3d(-1, -1, 1).asDiagonal();
    t.translation() = Eigen::Vector3d(0.0, -0.021, 0.012);
    return t;
}

// The walk: still for the first second, then round the table anticlockwise seen from above;
// the head turns towards a point wandering over the table. Every motion fades in over 1.5 s with
// a quintic ramp, so the path is smooth to its second derivative: a velocity step would be an
// acceleration impulse, which the IMU would integrate into a lasting velocity error.
Pose walk_pose(double t) {
    const double s = std::max(0.0, t - 1.0), fade = 1.5;
    const double u = std::min(1.0, s / fade);
    const double ramp = u * u * u * (10 - 15 * u + 6 * u * u);
    const double walked = s < fade ? fade * u * u * u * u * (2.5 - 3 * u + u * u) : fade * 0.5 + (s - fade);  // ∫ ramp
    const double phase = 2 * kPi / 24.0 * walked;
    const Eigen::Vector3d eye(2.0 + 1.2 * std::sin(phase), 1.6 + ramp * 0.015 * std::sin(2 * kPi * 1.8 * s), 3.0 - 2.0 * std::cos(phase));
    const Eigen::Vector3d target = Eigen::Vector3d(1.9, 0.9, 3.0) +
                                   ramp * Eigen::Vector3d(0.5 * std::sin(0.7 * s), 0.2 * std::sin(0.45 * s), 0.6 * std::sin(0.5 * s));
    return look_at(eye, target, {0, -1, 0});
}

// IMU in the glasses frame from the path, plus white noise and a constant bias of a consumer
// MEMS part.
struct ImuModel {
    Eigen::Vector3d accel_bias{0.04, -0.03, 0.05};   // m/s²
    Eigen::Vector3d gyro_bias{0.003, -0.002, 0.004}; // rad/s
    double accel_noise = 0.02;                       // m/s² per sample
    double gyro_noise = 0.002;                       // rad/s per sample
};

ImuSample imu_at(double t, const Eigen::Isometry3d& glasses_from_camera, const ImuModel& model, std::mt19937& rng) {
    std::normal_distribution<double> unit(0, 1);
    ImuSample s = imu_on_path(walk_pose, t, glasses_from_camera, kGravity);
    s.accel += model.accel_bias + model.accel_noise * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    s.gyro += model.gyro_bias + model.gyro_noise * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    return s;
}

// A pinhole camera covering the distorted image (what the renderer draws), and the maps that
// take it through the lens.
struct LensRendering {
    PinholeIntrinsics pinhole;
    cv::Mat map_x, map_y;

    explicit LensRendering(const CalibratedCamera& camera) {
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
        pinhole.fx = k.fx, pinhole.fy = k.fy, pinhole.skew = 0;
        pinhole.cx = -left * k.fx + margin, pinhole.cy = -top * k.fy + margin;
        pinhole.width = static_cast<std::uint32_t>(std::ceil((right - left) * k.fx + 2 * margin));
        pinhole.height = static_cast<std::uint32_t>(std::ceil((bottom - top) * k.fy + 2 * margin));
        map_x.create(static_cast<int>(k.height), static_cast<int>(k.width), CV_32F);
        map_y.create(static_cast<int>(k.height), static_cast<int>(k.width), CV_32F);
        for (int v = 0; v < map_x.rows; ++v) {
            for (int u = 0; u < map_x.cols; ++u) {
                const Eigen::Vector3d ray = pixel_to_ray(camera, {double(u), double(v)});
                map_x.at<float>(v, u) = static_cast<float>(pinhole.fx * ray.x() + pinhole.cx);
                map_y.at<float>(v, u) = static_cast<float>(pinhole.fy * ray.y() + pinhole.cy);
            }
        }
    }
};

// What the camera makes of the scene: the lens, vignetting (cos⁴-like falloff to 70% in the
// corners), an exposure drifting ±15%, and sensor noise (σ = 2 of 255).
cv::Mat camera_image(const IdPatch& rendered, const LensRendering& lens, double exposure, std::mt19937& rng) {
    cv::Mat rgba(static_cast<int>(rendered.rect.height), static_cast<int>(rendered.rect.width), CV_8UC4,
                 const_cast<std::uint32_t*>(rendered.colour.data()));
    cv::Mat bgr, distorted;
    cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
    cv::remap(bgr, distorted, lens.map_x, lens.map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    cv::Mat shaded(distorted.size(), CV_32FC3);
    const double cx = distorted.cols / 2.0, cy = distorted.rows / 2.0, r2max = cx * cx + cy * cy;
    std::normal_distribution<float> noise(0, 2.0f);
    for (int v = 0; v < distorted.rows; ++v) {
        const cv::Vec3b* in = distorted.ptr<cv::Vec3b>(v);
        cv::Vec3f* out = shaded.ptr<cv::Vec3f>(v);
        for (int u = 0; u < distorted.cols; ++u) {
            const double r2 = ((u - cx) * (u - cx) + (v - cy) * (v - cy)) / r2max;
            const float gain = static_cast<float>(exposure * (1.0 - 0.3 * r2 * r2));
            for (int c = 0; c < 3; ++c) out[u][c] = in[u][c] * gain + noise(rng);
        }
    }
    cv::Mat frame;
    shaded.convertTo(frame, CV_8UC3);  // saturating
    return frame;
}

// Gaze: fixations (0.2–0.7 s) on points of the scene in the middle of the view, 40 ms saccades
// between them, a blink (0.1–0.2 s) every 3–6 s; the written pixel carries the angular noise and
// bias, the truth keeps the exact one.
class GazeScript {
public:
    GazeScript(OffscreenRenderer& renderer, const DrawList& scene, const CalibratedCamera& camera, const SynthOptions& o)
        : lookup_(renderer, camera), scene_(scene), camera_(camera), options_(o), rng_(o.seed * 7919u + 1) {
        next_blink_ = uniform(3, 6);
    }

    struct Sample {
        std::optional<Eigen::Vector2d> written;  // none: a blink
        Eigen::Vector2d truth_pixel = Eigen::Vector2d::Zero();
        std::optional<Eigen::Vector3d> target;   // the fixated world point (none in saccades and blinks)
        const char* phase = "fixation";
    };

    Sample at(double t) {
        const Pose pose = walk_pose(t);
        if (t >= fixation_end_ || !target_) start_fixation(t, pose);
        Sample s;
        const Eigen::Vector3d to_target = pose.inverse() * *target_;
        Eigen::Vector3d ray = to_target.normalized();
        if (t < saccade_end_ && previous_) {
            const Eigen::Vector3d from = (pose.inverse() * *previous_).normalized();
            const double f = (t - saccade_start_) / (saccade_end_ - saccade_start_);
            ray = Eigen::Quaterniond::Identity().slerp(f, Eigen::Quaterniond::FromTwoVectors(from, to_target.normalized())) * from;
            s.phase = "saccade";
        } else {
            s.target = *target_;
        }
        s.truth_pixel = point_to_pixel(camera_, ray);
        if (t >= next_blink_ && t < next_blink_ + blink_length_) {
            s.phase = "blink";
            s.target.reset();
            return s;
        }
        if (t >= next_blink_ + blink_length_) {
            next_blink_ = t + uniform(3, 6);
            blink_length_ = uniform(0.1, 0.2);
        }
        s.written = point_to_pixel(camera_, perturbed(ray));
        return s;
    }

private:
    double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }

    Eigen::Vector3d perturbed(const Eigen::Vector3d& ray) {
        std::normal_distribution<double> unit(0, 1);
        const Eigen::Vector3d right = Eigen::Vector3d::UnitY().cross(ray).normalized();  // image x
        const Eigen::Vector3d down = ray.cross(right).normalized();
        const double sigma = options_.gaze_noise_deg * kPi / 180, bias = options_.gaze_bias_deg * kPi / 180;
        return (ray + right * (bias + sigma * unit(rng_)) + down * (sigma * unit(rng_))).normalized();
    }

    void start_fixation(double t, const Pose& pose) {
        const PinholeIntrinsics& k = camera_.intrinsics;
        for (int attempt = 0; attempt < 20; ++attempt) {
            GazeQuery query;
            query.pixel = {uniform(0.2, 0.8) * k.width, uniform(0.25, 0.75) * k.height};
            query.world_from_camera = pose;
            const GazeHit hit = lookup_.lookup(std::span<const GazeQuery>(&query, 1), scene_).front();
            if (hit.status != GazeStatus::hit) continue;
            previous_ = target_;
            target_ = hit.world_point;
            saccade_start_ = t;
            saccade_end_ = previous_ ? t + 0.04 : t;
            fixation_end_ = saccade_end_ + uniform(0.2, 0.7);
            return;
        }
        throw Error("a4d synth: nothing in view to look at at t = " + std::to_string(t) + " s");
    }

    GazeHitLookup lookup_;
    const DrawList& scene_;
    CalibratedCamera camera_;
    SynthOptions options_;
    std::mt19937 rng_;
    std::optional<Eigen::Vector3d> target_, previous_;
    double fixation_end_ = 0, saccade_start_ = 0, saccade_end_ = 0;
    double next_blink_ = 0, blink_length_ = 0.15;
};

}  // namespace

ImuSample imu_on_path(const std::function<Eigen::Isometry3d(double)>& world_from_camera, double t,
                      const Eigen::Isometry3d& imu_from_camera, const Eigen::Vector3d& gravity_world) {
    const double h = 1e-3;
    const Eigen::Isometry3d camera_from_imu = imu_from_camera.inverse();
    const auto imu = [&](double time) { return Eigen::Isometry3d(world_from_camera(time) * camera_from_imu); };
    const Eigen::Isometry3d a = imu(t - h), b = imu(t), c = imu(t + h);
    const Eigen::Vector3d acceleration = (a.translation() - 2 * b.translation() + c.translation()) / (h * h);
    const Eigen::AngleAxisd turn(a.linear().transpose() * c.linear());
    ImuSample s;
    s.time = t;
    s.accel = b.linear().transpose() * (acceleration - gravity_world);
    s.gyro = turn.axis() * turn.angle() / (2 * h);
    return s;
}

SynthSummary write_synthetic_recording(const SynthOptions& o) {
    if (o.scenario != "walk") throw Error("a4d synth: unknown scenario '" + o.scenario + "' (known: walk)");
    if (o.out.empty()) throw Error("a4d synth: --out is required");
    if (o.duration_s <= 0 || o.fps <= 0 || o.gaze_hz <= 0 || o.imu_hz <= 0) throw Error("a4d synth: duration and rates must be positive");
    if (o.width < 64 || o.height < 48) throw Error("a4d synth: the scene camera must be at least 64x48");
    fs::create_directories(o.out + "/truth");
    const CalibratedCamera camera = scene_camera(o.width, o.height);
    const Eigen::Isometry3d camera_from_glasses_pose = camera_from_glasses();
    TobiiRecordingWriter writer(o.out, camera, camera_from_glasses_pose);

    auto context = Context::create();
    OffscreenRenderer renderer(*context);
    const auto room = std::make_shared<SceneData>(make_demo_room());
    write_glb(*room, o.out + "/map.glb");
    DrawInstance map;
    map.model = renderer.add_model(room);
    const DrawList scene{map};

    SynthSummary summary;
    // The video: frames at the camera's rate through the lens.
    const LensRendering lens(camera);
    cv::VideoWriter video(o.out + "/scenevideo.mp4", cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), o.fps,
                          cv::Size(static_cast<int>(o.width), static_cast<int>(o.height)));
    if (!video.isOpened()) throw Error(o.out + "/scenevideo.mp4: OpenCV's FFmpeg backend cannot write MPEG-4 video here");
    std::mt19937 rng(o.seed);
    Trajectory truth;
    const auto frames = static_cast<std::uint64_t>(std::floor(o.duration_s * o.fps + 1e-9));
    for (std::uint64_t i = 0; i < frames; ++i) {
        const double t = i / o.fps;
        RenderView view;
        view.intrinsics = lens.pinhole;
        view.world_from_camera = walk_pose(t);
        truth.push_back({t, view.world_from_camera});
        const double exposure = 1.0 + 0.15 * std::sin(2 * kPi * t / 7.0);
        video.write(camera_image(renderer.render_full(view, scene, true), lens, exposure, rng));
        ++summary.frames;
        if (!o.quiet && i % 25 == 0) std::printf("synth: frame %llu/%llu\n", static_cast<unsigned long long>(i), static_cast<unsigned long long>(frames));
    }
    video.release();
    write_tum(truth, o.out + "/truth/camera.tum");

    // Gaze, and its truth.
    std::ofstream gaze_truth(o.out + "/truth/gaze.csv");
    gaze_truth << "time_s,phase,truth_x_px,truth_y_px,written_x_px,written_y_px,target_x_m,target_y_m,target_z_m\n";
    gaze_truth.precision(10);
    GazeScript script(renderer, scene, camera, o);
    for (std::uint64_t i = 0;; ++i) {
        const double t = 0.004 + i / o.gaze_hz;  // the eye tracker's clock starts a little after the video's
        if (t >= o.duration_s) break;
        const GazeScript::Sample s = script.at(t);
        writer.add_gaze(t, s.written);
        ++summary.gaze_samples;
        summary.valid_gaze_samples += s.written.has_value();
        gaze_truth << t << ',' << s.phase << ',' << s.truth_pixel.x() << ',' << s.truth_pixel.y() << ',';
        if (s.written) gaze_truth << s.written->x() << ',' << s.written->y();
        else gaze_truth << ',';
        if (s.target) gaze_truth << ',' << s.target->x() << ',' << s.target->y() << ',' << s.target->z() << '\n';
        else gaze_truth << ",,,\n";
    }
    gaze_truth.close();
    if (!gaze_truth) throw Error(o.out + "/truth/gaze.csv: could not write");

    const Eigen::Isometry3d glasses_from_camera = camera_from_glasses_pose.inverse();
    const ImuModel imu;
    for (std::uint64_t i = 0;; ++i) {
        const double t = i / o.imu_hz;
        if (t > o.duration_s) break;
        writer.add_imu(imu_at(t, glasses_from_camera, imu, rng));
        ++summary.imu_samples;
    }
    writer.finish(o.duration_s);

    const Pose first = walk_pose(0);
    const Eigen::Quaterniond q(first.linear());
    char pose[256];
    std::snprintf(pose, sizeof pose, "%.9f %.9f %.9f %.9f %.9f %.9f %.9f", first.translation().x(), first.translation().y(),
                  first.translation().z(), q.x(), q.y(), q.z(), q.w());
    summary.initial_pose = pose;
    std::ofstream(o.out + "/truth/initial_pose.txt") << pose << '\n';
    return summary;
}

}  // namespace a4d::app
