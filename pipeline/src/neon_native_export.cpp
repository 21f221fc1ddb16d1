#include "attention4d/pipeline/neon_native_export.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/recordings/device_imu.hpp"
#include "attention4d/pipeline/video_frame_times.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

// Little-endian binary output, as the Neon Companion app writes its streams.
class BinaryFile {
public:
    explicit BinaryFile(std::string path) : path_(std::move(path)), out_(path_, std::ios::binary) {
        if (!out_) throw Error(path_ + ": cannot write the file");
    }
    // Closes the file; throws a4d::Error naming it when what was put did not reach the disk.
    void finish() {
        out_.close();
        if (!out_) throw Error(path_ + ": cannot write the file");
    }
    template <class T>
    void put(T value) {
        unsigned char bytes[sizeof(T)];
        std::memcpy(bytes, &value, sizeof(T));  // the machines this builds for are little-endian too
        out_.write(reinterpret_cast<const char*>(bytes), sizeof(T));
    }

private:
    std::string path_;
    std::ofstream out_;
};

void write_text(const std::string& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
    if (!out) throw Error(path + ": cannot write the file");
}

std::int64_t nanoseconds(std::int64_t start_time_ns, double seconds) { return start_time_ns + std::llround(seconds * 1e9); }

}  // namespace

void write_neon_native_recording(const std::string& recording_folder, const std::string& out, std::int64_t start_time_ns) {
    const std::unique_ptr<Recording> recording = open_recording(recording_folder);
    const CalibratedCamera& camera = recording->camera();
    if (recording->files().video.empty()) throw Error(recording_folder + ": no scene video to rewrite");
    if (camera.intrinsics.width != 1600 || camera.intrinsics.height != 1200) {
        throw Error(recording_folder + ": a " + std::to_string(camera.intrinsics.width) + "x" + std::to_string(camera.intrinsics.height) +
                    " scene camera; Neon's is 1600x1200 (a4d synth --size 1600x1200)");
    }
    if (camera.distortion.size() > 8) throw Error(recording_folder + ": more distortion coefficients than Neon's 8");
    fs::create_directories(out);
    const std::vector<double> frames = video_frame_times(*recording);
    const double duration = recording->duration_s().value_or(frames.empty() ? 0.0 : frames.back());
    write_text(out + "/info.json", nlohmann::json{{"start_time", start_time_ns},
                                                  {"duration", std::llround(duration * 1e9)},
                                                  {"gaze_frequency", recording->nominal_gaze_rate_hz()}}
                                       .dump());
    {
        // version, the module's serial, the scene camera's matrix and distortion, its extrinsics.
        BinaryFile calibration(out + "/calibration.bin");
        calibration.put<std::uint8_t>(1);
        for (char c : std::string("000000")) calibration.put<char>(c);
        const PinholeIntrinsics& k = camera.intrinsics;
        for (double v : {k.fx, k.skew, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0}) calibration.put<double>(v);
        for (std::size_t i = 0; i < 8; ++i) calibration.put<double>(i < camera.distortion.size() ? camera.distortion[i] : 0.0);
        for (int i = 0; i < 16; ++i) calibration.put<double>(i % 5 == 0 ? 1.0 : 0.0);
        calibration.finish();
    }
    fs::copy_file(recording->files().video, out + "/Neon Scene Camera v1 ps1.mp4", fs::copy_options::overwrite_existing);
    {
        BinaryFile times(out + "/Neon Scene Camera v1 ps1.time");
        for (double t : frames) times.put<std::int64_t>(nanoseconds(start_time_ns, t));
        times.finish();
    }
    write_text(out + "/gaze.dtype", "[\n(\"x\", \"float32\"),\n(\"y\", \"float32\"),\n]\n");
    write_text(out + "/worn.dtype", "[\n(\"worn\", \"uint8\"),\n]\n");
    {
        BinaryFile gaze(out + "/gaze ps1.raw"), times(out + "/gaze ps1.time"), worn(out + "/worn ps1.raw");
        recording->read_gaze([&](const GazeSample& s) {
            gaze.put<float>(static_cast<float>(s.valid ? s.pixel.x() : NAN));
            gaze.put<float>(static_cast<float>(s.valid ? s.pixel.y() : NAN));
            times.put<std::int64_t>(nanoseconds(start_time_ns, s.time));
            worn.put<std::uint8_t>(s.valid ? 255 : 0);
        });
        gaze.finish(), times.finish(), worn.finish();
    }
    // The IMU turned from the recording's IMU axes into Neon's (both known relative to the scene
    // camera); the lever arm between the two is left out (millimetres: the filter's noise hides it).
    if (const auto source_from_camera = recording->imu_from_camera(); source_from_camera && !recording->files().imu.empty()) {
        write_text(out + "/imu.dtype",
                   "[\n(\"timestamp_ns\", \"int64\"),\n(\"gyro_x\", \"float32\"),\n(\"gyro_y\", \"float32\"),\n(\"gyro_z\", \"float32\"),\n"
                   "(\"accel_x\", \"float32\"),\n(\"accel_y\", \"float32\"),\n(\"accel_z\", \"float32\"),\n(\"quaternion_w\", \"float32\"),\n"
                   "(\"quaternion_x\", \"float32\"),\n(\"quaternion_y\", \"float32\"),\n(\"quaternion_z\", \"float32\"),\n]\n");
        const Eigen::Matrix3d neon_from_source = pupil_neon_imu_from_camera().linear() * source_from_camera->linear().transpose();
        const ImuUnits units = pupil_cloud_imu_units();  // the units Neon writes: deg/s and g
        BinaryFile imu(out + "/imu ps1.raw");
        recording->read_imu([&](const ImuSample& s) {
            const Eigen::Vector3d gyro = neon_from_source * s.gyro / units.gyro_to_rad_per_s;
            const Eigen::Vector3d accel = neon_from_source * s.accel / units.accel_to_m_per_s2;
            imu.put<std::int64_t>(nanoseconds(start_time_ns, s.time));
            for (double v : {gyro.x(), gyro.y(), gyro.z(), accel.x(), accel.y(), accel.z(), 1.0, 0.0, 0.0, 0.0}) imu.put<float>(static_cast<float>(v));
        });
        imu.finish();
    }
}

}  // namespace a4d
