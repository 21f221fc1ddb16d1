#include "attention4d/recordings/recording_folder.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "attention4d/engine/error.hpp"
#include "attention4d/engine/json_file.hpp"
#include "attention4d/recordings/csv_rows.hpp"

namespace fs = std::filesystem;

namespace a4d {

const char* to_string(RecordingFormat format) {
    switch (format) {
    case RecordingFormat::tobii_g3: return "tobii_g3";
    case RecordingFormat::pupil_cloud: return "pupil_cloud";
    }
    return "unknown";
}

namespace {

std::vector<double> numbers(const nlohmann::json& j, std::size_t count, const std::string& where) {
    if (!j.is_array() || j.size() != count) throw Error(where + " must be an array of " + std::to_string(count) + " numbers");
    std::vector<double> v;
    for (const auto& x : j) {
        if (!x.is_number()) throw Error(where + " must hold numbers");
        v.push_back(x.get<double>());
    }
    return v;
}

const nlohmann::json& required(const nlohmann::json& j, const char* key, const std::string& where) {
    if (!j.is_object() || !j.contains(key)) throw Error(where + ": \"" + key + "\" is missing");
    return j[key];
}

std::string existing(const fs::path& path) { return fs::is_regular_file(path) ? path.string() : std::string(); }

// The first .mp4 of the folder (Pupil names it after the recording).
std::string first_video(const fs::path& folder) {
    std::vector<std::string> videos;
    for (const auto& entry : fs::directory_iterator(folder))
        if (entry.is_regular_file() && entry.path().extension() == ".mp4") videos.push_back(entry.path().string());
    std::sort(videos.begin(), videos.end());
    return videos.empty() ? std::string() : videos.front();
}

void read_tobii(RecordingFolder& r, const fs::path& folder) {
    // Nominal Tobii Pro Glasses 3 scene camera until recording.g3 says better.
    r.camera.intrinsics = {911.0, 911.0, 959.5, 539.5, 0, 1920, 1080};
    const std::string g3 = existing(folder / "recording.g3");
    std::string gaze_name = "gazedata.gz", imu_name = "imudata.gz", events_name = "eventdata.gz", video_name = "scenevideo.mp4";
    if (g3.empty()) {
        r.warnings.push_back("recording.g3 missing: scene camera calibration unknown (nominal 1920x1080, f = 911 px, no distortion)");
    } else {
        const nlohmann::json j = read_json_file(g3, "recording metadata");
        if (j.contains("duration") && j["duration"].is_number()) r.duration_s = j["duration"].get<double>();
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
            r.camera.intrinsics = {focal[0], focal[1], principal[0], principal[1], c.value("skew", 0.0),
                                   static_cast<std::uint32_t>(resolution[0]), static_cast<std::uint32_t>(resolution[1])};
            r.camera.distortion = {radial[0], radial[1], tangential[0], tangential[1], radial[2]};
            if (c.contains("rotation") && c.contains("position")) {
                const nlohmann::json& rows = c["rotation"];
                if (!rows.is_array() || rows.size() != 3) throw Error(where + ".rotation must be a 3x3 nested list");
                Eigen::Matrix3d R;
                for (std::size_t row = 0; row < 3; ++row) {
                    const auto values = numbers(rows[row], 3, where + ".rotation row " + std::to_string(row));
                    for (int column = 0; column < 3; ++column) R(static_cast<int>(row), column) = values[static_cast<std::size_t>(column)];
                }
                const auto position = numbers(c["position"], 3, where + ".position");
                r.camera_from_glasses.linear() = R;
                r.camera_from_glasses.translation() = Eigen::Vector3d(position[0], position[1], position[2]) * 1e-3;  // mm → m
            }
            r.camera_calibrated = true;
        }
    }
    r.gaze_file = existing(folder / gaze_name);
    r.imu_file = existing(folder / imu_name);
    r.events_file = existing(folder / events_name);
    r.video_file = existing(folder / video_name);
    if (r.imu_file.empty()) r.warnings.push_back(imu_name + " missing: no IMU");
    if (r.video_file.empty()) r.warnings.push_back(video_name + " missing: no scene video (no frames to track)");
}

void read_pupil(RecordingFolder& r, const fs::path& folder) {
    const std::string info = existing(folder / "info.json");
    if (info.empty()) {
        r.warnings.push_back("info.json missing: the clock's start is taken as the first scene frame's time");
    } else {
        const nlohmann::json j = read_json_file(info, "recording info");
        if (!j.contains("start_time") || !j["start_time"].is_number_integer()) throw Error(info + ": no integer \"start_time\" (ns)");
        r.start_time_ns = j["start_time"].get<std::int64_t>();
        if (j.contains("duration") && j["duration"].is_number()) r.duration_s = j["duration"].get<double>() * 1e-9;
    }
    const std::string camera = existing(folder / "scene_camera.json");
    if (camera.empty()) {
        r.warnings.push_back("scene_camera.json missing: scene camera calibration unknown");
    } else {
        const nlohmann::json j = read_json_file(camera, "scene camera calibration");
        if (!j.contains("camera_matrix") || !j["camera_matrix"].is_array() || j["camera_matrix"].size() != 3) {
            throw Error(camera + ": \"camera_matrix\" must be a 3x3 nested list");
        }
        std::vector<double> k;
        for (std::size_t row = 0; row < 3; ++row) {
            const auto values = numbers(j["camera_matrix"][row], 3, camera + ": camera_matrix row " + std::to_string(row));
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
        const auto distortion = numbers(coefficients, coefficients.size(), camera + ": " + key);
        // Neon 1600x1200, Invisible 1088x1080: the principal point tells which.
        const std::uint32_t width = k[2] > 700 ? 1600 : 1088, height = k[2] > 700 ? 1200 : 1080;
        r.camera.intrinsics = {k[0], k[4], k[2], k[5], k[1], width, height};
        r.camera.distortion = distortion;
        r.camera_calibrated = true;
    }
    r.gaze_file = existing(folder / "gaze.csv");
    r.imu_file = existing(folder / "imu.csv");
    r.events_file = existing(folder / "events.csv");
    r.frame_times_file = existing(folder / "world_timestamps.csv");
    r.video_file = first_video(folder);
    if (r.imu_file.empty()) r.warnings.push_back("imu.csv missing: no IMU");
    if (r.video_file.empty()) r.warnings.push_back("no .mp4: no scene video (no frames to track)");
    if (r.frame_times_file.empty()) r.warnings.push_back("world_timestamps.csv missing: no frame times");
}

}  // namespace

std::vector<double> read_frame_times(const RecordingFolder& r) {
    std::vector<double> times;
    if (r.frame_times_file.empty()) return times;
    CsvRows rows(r.frame_times_file);
    const std::size_t column = rows.column("timestamp [ns]");
    std::vector<std::string> fields;
    while (rows.next(fields)) times.push_back(rows.seconds_after(fields, column, r.start_time_ns));
    return times;
}

RecordingFolder open_recording(const std::string& folder) {
    const fs::path path(folder);
    if (!fs::is_directory(path)) throw Error(folder + ": not a folder (a recording folder is expected)");
    RecordingFolder r;
    r.folder = folder;
    const bool tobii = fs::exists(path / "recording.g3") || fs::exists(path / "gazedata.gz");
    const bool pupil = fs::exists(path / "gaze.csv") && (fs::exists(path / "world_timestamps.csv") || fs::exists(path / "info.json"));
    if (tobii) {
        r.format = RecordingFormat::tobii_g3;
        read_tobii(r, path);
    } else if (pupil) {
        r.format = RecordingFormat::pupil_cloud;
        read_pupil(r, path);
    } else {
        throw Error(folder + ": neither a Tobii Pro Glasses 3 recording (recording.g3 or gazedata.gz) nor a Pupil Cloud export "
                             "(gaze.csv with world_timestamps.csv or info.json)");
    }
    if (r.gaze_file.empty()) {
        const char* name = r.format == RecordingFormat::tobii_g3 ? "gazedata.gz (or the file recording.g3 names)" : "gaze.csv";
        throw Error(folder + ": the " + std::string(to_string(r.format)) + " recording has no gaze file: " + name + " is missing");
    }
    return r;
}

}  // namespace a4d
