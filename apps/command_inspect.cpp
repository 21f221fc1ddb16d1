#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/recordings/recording.hpp"
#include "commands.hpp"

namespace a4d::app {

namespace {

struct FrameCount {
    std::uint64_t frames = 0;
    double rate_hz = 0;
    double first = 0, last = 0;  // seconds on the recording's clock (Pupil), else 0
};

// The recording's own frame times (Pupil: one row per scene frame in world_timestamps.csv).
FrameCount count_frame_rows(const Recording& r) {
    const std::vector<double> times = r.frame_times();
    FrameCount count;
    count.frames = times.size();
    if (times.empty()) return count;
    count.first = times.front();
    count.last = times.back();
    if (count.frames > 1) count.rate_hz = (count.frames - 1) / (count.last - count.first);
    return count;
}

// Without them (Tobii): the video container's frame count and rate (presentation timestamps come at processing).
FrameCount count_video_frames(const std::string& video) {
    FrameCount count;
    cv::VideoCapture capture(video, cv::CAP_FFMPEG);
    if (!capture.isOpened()) throw Error(video + ": the scene video cannot be opened (FFmpeg)");
    count.frames = static_cast<std::uint64_t>(std::max(0.0, capture.get(cv::CAP_PROP_FRAME_COUNT)));
    count.rate_hz = capture.get(cv::CAP_PROP_FPS);
    return count;
}

void run_inspect(const std::string& folder, bool json) {
    const std::unique_ptr<Recording> recording = open_recording(folder);
    const Recording& r = *recording;
    std::vector<std::string> warnings = r.warnings();
    FrameCount frames;
    if (!r.files().frame_times.empty()) {
        frames = count_frame_rows(r);
    } else if (!r.files().video.empty()) {
        frames = count_video_frames(r.files().video);
    }
    // Gaze: every sample counted, by validity; the span gives a duration when no metadata does.
    GazeReadStatistics gaze;
    double first = std::numeric_limits<double>::infinity(), last = -first;
    const GazeCallback span = [&](const GazeSample& s) {
        first = std::min(first, s.time);
        last = std::max(last, s.time);
    };
    gaze = r.read_gaze(span);
    if (gaze.truncated_last_line) warnings.push_back(r.files().gaze + ": the last line is cut short (skipped)");
    const std::uint64_t imu_samples = r.read_imu([](const ImuSample&) {}).samples;
    const double gaze_span = gaze.samples > 1 ? last - first : 0.0;
    const double duration = r.duration_s().value_or(gaze_span);
    const std::size_t coefficients = r.camera().distortion.size();
    const char* model = coefficients == 8 ? "opencv_rational_8" : coefficients == 5 ? "opencv_brown_5" : "pinhole";

    nlohmann::json out;
    out["format"] = to_string(r.format());
    out["folder"] = r.folder();
    out["duration_s"] = duration;
    out["duration_source"] = r.duration_s() ? "metadata" : "gaze_span";
    out["frames"] = frames.frames;
    out["frame_rate_hz"] = frames.rate_hz;
    out["gaze_samples"] = gaze.samples;
    out["valid_gaze_samples"] = gaze.valid;
    out["empty_gaze_samples"] = gaze.empty;
    out["one_eye_gaze_samples"] = gaze.one_eye;
    out["gaze_rate_hz"] = gaze_span > 0 ? (gaze.samples - 1) / gaze_span : 0.0;
    out["imu_samples"] = imu_samples;
    const PinholeIntrinsics& k = r.camera().intrinsics;
    out["camera"] = {{"model", model},
                     {"calibrated", r.camera_calibrated()},
                     {"width", k.width},
                     {"height", k.height},
                     {"fx", k.fx},
                     {"fy", k.fy},
                     {"cx", k.cx},
                     {"cy", k.cy},
                     {"skew", k.skew},
                     {"distortion", r.camera().distortion}};
    out["files"] = {{"gaze", r.files().gaze}, {"imu", r.files().imu}, {"video", r.files().video}, {"events", r.files().events}};
    out["warnings"] = warnings;
    if (json) {
        std::printf("%s\n", out.dump(2).c_str());
        return;
    }
    std::printf("%s recording in %s\n", to_string(r.format()), r.folder().c_str());
    std::printf("  duration      %.3f s (%s)\n", duration, r.duration_s() ? "from the metadata" : "span of the gaze samples");
    std::printf("  scene frames  %llu at %.2f Hz\n", static_cast<unsigned long long>(frames.frames), frames.rate_hz);
    std::printf("  gaze samples  %llu: %llu valid (%llu from one eye only), %llu empty (blinks, tracking loss); %.1f Hz\n",
                static_cast<unsigned long long>(gaze.samples), static_cast<unsigned long long>(gaze.valid),
                static_cast<unsigned long long>(gaze.one_eye), static_cast<unsigned long long>(gaze.empty),
                out["gaze_rate_hz"].get<double>());
    std::printf("  IMU samples   %llu\n", static_cast<unsigned long long>(imu_samples));
    std::printf("  scene camera  %ux%u, f = (%.2f, %.2f), c = (%.2f, %.2f), %s%s\n", k.width, k.height, k.fx, k.fy, k.cx, k.cy, model,
                r.camera_calibrated() ? "" : " (nominal: no calibration in the folder)");
    for (const std::string& w : warnings) std::printf("  warning: %s\n", w.c_str());
}

}  // namespace

void add_inspect_command(CLI::App& app) {
    auto folder = std::make_shared<std::string>();
    auto json = std::make_shared<bool>(false);
    auto* command = app.add_subcommand("inspect", "Says what a recording folder holds: format, duration, frames, gaze and IMU samples, camera model");
    command->add_option("recording", *folder, "Tobii Pro Glasses 3 folder or Pupil Cloud export")->required();
    command->add_flag("--json", *json, "print one JSON object");
    command->callback([folder, json] { run_inspect(*folder, *json); });
}

}  // namespace a4d::app
