#include "attention4d/recordings/tobii_writer.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

#include <nlohmann/json.hpp>
#include <zlib.h>

#include "attention4d/core/error.hpp"

namespace a4d {

namespace {

constexpr double kDegreesPerRadian = 57.29577951308232;

// One gzip stream of JSON lines.
class GzipLineWriter {
public:
    explicit GzipLineWriter(std::string path) : path_(std::move(path)), file_(gzopen(path_.c_str(), "wb6")) {
        if (!file_) throw Error(path_ + ": cannot create");
    }
    ~GzipLineWriter() {
        if (file_) gzclose(file_);
    }
    void write(const char* line, int length) {
        if (gzwrite(file_, line, static_cast<unsigned>(length)) != length) throw Error(path_ + ": could not write");
    }
    void close() {
        const int status = gzclose(file_);
        file_ = nullptr;
        if (status != Z_OK) throw Error(path_ + ": could not write");
    }

private:
    std::string path_;
    gzFile file_;
};

}  // namespace

struct TobiiRecordingWriter::Streams {
    GzipLineWriter gaze, imu;
    std::optional<GzipLineWriter> events;  // eventdata.gz, when there are any
};

TobiiRecordingWriter::TobiiRecordingWriter(const std::string& folder, const CalibratedCamera& camera, const Eigen::Isometry3d& camera_from_glasses)
    : folder_(folder), camera_(camera), camera_from_glasses_(camera_from_glasses) {
    std::error_code error;
    std::filesystem::create_directories(folder, error);
    if (error) throw Error(folder + ": cannot create the recording folder (" + error.message() + ")");
    if (camera.distortion.size() != 5 && !camera.distortion.empty()) {
        throw Error("a Tobii recording's camera has 5 distortion coefficients (k1 k2 p1 p2 k3), got " + std::to_string(camera.distortion.size()));
    }
    streams_.reset(new Streams{GzipLineWriter(folder + "/gazedata.gz"), GzipLineWriter(folder + "/imudata.gz")});
}

TobiiRecordingWriter::~TobiiRecordingWriter() = default;

void TobiiRecordingWriter::add_gaze(double time, const std::optional<Eigen::Vector2d>& pixel) {
    if (time < last_gaze_time_) throw Error(folder_ + "/gazedata.gz: gaze times must not decrease");
    last_gaze_time_ = time;
    char line[256];
    int length;
    if (pixel) {
        // gaze2d: normalized to the image, origin at its top-left corner (pixel centres at +0.5).
        const PinholeIntrinsics& k = camera_.intrinsics;
        length = std::snprintf(line, sizeof line, "{\"type\":\"gaze\",\"timestamp\":%.6f,\"data\":{\"gaze2d\":[%.7f,%.7f]}}\n", time,
                               (pixel->x() + 0.5) / k.width, (pixel->y() + 0.5) / k.height);
        ++valid_gaze_samples_;
    } else {
        length = std::snprintf(line, sizeof line, "{\"type\":\"gaze\",\"timestamp\":%.6f,\"data\":{}}\n", time);
    }
    streams_->gaze.write(line, length);
    ++gaze_samples_;
}

void TobiiRecordingWriter::add_imu(const ImuSample& s) {
    char line[320];
    const Eigen::Vector3d rate = s.gyro * kDegreesPerRadian;
    const int length = std::snprintf(line, sizeof line,
                                     "{\"type\":\"imu\",\"timestamp\":%.6f,\"data\":{\"accelerometer\":[%.6f,%.6f,%.6f],\"gyroscope\":[%.6f,%.6f,%.6f]}}\n",
                                     s.time, s.accel.x(), s.accel.y(), s.accel.z(), rate.x(), rate.y(), rate.z());
    streams_->imu.write(line, length);
}

void TobiiRecordingWriter::add_event(double time, const std::string& tag) {
    if (!streams_->events) streams_->events.emplace(folder_ + "/eventdata.gz");
    const std::string line = nlohmann::json{{"type", "event"}, {"timestamp", time}, {"data", {{"tag", tag}, {"object", nlohmann::json::object()}}}}.dump() + "\n";
    streams_->events->write(line.data(), static_cast<int>(line.size()));
}

void TobiiRecordingWriter::finish(double duration_s) {
    streams_->gaze.close();
    streams_->imu.close();
    if (streams_->events) streams_->events->close();
    const PinholeIntrinsics& k = camera_.intrinsics;
    const std::vector<double>& d = camera_.distortion;
    const auto coefficient = [&](std::size_t i) { return d.empty() ? 0.0 : d[i]; };
    nlohmann::json calibration = {
        {"focal-length", {k.fx, k.fy}},
        {"principal-point", {k.cx, k.cy}},
        {"skew", k.skew},
        {"radial-distortion", {coefficient(0), coefficient(1), coefficient(4)}},
        {"tangential-distortion", {coefficient(2), coefficient(3)}},
        {"position", {1e3 * camera_from_glasses_.translation().x(), 1e3 * camera_from_glasses_.translation().y(),
                      1e3 * camera_from_glasses_.translation().z()}},
        {"resolution", {k.width, k.height}}};
    nlohmann::json rotation = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) {
        rotation.push_back({camera_from_glasses_.linear()(r, 0), camera_from_glasses_.linear()(r, 1), camera_from_glasses_.linear()(r, 2)});
    }
    calibration["rotation"] = rotation;
    const nlohmann::json g3 = {{"name", std::filesystem::path(folder_).filename().string()},
                               {"duration", duration_s},
                               {"created", "2026-01-01T00:00:00Z"},
                               {"meta-folder", "meta"},
                               {"scenecamera", {{"file", "scenevideo.mp4"}, {"camera-calibration", calibration}}},
                               {"gaze", {{"file", "gazedata.gz"}, {"samples", gaze_samples_}, {"valid-samples", valid_gaze_samples_}}},
                               {"imu", {{"file", "imudata.gz"}}}};
    std::ofstream out(folder_ + "/recording.g3");
    out << g3.dump(2) << '\n';
    out.close();
    if (!out) throw Error(folder_ + "/recording.g3: could not write");
}

}  // namespace a4d
