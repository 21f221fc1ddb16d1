// Tobii Pro Glasses 3 recording folders, as the glasses write them: recording.g3 (metadata, the
// scene camera's calibration and its place in the glasses frame), gazedata.gz, imudata.gz,
// eventdata.gz and scenevideo.mp4 (the names recording.g3 gives win). The video's presentation
// timestamps are the frame times; gaze and IMU share its clock.
#include <cmath>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/core/json_file.hpp"
#include "attention4d/recordings/device_imu.hpp"
#include "metadata_fields.hpp"
#include "recording_readers.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

using metadata::numbers;
using metadata::required;

class TobiiG3Recording final : public Recording {
public:
    TobiiG3Recording(const fs::path& folder, const RecordingOptions& options);

    std::vector<double> frame_times() const override { return {}; }
    GazeReadStatistics read_gaze(const GazeCallback& callback, const MalformedLineCallback& on_malformed) const override {
        return read_tobii_gaze(files_.gaze, camera_.intrinsics.width, camera_.intrinsics.height, callback, on_malformed);
    }
    double nominal_gaze_rate_hz() const override { return 100.0; }
    ImuReadStatistics read_imu(const ImuCallback& callback) const override {
        return files_.imu.empty() ? ImuReadStatistics{} : read_tobii_imu(files_.imu, callback);
    }
    // The IMU is in the glasses frame, where recording.g3 places the camera.
    std::optional<Eigen::Isometry3d> imu_from_camera() const override { return camera_from_glasses_.inverse(); }
    EventReadStatistics read_events(const EventCallback& callback, const MalformedLineCallback& on_malformed) const override {
        return files_.events.empty() ? EventReadStatistics{} : read_tobii_events(files_.events, callback, on_malformed);
    }

private:
    // X_camera = R · X_glasses + position (metres).
    Eigen::Isometry3d camera_from_glasses_ = Eigen::Isometry3d::Identity();
};

TobiiG3Recording::TobiiG3Recording(const fs::path& folder, const RecordingOptions& options) : Recording(RecordingFormat::tobii_g3, folder.string()) {
    device_ = "Tobii Pro Glasses 3";
    // Nominal Tobii Pro Glasses 3 scene camera until recording.g3 says better.
    camera_.intrinsics = {911.0, 911.0, 959.5, 539.5, 0, 1920, 1080};
    const std::string g3 = metadata::existing_file(folder / "recording.g3");
    std::string gaze_name = "gazedata.gz", imu_name = "imudata.gz", events_name = "eventdata.gz", video_name = "scenevideo.mp4";
    if (g3.empty()) {
        if (options.camera_file.empty())
            warnings_.push_back("recording.g3 missing: scene camera calibration unknown (nominal 1920x1080, f = 911 px, no distortion)");
    } else {
        const nlohmann::json j = read_json_file(g3, "recording metadata");
        if (j.contains("duration") && j["duration"].is_number()) duration_s_ = j["duration"].get<double>();
        auto file_of = [&](const char* key, std::string& name) {
            if (j.contains(key) && j[key].is_object() && j[key].contains("file") && j[key]["file"].is_string()) name = j[key]["file"].get<std::string>();
        };
        file_of("gaze", gaze_name);
        file_of("imu", imu_name);
        file_of("events", events_name);
        file_of("scenecamera", video_name);
        if (j.contains("scenecamera") && j["scenecamera"].contains("camera-calibration")) {
            const nlohmann::json& c = j["scenecamera"]["camera-calibration"];
            const std::string where = g3 + ": scenecamera.camera-calibration";
            const auto focal = numbers(required(c, "focal-length", where), 2, where + ".focal-length");
            const auto principal = numbers(required(c, "principal-point", where), 2, where + ".principal-point");
            const auto radial = numbers(required(c, "radial-distortion", where), 3, where + ".radial-distortion");
            const auto tangential = numbers(required(c, "tangential-distortion", where), 2, where + ".tangential-distortion");
            const auto resolution = numbers(required(c, "resolution", where), 2, where + ".resolution");
            if (!(focal[0] > 0 && focal[1] > 0 && resolution[0] >= 1 && resolution[1] >= 1)) {
                throw Error(where + ": focal lengths and resolution must be positive");
            }
            if (c.contains("skew") && !(c["skew"].is_number() && std::isfinite(c["skew"].get<double>()))) {
                throw Error(where + ".skew is not a number");
            }
            const double skew = c.value("skew", 0.0);
            camera_.intrinsics = {focal[0], focal[1], principal[0], principal[1], skew,
                                  static_cast<std::uint32_t>(resolution[0]), static_cast<std::uint32_t>(resolution[1])};
            camera_.distortion = {radial[0], radial[1], tangential[0], tangential[1], radial[2]};
            if (c.contains("rotation") && c.contains("position")) {
                const nlohmann::json& rows = c["rotation"];
                if (!rows.is_array() || rows.size() != 3) throw Error(where + ".rotation must be a 3x3 nested list");
                Eigen::Matrix3d R;
                for (std::size_t row = 0; row < 3; ++row) {
                    const auto values = numbers(rows[row], 3, where + ".rotation row " + std::to_string(row));
                    for (int column = 0; column < 3; ++column) R(static_cast<int>(row), column) = values[static_cast<std::size_t>(column)];
                }
                const auto position = numbers(c["position"], 3, where + ".position");
                camera_from_glasses_.linear() = R;
                camera_from_glasses_.translation() = Eigen::Vector3d(position[0], position[1], position[2]) * 1e-3;  // mm → m
            }
            camera_calibrated_ = true;
        }
    }
    use_camera_file(options);
    files_.gaze = metadata::existing_file(folder / gaze_name);
    files_.imu = metadata::existing_file(folder / imu_name);
    files_.events = metadata::existing_file(folder / events_name);
    files_.video = metadata::existing_file(folder / video_name);
    if (files_.imu.empty()) warnings_.push_back(imu_name + " missing: no IMU");
    if (files_.video.empty()) warnings_.push_back(video_name + " missing: no scene video (no frames to track)");
    if (files_.gaze.empty()) {
        throw Error(folder_ + ": the tobii_g3 recording has no gaze file: gazedata.gz (or the file recording.g3 names) is missing");
    }
}

}  // namespace

bool is_tobii_g3_folder(const fs::path& folder) { return fs::exists(folder / "recording.g3") || fs::exists(folder / "gazedata.gz"); }

std::unique_ptr<Recording> open_tobii_g3(const fs::path& folder, const RecordingOptions& options) {
    return std::make_unique<TobiiG3Recording>(folder, options);
}

}  // namespace a4d
