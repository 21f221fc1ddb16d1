// Tobii Pro Glasses 2 recording segments, as the glasses write them (one folder per segment:
// segments/1/ in a recording): livedata.json.gz (every data stream, one JSON object a line,
// tobii_g2_streams.hpp), segment.json (the segment's length), fullstream.mp4 (the scene video)
// and, beside them or two folders up, recording.json (the gaze rate). The glasses keep the scene
// camera's calibration in et.tslv.gz, a binary format not read here: the camera is a nominal
// model unless a scene_camera.json (written by a4d's own G2 writer, or by a user who calibrated
// the camera) says better. Gaze and IMU come out on the scene video's clock, so the video's
// presentation timestamps are the frame times.
#include <cmath>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/core/json_file.hpp"
#include "attention4d/recordings/camera_file.hpp"
#include "attention4d/recordings/tobii_g2_streams.hpp"
#include "metadata_fields.hpp"
#include "recording_readers.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

class TobiiG2Recording final : public Recording {
public:
    TobiiG2Recording(const fs::path& folder, const RecordingOptions& options);

    std::vector<double> frame_times() const override { return {}; }
    GazeReadStatistics read_gaze(const GazeCallback& callback, const MalformedLineCallback& on_malformed) const override {
        return read_tobii_g2_gaze(files_.gaze, video_offset_us_, camera_.intrinsics.width, camera_.intrinsics.height, callback, on_malformed);
    }
    double nominal_gaze_rate_hz() const override { return gaze_rate_hz_; }
    ImuReadStatistics read_imu(const ImuCallback& callback) const override { return read_tobii_g2_imu(files_.imu, video_offset_us_, callback); }
    // Tobii does not document where the G2's IMU sits relative to the scene camera.
    std::optional<Eigen::Isometry3d> imu_from_camera() const override { return std::nullopt; }
    EventReadStatistics read_events(const EventCallback&, const MalformedLineCallback&) const override { return {}; }

private:
    std::int64_t video_offset_us_ = 0;  // ts − vts: device time (µs) of the scene video's zero
    double gaze_rate_hz_ = 50.0;
};

TobiiG2Recording::TobiiG2Recording(const fs::path& folder, const RecordingOptions& options)
    : Recording(RecordingFormat::tobii_g2, folder.string()) {
    device_ = "Tobii Pro Glasses 2";
    files_.gaze = metadata::existing_file(folder / "livedata.json.gz");
    if (files_.gaze.empty()) throw Error(folder_ + ": the tobii_g2 segment has no livedata.json.gz");
    files_.imu = files_.gaze;
    files_.video = metadata::existing_file(folder / "fullstream.mp4");

    const std::string segment = metadata::existing_file(folder / "segment.json");
    if (segment.empty()) {
        warnings_.push_back("segment.json missing: the segment's length is taken from the gaze span");
    } else {
        const nlohmann::json j = read_json_file(segment, "segment metadata");
        if (!j.is_object()) throw Error(segment + ": not a JSON object");
        if (j.contains("seg_length_us")) {
            if (!j["seg_length_us"].is_number() || j["seg_length_us"].get<double>() < 0) throw Error(segment + ": \"seg_length_us\" is not a length in µs");
            duration_s_ = j["seg_length_us"].get<double>() * 1e-6;
        } else if (j.contains("seg_length") && j["seg_length"].is_number()) {
            duration_s_ = j["seg_length"].get<double>();
        }
    }
    // recording.json's sample count over its length, to the nearest 50 Hz (the G2 records 50 or 100 Hz).
    for (const fs::path& candidate : {folder / "recording.json", folder / ".." / ".." / "recording.json"}) {
        const std::string recording = metadata::existing_file(candidate);
        if (recording.empty()) continue;
        const nlohmann::json j = read_json_file(recording, "recording metadata");
        if (j.is_object() && j.contains("rec_et_samples") && j["rec_et_samples"].is_number() && j.contains("rec_length") &&
            j["rec_length"].is_number() && j["rec_length"].get<double>() > 0) {
            const double rate = std::round(j["rec_et_samples"].get<double>() / j["rec_length"].get<double>() / 50.0) * 50.0;
            if (rate > 0) gaze_rate_hz_ = rate;
        }
        break;
    }

    const std::string scene_camera = metadata::existing_file(folder / "scene_camera.json");
    if (scene_camera.empty()) {
        // Fitting gp against gp3's projection over the real segment in ../shared/data gives
        // fx ≈ 1134, fy ≈ 1140 px (docs/formats.md).
        camera_.intrinsics = {1130.0, 1130.0, 959.5, 539.5, 0, 1920, 1080};
        if (options.camera_file.empty())
            warnings_.push_back("scene camera calibration unknown (the glasses keep it in et.tslv.gz, not read): nominal 1920x1080, "
                            "f = 1130 px, no distortion");
    } else {
        camera_ = read_camera_file(scene_camera, 1920, 1080);  // camera_file.hpp's JSON form
        camera_calibrated_ = true;
    }

    if (const auto offset = read_tobii_g2_video_offset_us(files_.gaze)) {
        video_offset_us_ = *offset;
    } else {
        warnings_.push_back(files_.gaze + ": no \"vts\" sync line: times are the device clock's, not the scene video's");
    }
    if (files_.video.empty()) warnings_.push_back("fullstream.mp4 missing: no scene video (no frames to track)");
    use_camera_file(options);
}

}  // namespace

bool is_tobii_g2_folder(const fs::path& folder) { return fs::exists(folder / "livedata.json.gz"); }

std::unique_ptr<Recording> open_tobii_g2(const fs::path& folder, const RecordingOptions& options) {
    return std::make_unique<TobiiG2Recording>(folder, options);
}

}  // namespace a4d
