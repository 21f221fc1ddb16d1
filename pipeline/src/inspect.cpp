#include "attention4d/pipeline/inspect.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <opencv2/videoio.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/recordings/recording.hpp"

namespace a4d {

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

}  // namespace

nlohmann::json inspect_recording(const std::string& folder, const RecordingOptions& options) {
    const std::unique_ptr<Recording> recording = open_recording(folder, options);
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
    return out;
}

}  // namespace a4d
