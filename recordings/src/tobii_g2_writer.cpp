#include "attention4d/recordings/tobii_g2_writer.hpp"

#include "attention4d/recordings/camera_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include <nlohmann/json.hpp>
#include <zlib.h>

#include "attention4d/core/error.hpp"
#include "attention4d/recordings/camera_file.hpp"
#include "attention4d/recordings/recording.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

constexpr std::int64_t kVideoOffsetUs = 10'000'000;  // the device clock's reading at the video's start
constexpr double kDegreesPerRadian = 57.29577951308232;

void write_json(const std::string& path, const nlohmann::json& j) {
    std::ofstream out(path);
    out << j.dump(4) << "\n";
    if (!out) throw Error(path + ": cannot write");
}

struct Line {
    std::int64_t ts;
    int order;  // sync lines first, then gaze, then IMU at equal ts
    std::string text;
};

}  // namespace

void write_tobii_g2_segment(const std::string& tobii_g3_folder, const std::string& out) {
    const std::unique_ptr<Recording> g3 = open_recording(tobii_g3_folder);
    if (g3->format() != RecordingFormat::tobii_g3) throw Error(tobii_g3_folder + ": not a Tobii Pro Glasses 3 recording");
    if (g3->files().video.empty()) throw Error(tobii_g3_folder + ": the recording has no scene video to copy");
    std::error_code error;
    fs::create_directories(out, error);
    if (error) throw Error(out + ": cannot create the segment folder (" + error.message() + ")");

    const CalibratedCamera& camera = g3->camera();
    const double width = camera.intrinsics.width, height = camera.intrinsics.height;
    auto device_us = [](double seconds) { return kVideoOffsetUs + static_cast<std::int64_t>(std::llround(seconds * 1e6)); };
    std::vector<Line> lines;
    char text[256];
    std::snprintf(text, sizeof text, R"({"ts":%lld,"s":0,"pts":0,"pv":4})", static_cast<long long>(kVideoOffsetUs));
    lines.push_back({kVideoOffsetUs, 0, text});
    std::snprintf(text, sizeof text, R"({"ts":%lld,"s":0,"vts":0})", static_cast<long long>(kVideoOffsetUs));
    lines.push_back({kVideoOffsetUs, 0, text});
    std::uint64_t gaze_samples = 0, valid = 0;
    g3->read_gaze([&](const GazeSample& s) {
        const std::int64_t ts = device_us(s.time);
        const long long gidx = static_cast<long long>(gaze_samples++);
        if (s.valid) {
            ++valid;
            std::snprintf(text, sizeof text, R"({"ts":%lld,"s":0,"gidx":%lld,"l":0,"gp":[%.9f,%.9f]})", static_cast<long long>(ts), gidx,
                          (s.pixel.x() + 0.5) / width, (s.pixel.y() + 0.5) / height);
        } else {
            std::snprintf(text, sizeof text, R"({"ts":%lld,"s":1,"gidx":%lld,"l":0,"gp":[0.0000,0.0000]})", static_cast<long long>(ts), gidx);
        }
        lines.push_back({ts, 1, text});
    });
    g3->read_imu([&](const ImuSample& s) {
        const std::int64_t ts = device_us(s.time);
        std::snprintf(text, sizeof text, R"({"ts":%lld,"s":0,"ac":[%.9f,%.9f,%.9f]})", static_cast<long long>(ts), s.accel.x(), s.accel.y(),
                      s.accel.z());
        lines.push_back({ts, 2, text});
        const Eigen::Vector3d gyro = s.gyro * kDegreesPerRadian;
        std::snprintf(text, sizeof text, R"({"ts":%lld,"s":0,"gy":[%.9f,%.9f,%.9f]})", static_cast<long long>(ts), gyro.x(), gyro.y(), gyro.z());
        lines.push_back({ts, 3, text});
    });
    std::stable_sort(lines.begin(), lines.end(), [](const Line& a, const Line& b) { return a.ts != b.ts ? a.ts < b.ts : a.order < b.order; });

    const std::string livedata = out + "/livedata.json.gz";
    gzFile file = gzopen(livedata.c_str(), "wb6");
    if (!file) throw Error(livedata + ": cannot create");
    for (const Line& line : lines) {
        const std::string row = line.text + "\n";
        if (gzwrite(file, row.data(), static_cast<unsigned>(row.size())) != static_cast<int>(row.size())) {
            gzclose(file);
            throw Error(livedata + ": could not write");
        }
    }
    if (gzclose(file) != Z_OK) throw Error(livedata + ": could not write");

    const double duration = g3->duration_s().value_or(0.0);
    write_json(out + "/segment.json", {{"seg_id", 1},
                                       {"seg_length", static_cast<long long>(std::floor(duration))},
                                       {"seg_length_us", static_cast<long long>(std::llround(duration * 1e6))},
                                       {"seg_calibrated", true}});
    write_json(out + "/recording.json", {{"rec_segments", 1}, {"rec_length", duration}, {"rec_et_samples", gaze_samples}, {"rec_et_valid_samples", valid}});
    write_json(out + "/calibration.json", {{"ca_state", "calibrated"}, {"ca_type", "default"}});
    write_camera_json(camera, out + "/scene_camera.json");
    fs::copy_file(g3->files().video, out + "/fullstream.mp4", fs::copy_options::overwrite_existing, error);
    if (error) throw Error(out + "/fullstream.mp4: cannot copy " + g3->files().video + " (" + error.message() + ")");
}

}  // namespace a4d
