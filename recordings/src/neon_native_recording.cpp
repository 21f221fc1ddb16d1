// Pupil Labs Neon native recordings: the folder the Neon Companion app writes, before any Cloud
// upload. info.json (start_time: the zero of every time, UTC ns; duration), calibration.bin (the
// scene camera), the binary streams of neon_streams.hpp — gaze (with worn and blinks for its
// validity), imu, the scene camera's frame times ("Neon Scene Camera v1 ps1.time") — event.txt
// with event.time, and the scene video "Neon Scene Camera v1 ps1.mp4". A recording the app split
// into parts (ps2, …) is read as far as its first part goes, with a warning.
#include <filesystem>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/core/json_file.hpp"
#include "attention4d/recordings/device_imu.hpp"
#include "attention4d/recordings/neon_streams.hpp"
#include "metadata_fields.hpp"
#include "recording_readers.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

constexpr const char* kSceneCamera = "Neon Scene Camera v1 ps1";

class NeonNativeRecording final : public Recording {
public:
    NeonNativeRecording(const fs::path& folder, const RecordingOptions& options);

    std::vector<double> frame_times() const override {
        return files_.frame_times.empty() ? std::vector<double>{} : read_neon_times(files_.frame_times, start_time_ns_);
    }
    GazeReadStatistics read_gaze(const GazeCallback& callback, const MalformedLineCallback&) const override {
        const std::vector<NeonBlink> blinks = blinks_raw_.empty() ? std::vector<NeonBlink>{} : read_neon_blinks(blinks_raw_, blinks_dtype_, start_time_ns_);
        return read_neon_gaze(files_.gaze, gaze_time_, worn_, blinks, start_time_ns_, callback);
    }
    double nominal_gaze_rate_hz() const override { return gaze_rate_hz_; }
    ImuReadStatistics read_imu(const ImuCallback& callback) const override {
        return files_.imu.empty() ? ImuReadStatistics{} : read_neon_imu(files_.imu, imu_dtype_, start_time_ns_, callback);
    }
    // The same rotation the Cloud export's Neon has (device_imu.hpp).
    std::optional<Eigen::Isometry3d> imu_from_camera() const override { return pupil_neon_imu_from_camera(); }
    EventReadStatistics read_events(const EventCallback& callback, const MalformedLineCallback&) const override {
        return files_.events.empty() ? EventReadStatistics{} : read_neon_events(files_.events, events_time_, start_time_ns_, callback);
    }

private:
    std::int64_t start_time_ns_ = 0;
    double gaze_rate_hz_ = 200.0;
    std::string gaze_time_, worn_, blinks_raw_, blinks_dtype_, imu_dtype_, events_time_;
};

NeonNativeRecording::NeonNativeRecording(const fs::path& folder, const RecordingOptions& options)
    : Recording(RecordingFormat::neon_native, folder.string()) {
    device_ = "Pupil Labs Neon";
    const std::string info = folder_ + "/info.json";
    const nlohmann::json j = read_json_file(info, "recording info");
    if (!j.is_object() || !j.contains("start_time") || !j["start_time"].is_number_integer()) throw Error(info + ": no integer \"start_time\" (ns)");
    start_time_ns_ = j["start_time"].get<std::int64_t>();
    if (j.contains("duration") && j["duration"].is_number()) duration_s_ = j["duration"].get<double>() * 1e-9;
    if (j.contains("gaze_frequency") && j["gaze_frequency"].is_number() && j["gaze_frequency"].get<double>() > 0) {
        gaze_rate_hz_ = j["gaze_frequency"].get<double>();
    }

    const auto file = [&](const std::string& name) { return metadata::existing_file(folder / name); };
    files_.gaze = file("gaze ps1.raw");
    gaze_time_ = file("gaze ps1.time");
    if (files_.gaze.empty() || gaze_time_.empty()) throw Error(folder_ + ": the Neon recording has no gaze stream (\"gaze ps1.raw\" with \"gaze ps1.time\")");
    worn_ = file("worn ps1.raw");
    if (worn_.empty()) warnings_.push_back("\"worn ps1.raw\" missing: every gaze sample counts as worn");
    blinks_raw_ = file("blinks ps1.raw");
    blinks_dtype_ = file("blinks.dtype");
    if (blinks_raw_.empty() || blinks_dtype_.empty()) {
        blinks_raw_.clear();
        warnings_.push_back("no blinks stream (\"blinks ps1.raw\" with blinks.dtype): gaze in blinks counts as valid");
    }
    files_.imu = file("imu ps1.raw");
    imu_dtype_ = file("imu.dtype");
    if (files_.imu.empty() || imu_dtype_.empty()) {
        files_.imu.clear();
        warnings_.push_back("no IMU stream (\"imu ps1.raw\" with imu.dtype): no IMU");
    }
    files_.events = file("event.txt");
    events_time_ = file("event.time");
    if (events_time_.empty()) files_.events.clear();
    files_.frame_times = file(std::string(kSceneCamera) + ".time");
    files_.video = file(std::string(kSceneCamera) + ".mp4");
    if (files_.frame_times.empty()) warnings_.push_back(std::string("\"") + kSceneCamera + ".time\" missing: no scene frame times");
    if (files_.video.empty()) warnings_.push_back(std::string("\"") + kSceneCamera + ".mp4\" missing: no scene video (no frames to track)");
    if (fs::exists(folder / "gaze ps2.raw")) warnings_.push_back("the recording has more parts (ps2, …): only the first is read");

    const std::string calibration = file("calibration.bin");
    if (!calibration.empty()) {
        camera_ = read_neon_calibration(calibration, 1600, 1200);
        camera_calibrated_ = true;
    } else {
        camera_.intrinsics = {886.0, 886.0, 799.5, 599.5, 0, 1600, 1200};
        if (options.camera_file.empty()) warnings_.push_back("calibration.bin missing: a nominal 1600x1200 Neon scene camera (f = 886 px, no distortion)");
    }
    use_camera_file(options);
}

}  // namespace

bool is_neon_native_folder(const fs::path& folder) { return fs::exists(folder / "info.json") && fs::exists(folder / "gaze ps1.raw"); }

std::unique_ptr<Recording> open_neon_native(const fs::path& folder, const RecordingOptions& options) {
    return std::make_unique<NeonNativeRecording>(folder, options);
}

}  // namespace a4d
