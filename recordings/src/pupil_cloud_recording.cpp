// Pupil Cloud "Timeseries Data + Scene Video" exports of Neon and Pupil Invisible: info.json
// (the clock's start, UTC ns, and the duration), scene_camera.json (camera matrix and
// distortion), world_timestamps.csv (the scene frames' times), gaze.csv, imu.csv, events.csv and
// the scene video (the folder's first .mp4). Every time is taken relative to info.json's start.
#include <algorithm>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/core/json_file.hpp"
#include "attention4d/recordings/csv_rows.hpp"
#include "attention4d/recordings/device_imu.hpp"
#include "metadata_fields.hpp"
#include "recording_readers.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

// The first .mp4 of the folder (Pupil names it after the recording).
std::string first_video(const fs::path& folder) {
    std::vector<std::string> videos;
    for (const auto& entry : fs::directory_iterator(folder))
        if (entry.is_regular_file() && entry.path().extension() == ".mp4") videos.push_back(entry.path().string());
    std::sort(videos.begin(), videos.end());
    return videos.empty() ? std::string() : videos.front();
}

class PupilCloudRecording final : public Recording {
public:
    PupilCloudRecording(const fs::path& folder, const RecordingOptions& options);

    std::vector<double> frame_times() const override {
        std::vector<double> times;
        if (files_.frame_times.empty()) return times;
        CsvRows rows(files_.frame_times);
        const std::size_t column = rows.column("timestamp [ns]");
        std::vector<std::string> fields;
        while (rows.next(fields)) times.push_back(rows.seconds_after(fields, column, start_time_ns_));
        return times;
    }
    GazeReadStatistics read_gaze(const GazeCallback& callback, const MalformedLineCallback& on_malformed) const override {
        return read_pupil_gaze(files_.gaze, start_time_ns_, callback, on_malformed);
    }
    double nominal_gaze_rate_hz() const override { return 200.0; }
    ImuReadStatistics read_imu(const ImuCallback& callback) const override {
        return files_.imu.empty() ? ImuReadStatistics{} : read_pupil_imu(files_.imu, start_time_ns_, callback);
    }
    // Neon's IMU is rotated about x relative to the scene camera (device_imu.hpp); Invisible's
    // camera–IMU rotation is not known here.
    std::optional<Eigen::Isometry3d> imu_from_camera() const override {
        if (neon_) return pupil_neon_imu_from_camera();
        return std::nullopt;
    }
    EventReadStatistics read_events(const EventCallback& callback, const MalformedLineCallback& on_malformed) const override {
        return files_.events.empty() ? EventReadStatistics{} : read_pupil_events(files_.events, start_time_ns_, callback, on_malformed);
    }

private:
    std::int64_t start_time_ns_ = 0;  // info.json's start_time: the zero of every time (UTC ns)
    bool neon_ = false;
};

PupilCloudRecording::PupilCloudRecording(const fs::path& folder, const RecordingOptions& options) : Recording(RecordingFormat::pupil_cloud, folder.string()) {
    device_ = "Pupil Labs (Neon or Invisible)";
    const std::string info = metadata::existing_file(folder / "info.json");
    if (info.empty()) {
        warnings_.push_back("info.json missing: the clock's start is taken as the first scene frame's time");
    } else {
        const nlohmann::json j = read_json_file(info, "recording info");
        if (!j.contains("start_time") || !j["start_time"].is_number_integer()) throw Error(info + ": no integer \"start_time\" (ns)");
        start_time_ns_ = j["start_time"].get<std::int64_t>();
        if (j.contains("duration") && j["duration"].is_number()) duration_s_ = j["duration"].get<double>() * 1e-9;
    }
    const std::string camera = metadata::existing_file(folder / "scene_camera.json");
    if (camera.empty()) {
        if (options.camera_file.empty()) warnings_.push_back("scene_camera.json missing: scene camera calibration unknown");
    } else {
        const nlohmann::json j = read_json_file(camera, "scene camera calibration");
        if (!j.contains("camera_matrix") || !j["camera_matrix"].is_array() || j["camera_matrix"].size() != 3) {
            throw Error(camera + ": \"camera_matrix\" must be a 3x3 nested list");
        }
        std::vector<double> k;
        for (std::size_t row = 0; row < 3; ++row) {
            const auto values = metadata::numbers(j["camera_matrix"][row], 3, camera + ": camera_matrix row " + std::to_string(row));
            k.insert(k.end(), values.begin(), values.end());
        }
        // Either key, flat or nested one level (exports differ).
        const char* key = j.contains("dist_coefs") ? "dist_coefs" : j.contains("distortion_coefficients") ? "distortion_coefficients" : nullptr;
        if (!key) throw Error(camera + ": neither \"dist_coefs\" nor \"distortion_coefficients\"");
        nlohmann::json coefficients = j[key];
        if (coefficients.is_array() && coefficients.size() == 1 && coefficients[0].is_array()) coefficients = coefficients[0];
        if (!coefficients.is_array() || (coefficients.size() != 8 && coefficients.size() != 5)) {
            throw Error(camera + ": \"" + key + "\" must hold 8 (rational) or 5 coefficients");
        }
        const auto distortion = metadata::numbers(coefficients, coefficients.size(), camera + ": " + key);
        // Neon 1600x1200, Invisible 1088x1080: the principal point tells which.
        neon_ = k[2] > 700;
        device_ = neon_ ? "Pupil Labs Neon" : "Pupil Invisible";
        const std::uint32_t width = neon_ ? 1600 : 1088, height = neon_ ? 1200 : 1080;
        camera_.intrinsics = {k[0], k[4], k[2], k[5], k[1], width, height};
        camera_.distortion = distortion;
        camera_calibrated_ = true;
    }
    use_camera_file(options);
    files_.gaze = metadata::existing_file(folder / "gaze.csv");
    files_.imu = metadata::existing_file(folder / "imu.csv");
    files_.events = metadata::existing_file(folder / "events.csv");
    files_.frame_times = metadata::existing_file(folder / "world_timestamps.csv");
    files_.video = first_video(folder);
    if (files_.imu.empty()) warnings_.push_back("imu.csv missing: no IMU");
    if (files_.video.empty()) warnings_.push_back("no .mp4: no scene video (no frames to track)");
    if (files_.frame_times.empty()) warnings_.push_back("world_timestamps.csv missing: no frame times");
    if (files_.gaze.empty()) throw Error(folder_ + ": the pupil_cloud recording has no gaze file: gaze.csv is missing");
}

}  // namespace

bool is_pupil_cloud_folder(const fs::path& folder) {
    return fs::exists(folder / "gaze.csv") && (fs::exists(folder / "world_timestamps.csv") || fs::exists(folder / "info.json"));
}

std::unique_ptr<Recording> open_pupil_cloud(const fs::path& folder, const RecordingOptions& options) {
    return std::make_unique<PupilCloudRecording>(folder, options);
}

}  // namespace a4d
